#pragma once
// Centred-difference (leapfrog) update, PFC's form, per component:
//   v(n+1/2) = v(n-1/2) + dt * Damping.acceleration(F(n), v(n-1/2), 1/m)
//   x(n+1)   = x(n) + dt v(n+1/2), wrapped into the box
// and the same for rotation (torque, 1/I) when present, with local damping applied to torque as
// PFC does and viscous damping to translation only (as LIGGGHTS' fix viscous).
// Returns the kinetic energy at step n from the mean of the two half-step velocities (J),
// summed in fixed blocks so the value does not depend on the thread count, and the largest
// |v(n+1/2)|^2: the stepper bounds how far any particle moved since the list's build by summing
// max |v| dt, and measures the displacements themselves only when that bound reaches the rule
// (rebuild_schedule.hpp). Measuring them here, every step, held a third of the update's time (the
// reference is one more array to stream, and a square root per particle).
#include <algorithm>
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
  double speed_squared = 0.0;   // m^2/s^2, max over particles of |v(n+1/2)|^2
  StepSums& operator+=(const StepSums& o) {
    kinetic_energy += o.kinetic_energy;
    speed_squared = speed_squared < o.speed_squared ? o.speed_squared : speed_squared;
    return *this;
  }
};

template <class Damping>
StepSums integrate(StepContext& ctx, const Damping& damping, std::vector<StepSums>& scratch) {
  ParticleState& s = ctx.state;
  const double dt = ctx.dt;
  const bool rotation = s.has_rotation();
  return blocked_reduce(s.size(), StepSums{}, scratch, ctx.neighbors.runs(), [&](std::size_t begin, std::size_t end) {
    double twice_ke = 0.0;
    double speed_squared = 0.0;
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
      speed_squared = std::max(speed_squared, dot(vn, vn));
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
    return StepSums{0.5 * twice_ke, speed_squared};
  });
}

}  // namespace vem::dem
