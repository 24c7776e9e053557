#pragma once
// The pair loops. Frictionless: each particle sums the contacts of its row, and with a half list
// also the reactions of the pairs other rows hold (no atomics, fixed order). Frictional: full
// rows with the incremental shear spring and its torque.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact_laws.hpp"
#include "parallel.hpp"
#include "step_context.hpp"
#include "tight_resize.hpp"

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
  std::uint32_t row[kCapacity];    // particle index
  std::uint32_t entry[kCapacity];  // list entry (half lists)
  std::size_t count = 0;

  // Passes 2 and 3 for the buffered contacts; force[row] accumulates. With `pair_scale` (half
  // lists) each contact's scale is kept by entry for its partner's reaction.
  void flush(Vec3* force, double* pair_scale) {
    for (std::size_t m = 0; m < count; ++m) {
      const double r = std::sqrt(r2[m]);
      scale[m] = LinearNormal::force(k_n[m], reach[m] - r) / r;
    }
    for (std::size_t m = 0; m < count; ++m) force[row[m]] += Vec3{dx[m], dy[m], dz[m]} * scale[m];
    if (pair_scale != nullptr)
      for (std::size_t m = 0; m < count; ++m) pair_scale[entry[m]] = scale[m];
    count = 0;
  }
};

// Pass 1 over the rows of one block: the rows' own contacts, walked as one flat loop over the
// block's entries (a loop per row would pay a mispredicted exit per row, at 2 - 7 entries per
// row as much as the arithmetic). With a half list, every entry's scale is also stored (0 for
// entries not in contact) for pass 2.
inline void row_block_forces(StepContext& ctx, std::size_t block, std::size_t rows, double* pair_scale) {
  ParticleState& s = ctx.state;
  const std::uint32_t* offsets = ctx.neighbors.offsets().data();
  const std::uint32_t* indices = ctx.neighbors.indices().data();
  const std::uint32_t* owners = ctx.neighbors.owners().data();
  const Vec3* position = s.position.data();
  const double* radius = s.radius.data();
  const std::uint8_t* species = s.species.data();
  const std::size_t species_count = ctx.pairs.species_count();
  const double* k_table = ctx.pairs.k_n_row(0);
  Vec3* force = s.force.data();
  // A copy: the buffer's and the scales' double stores could otherwise alias the box's edges,
  // and the compiler reloaded them for every entry.
  const PeriodicBox box = ctx.box;
  ContactBuffer buf;
  const std::size_t i_begin = block * rows, i_end = std::min(s.size(), (block + 1) * rows);
  for (std::size_t i = i_begin; i < i_end; ++i) force[i] = Vec3{};
  for (std::uint32_t k = offsets[i_begin]; k < offsets[i_end]; ++k) {
    const std::uint32_t i = owners[k], j = indices[k];
    const Vec3 d = box.min_image(position[i] - position[j]);
    const double r2 = dot(d, d);
    const double reach = radius[i] + radius[j];
    const std::size_t c = buf.count;
    buf.dx[c] = d.x, buf.dy[c] = d.y, buf.dz[c] = d.z;
    buf.r2[c] = r2, buf.reach[c] = reach, buf.k_n[c] = k_table[species[i] * species_count + species[j]];
    buf.row[c] = i;
    buf.entry[c] = k;
    if (pair_scale != nullptr) pair_scale[k] = 0.0;
    buf.count += static_cast<std::size_t>((r2 < reach * reach) & (r2 > 0.0));
    if (buf.count == ContactBuffer::kCapacity) buf.flush(force, pair_scale);
  }
  buf.flush(force, pair_scale);
}

}  // namespace detail

// How the frictionless passes split among threads (parallel_for_blocks): blocks of kForceRows
// rows, threaded from kForceMinBlocks blocks on, each block's cost its entries plus a row's fixed
// work counted as one entry (`first`: a row's or a partner's first entry, n + 1 of them). Public
// so that a model of the split (vem bench's traffic table) replays this very split.
inline constexpr std::size_t kForceRows = 64;
inline constexpr long long kForceMinBlocks = kParallelMin / static_cast<long long>(kForceRows);
inline auto force_cost_before(const std::vector<std::uint32_t>& first, std::size_t n) {
  return [&first, n](std::size_t b) {
    const std::size_t i = std::min(n, b * kForceRows);
    return static_cast<std::size_t>(first[i]) + i;
  };
}

// `pair_scale` is the half list's per-entry scratch (one double per entry), kept by the caller.
inline void compute_forces(StepContext& ctx, NoShear, std::vector<double>& pair_scale) {
  constexpr std::size_t kRows = kForceRows;
  const std::size_t n = ctx.state.size();
  const std::size_t blocks = (n + kRows - 1) / kRows;
  const long long min_blocks = kForceMinBlocks;
  auto cost_of = [n](const std::vector<std::uint32_t>& first) { return force_cost_before(first, n); };
  const auto rows_cost = cost_of(ctx.neighbors.offsets());
  // Every pass splits each species' run alike, so a thread's particles stay in its cache.
  const Segments runs = ctx.neighbors.runs().in_blocks(kRows);
  if (ctx.neighbors.kind() == ListKind::full) {
    parallel_for_blocks(blocks, [&](std::size_t b) { detail::row_block_forces(ctx, b, kRows, nullptr); },
                        rows_cost, min_blocks, runs);
    return;
  }
  // Half list. Pass 1: each pair once, in the row that holds it. Pass 2: particle j takes
  // the reaction -d s of every pair that row i holds, d recomputed from the same operands, so it
  // is the exact negative of i's term (Newton's third law to the last bit). Each particle's sum
  // runs in a fixed order (own row, then owners ascending) whatever the thread count.
  resize_tight(pair_scale, ctx.neighbors.entries());
  double* scale = pair_scale.data();
  parallel_for_blocks(blocks, [&](std::size_t b) { detail::row_block_forces(ctx, b, kRows, scale); },
                      rows_cost, min_blocks, runs);
  const Vec3* position = ctx.state.position.data();
  Vec3* force = ctx.state.force.data();
  const std::uint32_t* indices = ctx.neighbors.indices().data();
  const std::uint32_t* first = ctx.neighbors.partner_offsets().data();
  const std::uint32_t* owners = ctx.neighbors.owners().data();
  const std::uint32_t* partners = ctx.neighbors.partner_entries().data();
  parallel_for_blocks(blocks, [&](std::size_t b) {  // flat over the block's partner entries, j ascending
    const PeriodicBox box = ctx.box;  // a copy, as in pass 1: the force stores could alias it
    const std::size_t j_begin = b * kRows, j_end = std::min(n, (b + 1) * kRows);
    for (std::uint32_t m = first[j_begin]; m < first[j_end]; ++m) {
      const std::uint32_t k = partners[m], j = indices[k];
      force[j] -= box.min_image(position[owners[k]] - position[j]) * scale[k];
    }
  }, cost_of(ctx.neighbors.partner_offsets()), min_blocks, runs);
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
