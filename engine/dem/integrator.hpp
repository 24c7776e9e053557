#pragma once
// Centred-difference (leapfrog) update, PFC's form, per component:
//   v(n+1/2) = v(n-1/2) + dt * Damping.acceleration(F(n), v(n-1/2), 1/m)
//   x(n+1)   = x(n) + dt v(n+1/2), wrapped into the box
// and the same for rotation (torque, 1/I) when present, with local damping applied to torque as
// PFC does and viscous damping to translation only (as LIGGGHTS' fix viscous).
// Returns the kinetic energy at step n from the mean of the two half-step velocities (J),
// summed in fixed blocks so the value does not depend on the thread count, and the neighbour
// list's rebuild measure at x(n+1): the largest displacement plus growth since its last build
// (m), the same number NeighborList::needs_rebuild computes, here without a pass of its own.
#include <algorithm>
#include <limits>
#include <type_traits>
#include <vector>

#include "damping.hpp"
#include "parallel.hpp"
#include "step_context.hpp"

namespace vem::dem {

template <class Damping>
double rotational_acceleration(const Damping& damping, double t, double w, double inv_inertia) {
  if constexpr (std::is_same_v<Damping, ViscousDamping>) return t * inv_inertia;
  else return damping.acceleration(t, w, inv_inertia);
}

struct StepSums {
  double kinetic_energy = 0.0;  // J
  double moved = 0.0;           // m, max over particles of |x - x_0| + (r - r_0)
  StepSums& operator+=(const StepSums& o) {
    kinetic_energy += o.kinetic_energy;
    moved = moved < o.moved ? o.moved : moved;
    return *this;
  }
};

template <class Damping>
StepSums integrate(StepContext& ctx, const Damping& damping, std::vector<StepSums>& scratch) {
  ParticleState& s = ctx.state;
  const double dt = ctx.dt;
  const bool rotation = s.has_rotation();
  const Vec3* reference = ctx.neighbors.reference_positions().data();
  const double* reference_radius = ctx.neighbors.reference_radii().data();
  // A list never built (or built for other particles) has nothing to measure from: rebuild.
  const bool tracked = ctx.neighbors.reference_positions().size() == s.size() &&
                       ctx.neighbors.reference_radii().size() == s.size();
  return blocked_reduce(s.size(), StepSums{}, scratch, ctx.neighbors.runs(), [&](std::size_t begin, std::size_t end) {
    double twice_ke = 0.0;
    double moved = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
      const double im = s.inv_mass[i];
      const Vec3 v = s.velocity[i];
      const Vec3 f = s.force[i];
      const Vec3 vn{v.x + dt * damping.acceleration(f.x, v.x, im),
                    v.y + dt * damping.acceleration(f.y, v.y, im),
                    v.z + dt * damping.acceleration(f.z, v.z, im)};
      const Vec3 mid = (v + vn) * 0.5;
      twice_ke += dot(mid, mid) / im;
      s.velocity[i] = vn;
      const Vec3 x = ctx.box.wrap(s.position[i] + vn * dt);
      s.position[i] = x;
      if (tracked)
        moved = std::max(moved, norm(ctx.box.min_image(x - reference[i])) + (s.radius[i] - reference_radius[i]));
      else
        moved = std::numeric_limits<double>::infinity();
      if (rotation) {
        const double ii = s.inv_inertia[i];
        const Vec3 w = s.angular_velocity[i];
        const Vec3 t = s.torque[i];
        const Vec3 wn{w.x + dt * rotational_acceleration(damping, t.x, w.x, ii),
                      w.y + dt * rotational_acceleration(damping, t.y, w.y, ii),
                      w.z + dt * rotational_acceleration(damping, t.z, w.z, ii)};
        const Vec3 wm = (w + wn) * 0.5;
        twice_ke += dot(wm, wm) / ii;
        s.angular_velocity[i] = wn;
      }
    }
    return StepSums{0.5 * twice_ke, moved};
  });
}

}  // namespace vem::dem
