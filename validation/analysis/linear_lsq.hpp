#pragma once
// Weighted linear least squares for the small fits (Eigen, column-pivoting QR):
//   min_c sum_i w_i (y_i - sum_j X_ij c_j)^2.
#include <cstddef>
#include <vector>

namespace vem::analysis {

struct LinearLsq {
  bool ok = false;
  std::vector<double> c;    // coefficients
  std::vector<double> cov;  // p x p row-major, scaled by rss / (n - p) (NaN when n == p)
  double rss = 0.0;         // weighted residual sum of squares
};

// X: n x p row-major; w empty: unit weights.
LinearLsq linear_lsq(const std::vector<double>& X, std::size_t p, const std::vector<double>& y,
                     const std::vector<double>& w = {});

// Coefficient of determination 1 - SS_res / SS_tot of a prediction (unweighted).
double r_squared(const std::vector<double>& y, const std::vector<double>& yhat);

}  // namespace vem::analysis
