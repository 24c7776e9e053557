#include "band.hpp"

#include <algorithm>
#include <cmath>

namespace vem::analysis {

void BandMatrix::add(const BandMatrix& o, double s) {
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k <= o.b && k <= i; ++k) at(i, k) += s * o.at(i, k);
}

bool band_cholesky(BandMatrix& m) {
  const std::size_t n = m.n, b = m.b, w = b + 1;
  double* a = m.a.data();
  m.inv_diag.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double* li = a + i * w;  // li[i - k] = L(i, k)
    const std::size_t j0 = i >= b ? i - b : 0;
    for (std::size_t j = j0; j <= i; ++j) {
      const double* lj = a + j * w;
      double s = li[i - j];
      for (std::size_t k = std::max(j0, j >= b ? j - b : 0); k < j; ++k) s -= li[i - k] * lj[j - k];
      if (j < i) {
        li[i - j] = s * m.inv_diag[j];
      } else {
        if (!(s > 0) || !std::isfinite(s)) return false;
        li[0] = std::sqrt(s);
        m.inv_diag[i] = 1.0 / li[0];
      }
    }
  }
  return true;
}

void band_solve(const BandMatrix& l, std::vector<double>& x) {
  const std::size_t n = l.n, b = l.b, w = b + 1;
  const double* a = l.a.data();
  for (std::size_t i = 0; i < n; ++i) {  // L y = x
    const double* li = a + i * w;
    double s = x[i];
    for (std::size_t k = (i >= b ? i - b : 0); k < i; ++k) s -= li[i - k] * x[k];
    x[i] = s * l.inv_diag[i];
  }
  for (std::size_t i = n; i-- > 0;) {  // L^T z = y
    double s = x[i];
    for (std::size_t k = i + 1; k < n && k <= i + b; ++k) s -= a[k * w + (k - i)] * x[k];
    x[i] = s * l.inv_diag[i];
  }
}

}  // namespace vem::analysis
