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

namespace detail {

// One block of the update. Rotation is a template argument, so the translational loop carries
// no test and keeps its sums in registers. Copies of dt, the box and the damping, and
// unaliased pointers: a store to a velocity or a position (doubles) could otherwise alias any of
// them, and the compiler reloaded each for every particle. Scalars are read member by member
// (a Vec3 copied whole went through the stack). The arithmetic, and its order, is that of the
// formulas above: the bits do not change.
template <bool kRotation, class Damping>
StepSums integrate_block(ParticleState& s, const PeriodicBox& box_in, const Damping& damping_in, const double dt,
                         std::size_t begin, std::size_t end) {
  const PeriodicBox box = box_in;
  const Damping damping = damping_in;
  const double* __restrict inv_mass = s.inv_mass.data();
  const Vec3* __restrict force = s.force.data();
  Vec3* __restrict velocity = s.velocity.data();
  Vec3* __restrict position = s.position.data();
  double twice_ke = 0.0;
  double speed_squared = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double im = inv_mass[i];
    const double vx = velocity[i].x, vy = velocity[i].y, vz = velocity[i].z;
    const double nx = vx + dt * damping.acceleration(force[i].x, vx, im);
    const double ny = vy + dt * damping.acceleration(force[i].y, vy, im);
    const double nz = vz + dt * damping.acceleration(force[i].z, vz, im);
    const double mx = (vx + nx) * 0.5, my = (vy + ny) * 0.5, mz = (vz + nz) * 0.5;
    twice_ke += (mx * mx + my * my + mz * mz) / im;
    velocity[i] = Vec3{nx, ny, nz};
    const double px = position[i].x, py = position[i].y, pz = position[i].z;
    position[i] = box.wrap(Vec3{px + nx * dt, py + ny * dt, pz + nz * dt});
    speed_squared = std::max(speed_squared, nx * nx + ny * ny + nz * nz);
    if constexpr (kRotation) {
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
}

}  // namespace detail

template <class Damping>
StepSums integrate(StepContext& ctx, const Damping& damping, std::vector<StepSums>& scratch) {
  ParticleState& s = ctx.state;
  const double dt = ctx.dt;
  const PeriodicBox& box = ctx.box;
  if (s.has_rotation())
    return blocked_reduce(s.size(), StepSums{}, scratch, ctx.neighbors.runs(), [&](std::size_t begin, std::size_t end) {
      return detail::integrate_block<true>(s, box, damping, dt, begin, end);
    });
  return blocked_reduce(s.size(), StepSums{}, scratch, ctx.neighbors.runs(), [&](std::size_t begin, std::size_t end) {
    return detail::integrate_block<false>(s, box, damping, dt, begin, end);
  });
}

}  // namespace vem::dem
