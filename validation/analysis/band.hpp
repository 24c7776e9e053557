#pragma once
// Symmetric positive definite banded systems (lower band storage, Cholesky), for the
// P-spline normal equations: a[i * (b + 1) + k] = A(i, i - k), k = 0 .. b.
#include <cstddef>
#include <vector>

namespace vem::analysis {

struct BandMatrix {
  std::size_t n = 0, b = 0;  // order and half bandwidth
  std::vector<double> a;
  std::vector<double> inv_diag;  // 1 / L(i, i), set by band_cholesky
  BandMatrix() = default;
  BandMatrix(std::size_t n_, std::size_t b_) : n(n_), b(b_), a(n_ * (b_ + 1), 0.0) {}
  double& at(std::size_t i, std::size_t k) { return a[i * (b + 1) + k]; }  // A(i, i - k)
  double at(std::size_t i, std::size_t k) const { return a[i * (b + 1) + k]; }
  void add(const BandMatrix& o, double s);  // this += s * o (o.b <= b)
};

// In-place Cholesky A = L L^T (L in the same storage). False if A is not positive definite.
bool band_cholesky(BandMatrix& a);
// Solves L L^T x = rhs in place with a factor from band_cholesky.
void band_solve(const BandMatrix& l, std::vector<double>& x);

}  // namespace vem::analysis
