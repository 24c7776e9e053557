#pragma once
// Centred-difference (leapfrog) update, PFC's form, per component:
//   v(n+1/2) = v(n-1/2) + dt * Damping.acceleration(F(n), v(n-1/2), 1/m)
//   x(n+1)   = x(n) + dt v(n+1/2), wrapped into the box
// and the same for rotation (torque, 1/I) when present, with local damping applied to torque as
// PFC does and viscous damping to translation only (as LIGGGHTS' fix viscous).
// Returns the kinetic energy at step n from the mean of the two half-step velocities (J),
// summed in fixed blocks so the value does not depend on the thread count (with kEnergy; without
// it 0: the stepper asks for it only at the steps it checks, and the others save its arithmetic
// and its division, a third of the update's time in BM_IntegratorEnergy), and the largest
// |v(n+1/2)|^2: the stepper bounds how far any particle moved since the list's build by summing
// max |v| dt, and measures the displacements themselves only when that bound reaches the rule
// (rebuild_schedule.hpp). Measuring them here, every step, held a third of the update's time (the
// reference is one more array to stream, and a square root per particle).
#include <algorithm>
#include <type_traits>
#include <vector>

#include "damping.hpp"
#include "double2.hpp"
#include "double4.hpp"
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

#if defined(VEM_HAVE_DOUBLE2)
// The translational update of particles [begin, begin + 2 pairs), two at a time. A Vec3 array
// read as flat doubles holds particles i and i + 1 in three registers, (x_i, y_i), (z_i, x_i+1)
// and (y_i+1, z_i+1); every formula acts on each component alike, so it runs on the three
// registers with 1/m and the box's edges arranged to match. The kinetic energy's and the
// speed's sums over components are formed per particle in the scalar order, and added to the
// running sums particle by particle: the same bits as the scalar loop below.
template <bool kEnergy, class Damping>
void integrate_pairs(const Damping& damping, const double dt, const PeriodicBox& box, const double* __restrict inv_mass,
                     const double* __restrict force, double* __restrict velocity, double* __restrict position,
                     std::size_t begin, std::size_t pairs, double& twice_ke, double& speed_squared) {
  const Vec3 l = box.edges();
  const Double2 edge[3] = {Double2(l.x, l.y), Double2(l.z, l.x), Double2(l.y, l.z)};
  const Double2 step(dt), half(0.5);
  __m128d fastest = _mm_setzero_pd();
  for (std::size_t p = 0; p < pairs; ++p) {
    const std::size_t i = begin + 2 * p;
    const Double2 im_pair = Double2::load(inv_mass + i);  // (1/m_i, 1/m_i+1)
    const Double2 im[3] = {Double2(_mm_unpacklo_pd(im_pair.v, im_pair.v)), im_pair,
                           Double2(_mm_unpackhi_pd(im_pair.v, im_pair.v))};
    Double2 mid_sq[3], new_sq[3];
    for (int k = 0; k < 3; ++k) {
      const std::size_t at = 3 * i + 2 * static_cast<std::size_t>(k);
      const Double2 v = Double2::load(velocity + at);
      const Double2 n = v + step * damping.acceleration(Double2::load(force + at), v, im[k]);
      if constexpr (kEnergy) {
        const Double2 m = (v + n) * half;
        mid_sq[k] = m * m;
      }
      new_sq[k] = n * n;
      n.store(velocity + at);
      PeriodicBox::wrap_lanes(Double2::load(position + at) + n * step, edge[k]).store(position + at);
    }
    // Per particle, (x^2 + y^2) + z^2: lanes (i, i + 1).
    auto per_particle = [](const Double2 (&q)[3]) {
      const Double2 xy = Double2(_mm_shuffle_pd(q[0].v, q[1].v, 0b10)) + Double2(_mm_shuffle_pd(q[0].v, q[2].v, 0b01));
      return xy + Double2(_mm_shuffle_pd(q[1].v, q[2].v, 0b10));
    };
    if constexpr (kEnergy) {
      const Double2 ke = per_particle(mid_sq) / im_pair;
      twice_ke += ke.lane0();
      twice_ke += ke.lane1();
    }
    // max(x, running) keeps the running value where x is NaN, as std::max(running, x) does.
    fastest = _mm_max_pd(per_particle(new_sq).v, fastest);
  }
  const Double2 f(fastest);
  speed_squared = std::max(speed_squared, std::max(f.lane0(), f.lane1()));
}
#endif

