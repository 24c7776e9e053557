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
#include <cmath>

namespace vem::dem {

struct NoDamping {
  static constexpr const char* kName = "none";
  double acceleration(double f, double /*v*/, double inv_mass) const { return f * inv_mass; }
};

struct LocalDamping {
  static constexpr const char* kName = "local";
  double d = 0.7;  // dimensionless
  double acceleration(double f, double v, double inv_mass) const {
    // Arithmetic, not selects: the sign of v flips unpredictably in a jammed packing, and
    // compilers turn the selects into branches.
    const double sgn = static_cast<double>(v > 0.0) - static_cast<double>(v < 0.0);
    const double abs_f = std::fabs(f);
    return (f - d * abs_f * sgn) * inv_mass;
  }
};

struct ViscousDamping {
  static constexpr const char* kName = "viscous";
  double rate = 0.0;  // 1/s, 2 zeta / t0
  double acceleration(double f, double v, double inv_mass) const {
    return f * inv_mass - rate * v;
  }
};

}  // namespace vem::dem
