#pragma once
// The two-parameter fits the paper uses for its figures (Schenker et al. 2009):
//   linear       y = a + b x          (Eq. 10: CN_i = 5.6 q_i^2 + K, with x = q_i^2)
//   power        y = a x^b            (Eq. 3: dCN/dq|_i = 410.3 K_n^0.2; Fig. 2's exponent 0.3)
//   logarithmic  y = a + b ln x       (Eq. 2: q_i = 0.02 ln K_n + 1.16; Fig. 8's log fit)
//   exponential  y = a exp(b x)       (Sect. 3.4: slope vs q_i, CN_i vs q_i)
//
// Scale: FitScale::linear minimises sum (y - yhat)^2 (power and exponential by nonlinear least
// squares, gsl_multifit_nlinear, started from the log-linearised fit); FitScale::log minimises
// sum (ln y - ln yhat)^2 (ordinary regression of ln y; spreadsheet "trendline" style).
// R^2 is 1 - SS_res / SS_tot, unweighted:
//   r2         on the scale of the fit (y for linear scale, ln y for log scale)
//   r2_linear  on y, for the returned parameters, whatever the scale of the fit
//   r2_log     on ln y (power and exponential, all y > 0), for the returned parameters
// The paper does not say on which scale its R^2 values are; report both where they differ.
// sigma (optional, one per point): weights 1/sigma^2 (on the log scale 1/(sigma/y)^2). Standard
// errors always use the covariance scaled by the reduced residual sum (sigma as relative weights).
#include <cstddef>
#include <string>
#include <vector>

#include "curve.hpp"

namespace vem::analysis {

enum class FitModel { linear, power, logarithmic, exponential };
enum class FitScale { linear, log };
const char* to_string(FitModel m);

struct FitResult {
  FitModel model = FitModel::linear;
  FitScale scale = FitScale::linear;
  bool ok = false;
  std::string message;
  double a = nan, b = nan;
  double a_se = nan, b_se = nan, cov_ab = nan;
  double r2 = nan, r2_linear = nan, r2_log = nan;
  std::size_t n = 0;
  double eval(double x) const;
};

FitResult fit_linear(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& sigma = {});
FitResult fit_power(const std::vector<double>& x, const std::vector<double>& y,
                    FitScale scale = FitScale::linear, const std::vector<double>& sigma = {});
FitResult fit_log(const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& sigma = {});
FitResult fit_exponential(const std::vector<double>& x, const std::vector<double>& y,
                          FitScale scale = FitScale::linear,
                          const std::vector<double>& sigma = {});

}  // namespace vem::analysis
