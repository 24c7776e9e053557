#pragma once
// The inflection point of CN(q) (Schenker et al. 2009, Sect. 3, Fig. 1): q_i, CN_i (the smooth
// model's value at q_i) and the largest slope dCN/dq|_i, with uncertainties from a bootstrap over
// seeds. The chosen estimator and the reasons are in docs/curve-analysis.md; every other
// estimator's point value on all seeds is reported beside it.
#include <cstddef>
#include <string>
#include <vector>

#include "bootstrap.hpp"
#include "curve.hpp"
#include "pspline.hpp"
#include "sigmoid_fit.hpp"

namespace vem::analysis {

enum class InflectionEstimator {
  pspline,       // steepest point of the P-spline smooth (default): lambda = 10^-1/2 x the
                 // leave-one-seed-out CV choice, re-chosen in every resample
  sigmoid,       // logistic on a linear baseline, windowed (sigmoid_fit.hpp)
  local_linear,  // steepest local straight line, half-window local_window * w (sigmoid's w)
};
const char* to_string(InflectionEstimator e);

struct InflectionOptions {
  InflectionEstimator estimator = InflectionEstimator::pspline;
  BootstrapOptions bootstrap;
  PsplineOptions pspline;
  SigmoidOptions sigmoid;
  double local_window = 0.5;     // local-linear half-window, in units of the sigmoid's width w
  bool reselect_lambda = true;   // choose lambda anew in every resample (else: the full-data one)
};

struct PointEstimate {
  bool found = false;
  std::string message;
  double q_i = nan, cn_i = nan, slope = nan;
};

struct InflectionResult {
  bool found = false;          // the chosen estimator found an inflection on all seeds
  std::string message;         // why not, when !found
  InflectionEstimator estimator = InflectionEstimator::pspline;
  Estimate q_i, cn_i, slope;   // chosen estimator, bootstrap over seeds
  std::size_t seeds = 0, resamples = 0, failed_resamples = 0;

  // Point values of every estimator on all seeds (the chosen one included):
  //   pspline      P-spline, lambda = undersmooth x the CV choice (the default estimator)
  //   pspline_cv   P-spline at the CV-optimal lambda itself (sensitivity to the smoothing)
  //   sigmoid      logistic on a linear baseline, windowed (sigmoid_fit.hpp)
  //   local_linear steepest local straight line, half-window local_window x sigmoid's width
  //   difference   largest Delta CN / Delta q of adjacent points of the mean curve
  PointEstimate pspline, pspline_cv, sigmoid, local_linear, difference;

  // How the estimators were set up on all seeds.
  double lambda_rel = nan;     // P-spline smoothing parameter used (relative, see pspline.hpp)
  double lambda_cv = nan;      // the rule's optimum before undersmoothing
  std::string smoothing_rule;  // "leave-one-seed-out cv", "gcv" or "fixed"
  std::size_t segments = 0;    // P-spline knot intervals
  double width = nan;          // sigmoid's transition width w
  double window_lo = nan, window_hi = nan;  // sigmoid's fit window
  double local_half_width = nan;            // local-linear half-window
};

// seeds: one curve per run (q strictly increasing; lengths may differ). Throws AnalysisError on
// malformed input; an undetectable inflection gives found = false with a message.
InflectionResult analyze_inflection(const std::vector<Curve>& seeds,
                                    const InflectionOptions& opt = {});

}  // namespace vem::analysis
