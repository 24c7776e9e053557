#pragma once
// Contact laws as small pure policies (PFC3D linear model, the paper's Eqs. 4-5).
//
//   normal:  F_n = k_n U_n,           energy k_n U_n^2 / 2          (U_n overlap, m)
//   shear:   dF_s = -k_s dU_s,        |F_s| <= mu F_n               (incremental, per contact)
//
// LIGGGHTS equivalent: pair_style gran model hooke/stiffness (k_n, k_t given directly),
// tangential history (or no_history for mu = 0, where F_s vanishes identically).
#include <cmath>

#include "vec3.hpp"

namespace vem::dem {

struct LinearNormal {
  static double force(double k_n, double overlap) { return k_n * overlap; }  // N
  static double energy(double k_n, double overlap) { return 0.5 * k_n * overlap * overlap; }  // J
};

// Frictionless scenes: no tangential state exists and no torque is produced.
struct NoShear {
  static constexpr bool kHasState = false;
};

// Incremental shear spring with a Coulomb cap. The stored shear force is first turned into the
// current tangent plane (projected, magnitude kept), then incremented by -k_s v_t dt, then capped.
// Every operation is odd in (n, v_t, F_s), so the two rows of a full neighbour list keep exactly
// opposite forces: Newton's third law holds to the last bit.
struct IncrementalShear {
  static constexpr bool kHasState = true;

  // spring: the shear force on particle i from this contact (N), updated in place and returned.
  // n: unit normal pointing from j to i; v_t: tangential velocity of i relative to j at the contact.
  static Vec3 update(Vec3& spring, const Vec3& n, const Vec3& v_t, double dt, double k_s, double mu,
                     double f_n) {
    const double old_mag2 = dot(spring, spring);
    if (old_mag2 > 0.0) {
      Vec3 turned = spring - n * dot(spring, n);
      const double new_mag2 = dot(turned, turned);
      spring = new_mag2 > 0.0 ? turned * std::sqrt(old_mag2 / new_mag2) : Vec3{};
    }
    spring -= v_t * (k_s * dt);
    const double cap = mu * f_n;
    const double mag2 = dot(spring, spring);
    if (mag2 > cap * cap) spring *= (mag2 > 0.0 ? cap / std::sqrt(mag2) : 0.0);
    return spring;
  }
};

}  // namespace vem::dem
