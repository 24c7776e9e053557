#pragma once
// Nonlinear least squares: a thin wrapper over GSL's gsl_multifit_nlinear (trust region,
// Levenberg-Marquardt, More scaling). Failures come back as ok = false with a message.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace vem::analysis {

struct NllsProblem {
  std::size_t n = 0, p = 0;
  // r[i], i < n: residual at parameters x[0 .. p) (the caller applies any weights).
  std::function<void(const double* x, double* r)> residual;
  // J[i * p + j] = d r_i / d x_j. Empty: forward differences (GSL).
  std::function<void(const double* x, double* J)> jacobian;
};

struct NllsResult {
  bool ok = false;
  std::string message;
  std::vector<double> x;
  std::vector<double> cov;  // (J^T J)^{-1} at the solution, p x p row-major (unscaled)
  double chisq = 0.0;       // sum of squared residuals
  std::size_t iterations = 0;
  // Standard error of x[j] with the covariance scaled by chisq / (n - p).
  double se(std::size_t j, std::size_t n) const;
};

NllsResult solve_nlls(const NllsProblem& problem, const std::vector<double>& x0,
                      std::size_t max_iter = 200);

}  // namespace vem::analysis
