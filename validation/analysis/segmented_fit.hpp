#pragma once
// Two regimes joined continuously at a crossover (Schenker et al. 2009, Sect. 3.4, Figs. 7 and 8:
// q_i = 0.02 ln K_n + 1.16 below K_n^c and a plateau q_i ~ 1.022 above; dCN/dq|_i = 410.3 K_n^0.2
// below and a plateau above; K_n^c = 5.4e-4 and 3.5e-4).
//
// On the axes u = X(x), v = Y(y) (each linear or logarithmic) the model is
//   v = c + b1 min(u - u_c, 0) + b2 max(u - u_c, 0),   b2 = 0 for UpperRegime::plateau,
// so a log x axis with a linear y gives Eq. 2 below the crossover, log-log gives Eq. 3.
// For a fixed u_c the model is linear in (c, b1, b2); u_c is found by minimising the profile
// residual sum RSS(u_c) (scan plus golden-section refinement). Crossover interval: the profile
// (likelihood-ratio) region {u_c : RSS(u_c) <= RSS_min (1 + F_{1,n-p}(level) / (n - p))}, p the
// number of parameters with u_c (Hudson 1966, JASA 61:1097; Seber & Wild 1989, Sect. 9.3);
// its outermost points are reported, and a flag says when it reaches the end of the scan
// (the data do not bound the crossover on that side).
// Scan range: at least `min_points` distinct x values at or below u_c (a sloped regime needs
// two; repeated points at one x count once); above u_c as many for UpperRegime::line, while a plateau may start at the last data point
// (no data on it: the model is then one straight line, and a crossover interval reaching there
// says the data do not show the plateau).
#include <cstddef>
#include <string>
#include <vector>

#include "curve.hpp"
#include "fits.hpp"

namespace vem::analysis {

enum class Axis { linear, log };
enum class UpperRegime { plateau, line };

struct SegmentedOptions {
  Axis x_axis = Axis::log;
  Axis y_axis = Axis::linear;
  UpperRegime upper = UpperRegime::plateau;
  double level = 0.95;
  std::size_t min_points = 2;  // fewest distinct x values on a sloped side of the crossover
  std::size_t scan = 400;      // scan points for the profile
};

struct SegmentedFit {
  bool ok = false;
  std::string message;
  double crossover = nan;                   // x_c (original x units)
  double crossover_lo = nan, crossover_hi = nan;
  bool lo_bounded = false, hi_bounded = false;
  // On the fit axes: level at the crossover and the two slopes (SE conditional on u_c).
  double c = nan, b1 = nan, b2 = nan;
  double c_se = nan, b1_se = nan, b2_se = nan;
  // The lower regime written in the paper's form: the FitModel of the axes
  // (x log, y linear: logarithmic y = a + b ln x; log-log: power y = a x^b;
  // x linear, y log: exponential; both linear: linear) and the plateau value (if any) in y.
  FitModel lower_model = FitModel::linear;
  double lower_a = nan, lower_b = nan;
  double plateau = nan;
  double r2 = nan;         // on the fit axes (v)
  double r2_linear = nan;  // on y
  double rss = nan;
  std::size_t n = 0, parameters = 0;
  SegmentedOptions options;
  double eval(double x) const;
};

SegmentedFit fit_two_regime(const std::vector<double>& x, const std::vector<double>& y,
                            const SegmentedOptions& opt = {});

// The paper's own construction: the lower-regime fit (model of the axes) on the points with
// x <= split, a plateau (mean of v) on x > split, and x where the two meet (NaN if they do not).
struct SeparateFits {
  FitResult lower;
  double plateau = nan;
  double crossover = nan;
};
SeparateFits crossover_of_separate_fits(const std::vector<double>& x, const std::vector<double>& y,
                                        double split, const SegmentedOptions& opt = {});

}  // namespace vem::analysis
