#pragma once
// The pair loop, written once. For each particle i it sums the contact forces of its full
// neighbour-list row (no atomics, fixed order), with the normal law and, when the shear policy
// has state, the incremental shear spring and its torque.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact_laws.hpp"
#include "parallel.hpp"
#include "step_context.hpp"

namespace vem::dem {

// Frictionless: F_i = sum_j k_n,ij (r_i + r_j - |d|) d / |d|,  d = minimum image of x_i - x_j.
//
// The square root and the division share one divider unit, which sets the cost; a branch per
// entry (a third of the entries are skin, not contact, in no predictable order) would expose
// their latency at every misprediction. So rows are processed in blocks of kRows particles in
// three passes over a small buffer:
//   1. geometry of every entry; contacts are appended to the buffer without a branch;
//   2. k (reach - r) / r for the buffered contacts: a plain loop the compiler vectorises (sqrtpd,
//      divpd: two contacts per divider operation, IEEE-exact like the scalar ones);
//   3. each row sums its contacts in list order.
// A contact's term and the summation order are those of the one-loop form: same bits.
namespace detail {

struct ContactBuffer {
  static constexpr std::size_t kCapacity = 256;
  double dx[kCapacity], dy[kCapacity], dz[kCapacity];
  double r2[kCapacity], reach[kCapacity], k_n[kCapacity], scale[kCapacity];
  std::uint32_t row[kCapacity];  // particle index
  std::size_t count = 0;

  // Passes 2 and 3 for the buffered contacts; force[row] accumulates.
  void flush(Vec3* force) {
    for (std::size_t m = 0; m < count; ++m) {
      const double r = std::sqrt(r2[m]);
      scale[m] = LinearNormal::force(k_n[m], reach[m] - r) / r;
    }
    for (std::size_t m = 0; m < count; ++m) force[row[m]] += Vec3{dx[m], dy[m], dz[m]} * scale[m];
    count = 0;
  }
};

}  // namespace detail

inline void compute_forces(StepContext& ctx, NoShear) {
  ParticleState& s = ctx.state;
  const std::uint32_t* offsets = ctx.neighbors.offsets().data();
  const std::uint32_t* indices = ctx.neighbors.indices().data();
  const Vec3* position = s.position.data();
  const double* radius = s.radius.data();
  const std::uint8_t* species = s.species.data();
  Vec3* force = s.force.data();
  constexpr std::size_t kRows = 64;
  const std::size_t n = s.size();
  parallel_for((n + kRows - 1) / kRows, [&](std::size_t block) {
    detail::ContactBuffer buf;
    const std::size_t i_end = std::min(n, (block + 1) * kRows);
    for (std::size_t i = block * kRows; i < i_end; ++i) {
      force[i] = Vec3{};
      const Vec3 xi = position[i];
      const double ri = radius[i];
      const double* k_row = ctx.pairs.k_n_row(species[i]);
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = indices[k];
        const Vec3 d = ctx.box.min_image(xi - position[j]);
        const double r2 = dot(d, d);
        const double reach = ri + radius[j];
        const std::size_t c = buf.count;
        buf.dx[c] = d.x, buf.dy[c] = d.y, buf.dz[c] = d.z;
        buf.r2[c] = r2, buf.reach[c] = reach, buf.k_n[c] = k_row[species[j]];
        buf.row[c] = static_cast<std::uint32_t>(i);
        buf.count += static_cast<std::size_t>((r2 < reach * reach) & (r2 > 0.0));
        if (buf.count == detail::ContactBuffer::kCapacity) buf.flush(force);
      }
    }
    buf.flush(force);
  }, kParallelMin / static_cast<long long>(kRows));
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
