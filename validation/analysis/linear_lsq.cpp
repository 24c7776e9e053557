#include "linear_lsq.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "curve.hpp"

namespace vem::analysis {

LinearLsq linear_lsq(const std::vector<double>& X, std::size_t p, const std::vector<double>& y,
                     const std::vector<double>& w) {
  LinearLsq out;
  const std::size_t n = y.size();
  if (p == 0 || n < p || X.size() != n * p || (!w.empty() && w.size() != n)) return out;
  Eigen::MatrixXd A(n, p);
  Eigen::VectorXd b(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double sw = w.empty() ? 1.0 : std::sqrt(w[i]);
    for (std::size_t j = 0; j < p; ++j) A(i, j) = sw * X[i * p + j];
    b(i) = sw * y[i];
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < static_cast<Eigen::Index>(p)) return out;
  const Eigen::VectorXd c = qr.solve(b);
  out.rss = (A * c - b).squaredNorm();
  const Eigen::MatrixXd ata_inv = (A.transpose() * A).inverse();
  const double s2 = n > p ? out.rss / static_cast<double>(n - p) : nan;
  out.c.assign(c.data(), c.data() + p);
  out.cov.resize(p * p);
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j) out.cov[i * p + j] = s2 * ata_inv(i, j);
  out.ok = std::isfinite(out.rss);
  return out;
}

double r_squared(const std::vector<double>& y, const std::vector<double>& yhat) {
  double mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    ss_res += (y[i] - yhat[i]) * (y[i] - yhat[i]);
    ss_tot += (y[i] - mean) * (y[i] - mean);
  }
  return ss_tot > 0 ? 1.0 - ss_res / ss_tot : nan;
}

}  // namespace vem::analysis