#if defined(VEM_HAVE_DOUBLE4)
// integrate_pairs four particles at a time where the CPU has AVX2, without the kinetic energy
// (the steps that check it take integrate_pairs): particles i .. i + 3 are three 256-bit
// registers of the flat array, (x_i, y_i, z_i, x_i+1), (y_i+1, z_i+1, x_i+2, y_i+2) and
// (z_i+2, x_i+3, y_i+3, z_i+3), with 1/m and the edges arranged to match. The same operations
// lane by lane as integrate_pairs (Double4: double4.hpp), and each particle's |v|^2 formed as
// (x^2 + y^2) + z^2: the same bits.
template <class Damping>
__attribute__((target("avx2"))) void integrate_quads(const Damping& damping, const double dt, const PeriodicBox& box,
                                                     const double* __restrict inv_mass, const double* __restrict force,
                                                     double* __restrict velocity, double* __restrict position,
                                                     std::size_t begin, std::size_t quads, double& speed_squared) {
  using V = Double4::V;
  const Vec3 l = box.edges();
  const Double4 edge[3] = {Double4(l.x, l.y, l.z, l.x), Double4(l.y, l.z, l.x, l.y), Double4(l.z, l.x, l.y, l.z)};
  const Double4 step(dt);
  __m256d fastest = _mm256_setzero_pd();
  for (std::size_t q = 0; q < quads; ++q) {
    const std::size_t i = begin + 4 * q;
    const __m256d m = _mm256_loadu_pd(inv_mass + i);  // (1/m_i, ..., 1/m_i+3)
    const Double4 im[3] = {Double4(V(_mm256_permute4x64_pd(m, _MM_SHUFFLE(1, 0, 0, 0)))),
                           Double4(V(_mm256_permute4x64_pd(m, _MM_SHUFFLE(2, 2, 1, 1)))),
                           Double4(V(_mm256_permute4x64_pd(m, _MM_SHUFFLE(3, 3, 3, 2))))};
    __m256d sq[3];
    for (int k = 0; k < 3; ++k) {
      const std::size_t at = 3 * i + 4 * static_cast<std::size_t>(k);
      const Double4 v = Double4::load(velocity + at);
      const Double4 n = v + step * damping.acceleration(Double4::load(force + at), v, im[k]);
      sq[k] = __m256d((n * n).v);
      n.store(velocity + at);
      wrap_lanes(Double4::load(position + at) + n * step, edge[k]).store(position + at);
    }
    // Lanes by particle: x^2 at 0, 3 | 6 | 9 of the twelve, y^2 at 1 | 4, 7 | 10, z^2 at 2 | 5 | 8, 11;
    // two blends gather each component's four, and a permutation puts them in particle order.
    const __m256d x2 = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(sq[0], sq[1], 0b0100), sq[2], 0b0010),
                                             _MM_SHUFFLE(1, 2, 3, 0));
    const __m256d y2 = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(sq[0], sq[1], 0b1001), sq[2], 0b0100),
                                             _MM_SHUFFLE(2, 3, 0, 1));
    const __m256d z2 = _mm256_permute4x64_pd(_mm256_blend_pd(_mm256_blend_pd(sq[0], sq[1], 0b0010), sq[2], 0b1001),
                                             _MM_SHUFFLE(3, 0, 1, 2));
    // (x^2 + y^2) + z^2; max(s, running) keeps the running value where s is NaN, as std::max does.
    fastest = _mm256_max_pd(_mm256_add_pd(_mm256_add_pd(x2, y2), z2), fastest);
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, fastest);
  for (double f : lanes) speed_squared = std::max(speed_squared, f);
}
#endif

// One block of the update. Rotation is a template argument, so the translational loop carries
// no test and keeps its sums in registers. Copies of dt, the box and the damping, and
// unaliased pointers: a store to a velocity or a position (doubles) could otherwise alias any of
// them, and the compiler reloaded each for every particle. Scalars are read member by member
// (a Vec3 copied whole went through the stack). The arithmetic, and its order, is that of the
// formulas above: the bits do not change. Without rotation, particles go four at a time through
// integrate_quads (where AVX2 is there, at unchecked steps), then pairs through integrate_pairs
// (where SSE2 is there) and an odd one through the scalar loop.
template <bool kRotation, bool kEnergy, class Damping>
StepSums integrate_block(ParticleState& s, const PeriodicBox& box_in, const Damping& damping_in, const double dt,
                         std::size_t begin, std::size_t end) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "the flat loop reads Vec3 arrays as doubles");
  const PeriodicBox box = box_in;
  const Damping damping = damping_in;
  const double* __restrict inv_mass = s.inv_mass.data();
  const Vec3* __restrict force = s.force.data();
  Vec3* __restrict velocity = s.velocity.data();
  Vec3* __restrict position = s.position.data();
  double twice_ke = 0.0;
  double speed_squared = 0.0;
