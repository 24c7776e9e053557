#include "phi_t.hpp"

#include <cmath>

namespace vem::analysis {

double phi_t(double phi_s, double q, double n) { return phi_s * (1.0 + q * q * q * n); }

Estimate phi_t(double phi_s, const Estimate& q_i, double n) {
  Estimate e;
  e.value = phi_t(phi_s, q_i.value, n);
  e.se = 3.0 * phi_s * n * q_i.value * q_i.value * q_i.se;
  e.lo = phi_t(phi_s, std::max(q_i.lo, 0.0), n);
  e.hi = phi_t(phi_s, q_i.hi, n);
  e.pct_lo = phi_t(phi_s, std::max(q_i.pct_lo, 0.0), n);
  e.pct_hi = phi_t(phi_s, q_i.pct_hi, n);
  return e;
}

}  // namespace vem::analysis
