#pragma once
// Damping policies of the centred-difference integrator (PFC's form, per component):
//
//   v(n+1/2) = v(n-1/2) + dt/m [ F(n) - d |F(n)| sgn(v(n-1/2)) - c v(n-1/2) ],   sgn(0) = 0
//
// with F the contact force only. Each policy returns the bracket divided by m: an acceleration.
//   NoDamping:      F/m
//   LocalDamping:   (F - d |F| sgn(v)) / m             Cundall's local damping (the paper's d = 0.7)
//   ViscousDamping: F/m - (2 zeta / t0) v              c = 2 zeta m / t0, mass-proportional
// The viscous term is explicit (uses v(n-1/2)), not semi-implicit. LIGGGHTS equivalent of the
// viscous policy: fix viscous with gamma scaled per type as 2 zeta m_type / t0.
// Each acceleration is a template over the number type: a double, or two lanes of the update's
// flat loops (double2.hpp, double4.hpp). One formula for all, so all give the same bits; always
// inlined, so that a 256-bit lane type never crosses a call (double4.hpp).
#include "double2.hpp"

namespace vem::dem {

struct NoDamping {
  static constexpr const char* kName = "none";
  template <class Real>
  [[gnu::always_inline]] Real acceleration(Real f, Real /*v*/, Real inv_mass) const { return f * inv_mass; }
};

struct LocalDamping {
  static constexpr const char* kName = "local";
  double d = 0.7;  // dimensionless
  template <class Real>
  [[gnu::always_inline]] Real acceleration(Real f, Real v, Real inv_mass) const {
    // d |F| sgn(v) as d |F| with the sign of v, masked to +0 where v is +-0: the very value of
    // the product with sgn(v) in {-1, 0, 1} (d |F| >= 0), in a few bit operations. No branch:
    // particles that never touched keep v = 0 among those that move. GCC turned the product's
    // (v > 0) - (v < 0) into about seventeen instructions per component.
    const Real push = zero_where_zero(with_sign_of(Real(d) * magnitude(f), v), v);
    return (f - push) * inv_mass;
  }
};

struct ViscousDamping {
  static constexpr const char* kName = "viscous";
  double rate = 0.0;  // 1/s, 2 zeta / t0
  template <class Real>
  [[gnu::always_inline]] Real acceleration(Real f, Real v, Real inv_mass) const {
    return f * inv_mass - Real(rate) * v;
  }
};

}  // namespace vem::dem
