#pragma once
// Logistic step on a linear baseline, fitted by nonlinear least squares (gsl_multifit_nlinear)
// to the pooled mean curve inside a window around the transition:
//   CN(q) = c0 + c1 (q - q0) + A / (1 + exp(-(q - q0) / w))
// The baseline has no curvature, so the model's inflection is exactly q0:
//   q_i = q0,  CN_i = c0 + A / 2,  dCN/dq|_i = c1 + A / (4 w).
// Window rule: q0 -+ k w (k = `window`, in units of the fitted width w), at least `min_points`
// grid points; the window is re-centred on each new fit until its point set no longer changes.
#include <cstddef>
#include <string>

#include "curve.hpp"
#include "pooled.hpp"

namespace vem::analysis {

struct SigmoidOptions {
  double window = 4.0;          // half-width of the fit window in units of w
  std::size_t min_points = 12;  // fewest grid points in the window
  std::size_t max_window_iterations = 10;
};

struct SigmoidFit {
  bool ok = false;
  std::string message;
  double c0 = nan, c1 = nan, amplitude = nan, q0 = nan, width = nan;
  double q_i = nan, cn_i = nan, slope = nan;
  double window_lo = nan, window_hi = nan;
  std::size_t points = 0, window_iterations = 0;
  double eval(double q) const;
  double derivative(double q) const;
};

// `start`: a previous fit to start from (e.g. the fit to all seeds, inside a bootstrap);
// nullptr: a starting point from the curve itself (local-slope maximum, end levels).
SigmoidFit fit_sigmoid(const WeightedCurve& c, const SigmoidOptions& opt,
                       const SigmoidFit* start = nullptr);

}  // namespace vem::analysis