#if defined(VEM_HAVE_DOUBLE4)
  if constexpr (!kRotation && !kEnergy) {
    if (static_cast<int>(widest_here()) >= static_cast<int>(VectorWidth::avx2)) {
      const std::size_t quads = (end - begin) / 4;
      integrate_quads(damping, dt, box, inv_mass, reinterpret_cast<const double*>(force),
                      reinterpret_cast<double*>(velocity), reinterpret_cast<double*>(position), begin, quads,
                      speed_squared);
      begin += 4 * quads;
    }
  }
#endif
#if defined(VEM_HAVE_DOUBLE2)
  if constexpr (!kRotation) {
    const std::size_t pairs = (end - begin) / 2;
    integrate_pairs<kEnergy>(damping, dt, box, inv_mass, reinterpret_cast<const double*>(force),
                    reinterpret_cast<double*>(velocity), reinterpret_cast<double*>(position), begin, pairs, twice_ke,
                    speed_squared);
    begin += 2 * pairs;
  }
#endif
  for (std::size_t i = begin; i < end; ++i) {
    const double im = inv_mass[i];
    const double vx = velocity[i].x, vy = velocity[i].y, vz = velocity[i].z;
    const double nx = vx + dt * damping.acceleration(force[i].x, vx, im);
    const double ny = vy + dt * damping.acceleration(force[i].y, vy, im);
    const double nz = vz + dt * damping.acceleration(force[i].z, vz, im);
    if constexpr (kEnergy) {
      const double mx = (vx + nx) * 0.5, my = (vy + ny) * 0.5, mz = (vz + nz) * 0.5;
      twice_ke += (mx * mx + my * my + mz * mz) / im;
    }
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
      if constexpr (kEnergy) {
        const Vec3 wm = (w + wn) * 0.5;
        twice_ke += dot(wm, wm) / ii;
      }
      s.angular_velocity[i] = wn;
    }
  }
  return StepSums{0.5 * twice_ke, speed_squared};
}

// Thread t's particles of the force shares, without the kinetic energy (its force pass wrote
// their forces): the unchecked update's share.
template <class Damping>
StepSums integrate_share(ParticleState& s, const PeriodicBox& box, const Damping& damping, const double dt,
                         const ForceShares& shares, int t) {
  StepSums mine;
  for (const ForceShares::Rows& r : shares.rows[static_cast<std::size_t>(t)])
    mine += integrate_block<false, false>(s, box, damping, dt, r.begin, r.end);
  return mine;
}

}  // namespace detail

template <bool kEnergy = true, class Damping>
StepSums integrate(StepContext& ctx, const Damping& damping, std::vector<StepSums>& scratch) {
  ParticleState& s = ctx.state;
  const double dt = ctx.dt;
  const PeriodicBox& box = ctx.box;
  if constexpr (!kEnergy) {
    // Without the kinetic energy the only sum is the largest speed, a maximum: the same in any
    // split. So the unchecked steps (all but one in kEnergyEvery) update each thread's own
    // particles, those of its force shares: the forces it wrote and the positions its rows read
    // next stay in its cache, where the fixed reduction blocks (1024 particles) cut each species
    // elsewhere and handed those lines to the other core every step.
    const ForceShares& shares = ctx.neighbors.force_shares();
    if (!s.has_rotation() && shares.split_now(s.size())) {
      const int team = shares.team;
      scratch.assign(static_cast<std::size_t>(team), StepSums{});
      for_each_member(team, [&](int t) {
        scratch[static_cast<std::size_t>(t)] = detail::integrate_share(s, box, damping, dt, shares, t);
      });
      StepSums all;
      for (const StepSums& p : scratch) all += p;
      return all;
    }
  }
  if (s.has_rotation())
    return blocked_reduce(s.size(), StepSums{}, scratch, ctx.neighbors.runs(), [&](std::size_t begin, std::size_t end) {
      return detail::integrate_block<true, kEnergy>(s, box, damping, dt, begin, end);
    });
  return blocked_reduce(s.size(), StepSums{}, scratch, ctx.neighbors.runs(), [&](std::size_t begin, std::size_t end) {
    return detail::integrate_block<false, kEnergy>(s, box, damping, dt, begin, end);
  });
}

}  // namespace vem::dem
