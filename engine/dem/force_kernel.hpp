#pragma once
// The pair loop, written once. For each particle i it sums the contact forces of its full
// neighbour-list row (no atomics, fixed order), with the normal law and, when the shear policy
// has state, the incremental shear spring and its torque.
#include <cstddef>
#include <vector>

#include "contact_laws.hpp"
#include "parallel.hpp"
#include "step_context.hpp"

namespace vem::dem {

// Frictionless: F_i = sum_j k_n,ij (r_i + r_j - |d|) d / |d|,  d = minimum image of x_i - x_j.
inline void compute_forces(StepContext& ctx, NoShear) {
  ParticleState& s = ctx.state;
  const auto& offsets = ctx.neighbors.offsets();
  const auto& indices = ctx.neighbors.indices();
  parallel_for(s.size(), [&](std::size_t i) {
    const Vec3 xi = s.position[i];
    const double ri = s.radius[i];
    const std::size_t si = s.species[i];
    Vec3 f{};
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::uint32_t j = indices[k];
      const Vec3 d = ctx.box.min_image(xi - s.position[j]);
      const double r2 = dot(d, d);
      const double reach = ri + s.radius[j];
      if (r2 >= reach * reach || r2 == 0.0) continue;
      const double r = std::sqrt(r2);
      const double fn = LinearNormal::force(ctx.pairs.k_n(si, s.species[j]), reach - r);
      f += d * (fn / r);
    }
    s.force[i] = f;
  });
}

// Frictional: adds the shear spring (one per list entry, in `springs`) and the torques.
// The contact point sits at a_i = r_i - U_n/2 from the centre of i along -n.
inline void compute_forces(StepContext& ctx, IncrementalShear, std::vector<Vec3>& springs) {
  ParticleState& s = ctx.state;
  const auto& offsets = ctx.neighbors.offsets();
  const auto& indices = ctx.neighbors.indices();
  const double dt = ctx.dt;
  parallel_for(s.size(), [&](std::size_t i) {
    const Vec3 xi = s.position[i];
    const double ri = s.radius[i];
    const std::size_t si = s.species[i];
    Vec3 f{}, tq{};
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::uint32_t j = indices[k];
      const Vec3 d = ctx.box.min_image(xi - s.position[j]);
      const double r2 = dot(d, d);
      const double reach = ri + s.radius[j];
      if (r2 >= reach * reach || r2 == 0.0) {
        springs[k] = Vec3{};
        continue;
      }
      const double r = std::sqrt(r2);
      const double overlap = reach - r;
      const std::size_t sj = s.species[j];
      const Vec3 n = d * (1.0 / r);
      const double fn = LinearNormal::force(ctx.pairs.k_n(si, sj), overlap);
      const double ai = ri - overlap / 2, aj = s.radius[j] - overlap / 2;
      // Rotation terms grouped so that row j computes exactly -v_rel (addition commutes).
      const Vec3 spin = cross(s.angular_velocity[i], n * (-ai)) - cross(s.angular_velocity[j], n * aj);
      const Vec3 v_rel = (s.velocity[i] - s.velocity[j]) + spin;
      const Vec3 v_t = v_rel - n * dot(v_rel, n);
      const Vec3 fs = IncrementalShear::update(springs[k], n, v_t, dt, ctx.pairs.k_s(si, sj),
                                               ctx.pairs.mu(si, sj), fn);
      f += n * fn + fs;
      tq += cross(n * (-ai), fs);
    }
    s.force[i] = f;
    s.torque[i] = tq;
  });
}

}  // namespace vem::dem
