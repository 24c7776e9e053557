#pragma once
// The pair loops. Frictionless: each particle sums the contacts of its row, and with a half list
// also the reactions of the pairs other rows hold (no atomics, fixed order). Frictional: full
// rows with the incremental shear spring and its torque.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact_laws.hpp"
#include "contact_scales.hpp"
#include "parallel.hpp"
#include "step_context.hpp"
#include "tight_resize.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace vem::dem {

// Frictionless: F_i = sum_j k_n,ij (r_i + r_j - |d|) d / |d|,  d = minimum image of x_i - x_j.
//
// The square root and the division share one divider unit, which sets the cost; a branch per
// entry (a third of the entries are skin, not contact, in no predictable order) would expose
// their latency at every misprediction. So entries are walked in a flat loop (a loop per row
// would pay a mispredicted exit per row, at 2 - 7 entries a row as much as the arithmetic) into a
// small buffer, and the buffer is flushed in two plain loops:
//   1. geometry of every entry; contacts are appended to the buffer without a branch;
//   2. k (reach - r) / r for the buffered contacts, as many at once as the CPU's widest vector
//      register holds (contact_scales.hpp: IEEE-exact at any width, so the same bits);
//   3. each contact's term d s is added to its row and subtracted from its partner (a half list:
//      one pass, each pair evaluated once), in entry order.
// So every particle's force is the sum, from +0 and in entry order, of the terms of the entries
// that name it; a thread adds only its own particles' (ForceShares), which changes no sum.
namespace detail {

inline constexpr std::uint32_t kElsewhere = 0xffffffffu;  // a term another thread adds (or none)

struct ContactBuffer {
  static constexpr std::size_t kCapacity = 256;
  // d by entry: (x, y) of entry m at dxy[2 m], z at dz[m], so that the pair (x, y) is one
  // register from the walk to the sums (one load and one store of the force's x and y a term).
  double dxy[2 * kCapacity], dz[kCapacity];
  double r2[kCapacity], reach[kCapacity], k_n[kCapacity], scale[kCapacity];
  std::uint32_t row[kCapacity];      // particle that gets +d s
  std::uint32_t partner[kCapacity];  // particle that gets -d s, or kElsewhere
  std::size_t count = 0;
  VectorWidth width = widest_here();  // the divider loop's (contact_scales.hpp: the same bits at any)

  // With kTeam, a partner may be kElsewhere: its term is skipped (another thread adds it); a
  // row is the walking thread's (ForceShares::Boundary puts its particle first). Sent to a
  // scratch sum instead, every such term of a flush went through that one place in turn (a
  // load, an add and a store each, waiting on the last), a chain through memory across the
  // boundary walk's entries. Without kReaction (a full list) partners take nothing.
  template <bool kTeam, bool kReaction>
  void flush(Vec3* force) {
    contact_scales(width, r2, reach, k_n, scale, count);
#if defined(VEM_HAVE_DOUBLE2)
    // The same products, sums and differences per component as the scalar form below, (x, y)
    // in the lanes of one register: the same bits.
    double* f = reinterpret_cast<double*>(force);
    for (std::size_t m = 0; m < count; ++m) {
      const __m128d s = _mm_set1_pd(scale[m]);
      const __m128d t_xy = _mm_mul_pd(_mm_loadu_pd(dxy + 2 * m), s);
      const __m128d t_z = _mm_mul_sd(_mm_load_sd(dz + m), s);
      double* fr = f + 3 * static_cast<std::size_t>(row[m]);
      _mm_storeu_pd(fr, _mm_add_pd(_mm_loadu_pd(fr), t_xy));
      _mm_store_sd(fr + 2, _mm_add_sd(_mm_load_sd(fr + 2), t_z));
      if constexpr (kReaction) {
        if (!kTeam || partner[m] != kElsewhere) {
          double* fp = f + 3 * static_cast<std::size_t>(partner[m]);
          _mm_storeu_pd(fp, _mm_sub_pd(_mm_loadu_pd(fp), t_xy));
          _mm_store_sd(fp + 2, _mm_sub_sd(_mm_load_sd(fp + 2), t_z));
        }
      }
    }
#else
    for (std::size_t m = 0; m < count; ++m) {
      const Vec3 t = Vec3{dxy[2 * m], dxy[2 * m + 1], dz[m]} * scale[m];
      force[row[m]] += t;
      if constexpr (kTeam) {
        if (partner[m] != kElsewhere) force[partner[m]] -= t;
      } else if constexpr (kReaction) {
        force[partner[m]] -= t;
      }
    }
#endif
    count = 0;
  }
};

// What the pair walk reads, taken out of the context once.
struct PairArrays {
  const std::uint32_t* offsets;
  const std::uint32_t* indices;
  const std::uint32_t* owners;
  const Vec3* position;
  const double* radius;
  const std::uint8_t* species;
  std::size_t species_count;
  const double* k_table;
  Vec3* force;

  explicit PairArrays(StepContext& ctx)
      : offsets(ctx.neighbors.offsets().data()),
        indices(ctx.neighbors.indices().data()),
        owners(ctx.neighbors.owners().data()),
        position(ctx.state.position.data()),
        radius(ctx.state.radius.data()),
        species(ctx.state.species.data()),
        species_count(ctx.pairs.species_count()),
        k_table(ctx.pairs.k_n_row(0)),
        force(ctx.state.force.data()) {}
};

// What the walk takes of entry m: its two particles (their radii and species), where their
// positions are read, and the particles whose forces take +d s and -d s (the latter kElsewhere
// where another thread adds it, or none).
struct EntryView {
  std::uint32_t i, j;
  const double* x_i;
  const double* x_j;
  std::uint32_t row, partner;
};

// Entries [m_begin, m_end) into the buffer, `entry(m)` an EntryView. `box` is a copy held by the
// caller: the buffer's double stores could otherwise alias the box's edges, and the compiler
// reloaded them per entry.
template <bool kTeam, bool kReaction, class Entry>
inline void walk(const PairArrays& a, const PeriodicBox& box, std::uint32_t m_begin, std::uint32_t m_end,
                 ContactBuffer& buf, Entry&& entry) {
#if defined(VEM_HAVE_DOUBLE2)
  // min_image's folds lane by lane ((x, y) in one register, z in another): the same bits.
  const __m128d sign = _mm_set1_pd(-0.0);
  const __m128d l_xy = _mm_set_pd(box.edges().y, box.edges().x), h_xy = _mm_set_pd(box.halves().y, box.halves().x);
  const __m128d l_z = _mm_set_sd(box.edges().z), h_z = _mm_set_sd(box.halves().z);
  const __m128d ml_xy = _mm_xor_pd(l_xy, sign), mh_xy = _mm_xor_pd(h_xy, sign);
  const __m128d ml_z = _mm_xor_pd(l_z, sign), mh_z = _mm_xor_pd(h_z, sign);
#endif
  // The count in a register: kept in the buffer, the compiler stored and reloaded it per entry
  // (a store-to-load round trip on the loop's one carried chain).
  std::size_t c = buf.count;
  for (std::uint32_t m = m_begin; m < m_end; ++m) {
    const EntryView e = entry(m);
    const std::uint32_t i = e.i, j = e.j;
#if defined(VEM_HAVE_DOUBLE2)
    const __m128d d_xy =
        PeriodicBox::fold_lanes(_mm_sub_pd(_mm_loadu_pd(e.x_i), _mm_loadu_pd(e.x_j)), l_xy, h_xy, ml_xy, mh_xy);
    const __m128d d_z =
        PeriodicBox::fold_lanes(_mm_sub_sd(_mm_load_sd(e.x_i + 2), _mm_load_sd(e.x_j + 2)), l_z, h_z, ml_z, mh_z);
    const __m128d sq = _mm_mul_pd(d_xy, d_xy);
    const double r2 = (_mm_cvtsd_f64(sq) + _mm_cvtsd_f64(_mm_unpackhi_pd(sq, sq))) + _mm_cvtsd_f64(_mm_mul_sd(d_z, d_z));
    _mm_storeu_pd(buf.dxy + 2 * c, d_xy);
    _mm_store_sd(buf.dz + c, d_z);
#else
    const Vec3 d = box.min_image(Vec3{e.x_i[0], e.x_i[1], e.x_i[2]} - Vec3{e.x_j[0], e.x_j[1], e.x_j[2]});
    const double r2 = dot(d, d);
    buf.dxy[2 * c] = d.x, buf.dxy[2 * c + 1] = d.y, buf.dz[c] = d.z;
#endif
    const double reach = a.radius[i] + a.radius[j];
    buf.r2[c] = r2, buf.reach[c] = reach, buf.k_n[c] = a.k_table[a.species[i] * a.species_count + a.species[j]];
    buf.row[c] = e.row;
    buf.partner[c] = e.partner;
    c += static_cast<std::size_t>((r2 < reach * reach) & (r2 > 0.0));
    if (c == ContactBuffer::kCapacity) {
      buf.count = c;
      buf.flush<kTeam, kReaction>(a.force);
      c = 0;
    }
  }
  buf.count = c;
}

inline const double* flat(const Vec3* x, std::uint32_t p) {
  return reinterpret_cast<const double*>(x) + 3 * static_cast<std::size_t>(p);
}

// Full list, one block of rows: each row sums its own entries.
inline void full_rows(StepContext& ctx, std::size_t block) {
  const PairArrays a(ctx);
  const PeriodicBox box = ctx.box;
  ContactBuffer buf;
  const std::size_t n = ctx.state.size();
  const std::size_t i_begin = block * kForceRows, i_end = std::min(n, (block + 1) * kForceRows);
  for (std::size_t i = i_begin; i < i_end; ++i) a.force[i] = Vec3{};
  walk<false, false>(a, box, a.offsets[i_begin], a.offsets[i_end], buf, [&a](std::uint32_t k) {
    const std::uint32_t i = a.owners[k], j = a.indices[k];
    return EntryView{i, j, flat(a.position, i), flat(a.position, j), i, kElsewhere};
  });
  buf.flush<false, false>(a.force);
}

// Half list on one thread: every entry in the list's order (the interior part, then the
// boundary part), both particles.
inline void half_all(StepContext& ctx) {
  const PairArrays a(ctx);
  const PeriodicBox box = ctx.box;
  ContactBuffer buf;
  const std::size_t n = ctx.state.size();
  for (std::size_t i = 0; i < n; ++i) a.force[i] = Vec3{};
  walk<false, true>(a, box, 0, static_cast<std::uint32_t>(ctx.neighbors.entries()), buf, [&a](std::uint32_t k) {
    const std::uint32_t i = a.owners[k], j = a.indices[k];
    return EntryView{i, j, flat(a.position, i), flat(a.position, j), i, j};
  });
  buf.flush<false, true>(a.force);
}

// Thread t of the shares' team copies its particles that other threads read into their halos
// (ForceShares::exports); they read them after a barrier.
inline void export_halo(const ParticleState& state, ForceShares& shares, int t) {
  const Vec3* x = state.position.data();
  for (const ForceShares::Export& e : shares.exports[static_cast<std::size_t>(t)])
    shares.halo[e.reader][e.slot] = x[e.particle];
}

// Half list, thread t of the shares' team: its rows' interior entries (only its own particles),
// then, once `halo_ready()` returns (the other threads have filled its halo), the boundary
// entries that name one of its particles, in entry order, the others' particles read from the
// halo: each of its particles' sums in the list's order, as half_all makes it.
template <class HaloReady>
inline void half_share(StepContext& ctx, const ForceShares& shares, int t, HaloReady&& halo_ready) {
  const PairArrays a(ctx);
  const PeriodicBox box = ctx.box;
  ContactBuffer buf;
  const auto tu = static_cast<std::size_t>(t);
  const auto& rows = shares.rows[tu];
  for (const ForceShares::Rows& r : rows)
    for (std::uint32_t i = r.begin; i < r.end; ++i) a.force[i] = Vec3{};
  const Vec3* halo = shares.halo[tu].data();
  bool first = true;
  for (const ForceShares::Rows& r : rows) {
    walk<false, true>(a, box, a.offsets[r.begin], a.offsets[r.end], buf, [&a](std::uint32_t k) {
      const std::uint32_t i = a.owners[k], j = a.indices[k];
      return EntryView{i, j, flat(a.position, i), flat(a.position, j), i, j};
    });
    // The halo is lines the other cores have just written: asked for all at once, here, they
    // arrive while the rest of the interior is walked.
    if (first) {
      const char* h = reinterpret_cast<const char*>(halo);
      const std::size_t bytes = shares.halo[tu].size() * sizeof(Vec3);
      for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(h + b);
      first = false;
    }
  }
  halo_ready();
  const ForceShares::Boundary* boundary = shares.boundary[tu].data();
  const auto n = static_cast<std::uint32_t>(ctx.state.size());
  const auto at = [&a, halo, n](std::uint32_t place) { return place < n ? flat(a.position, place) : flat(halo, place - n); };
  walk<true, true>(a, box, 0, static_cast<std::uint32_t>(shares.boundary[tu].size()), buf, [&a, boundary, n, &at](std::uint32_t m) {
    const ForceShares::Boundary& e = boundary[m];
    return EntryView{e.i, e.j, flat(a.position, e.i), at(e.place_j), e.i, e.place_j < n ? e.j : kElsewhere};
  });
  buf.flush<true, true>(a.force);
}

}  // namespace detail

// Full lists split their blocks as parallel_for_blocks does; half lists as the list's
// ForceShares say, for the team of its last build. When the team is another now (the thread count
// changed since the build), one thread does it all: the same sums.
inline void compute_forces(StepContext& ctx, NoShear) {
  const std::size_t n = ctx.state.size();
  if (ctx.neighbors.kind() == ListKind::full) {
    const std::size_t blocks = (n + kForceRows - 1) / kForceRows;
    // Every block splits each species' run alike, so a thread's particles stay in its cache.
    parallel_for_blocks(blocks, [&](std::size_t b) { detail::full_rows(ctx, b); },
                        force_cost_before(ctx.neighbors.offsets(), n), kForceMinBlocks,
                        ctx.neighbors.runs().in_blocks(kForceRows));
    return;
  }
  ForceShares& shares = ctx.neighbors.force_shares();
  if (!shares.split_now(n)) {
    detail::half_all(ctx);
    return;
  }
#pragma omp parallel num_threads(shares.team)
  {
#ifdef _OPENMP
    if (omp_get_num_threads() == shares.team) {
      const int t = omp_get_thread_num();
      detail::export_halo(ctx.state, shares, t);
      detail::half_share(ctx, shares, t, [] {
#pragma omp barrier
      });
    } else if (omp_get_thread_num() == 0) {
      detail::half_all(ctx);
    }
#else
    detail::half_all(ctx);
#endif
  }
}

// A half list's team split run by the calling thread alone, share after share: the same sums as
// compute_forces. What the split costs in work without the parallelism (vem bench's phase
// table): the boundary entries across two threads are evaluated by both, and those entries read
// where their particles are. A list of one share (or a full list) takes compute_forces.
inline void compute_forces_shares_in_turn(StepContext& ctx) {
  ForceShares& shares = ctx.neighbors.force_shares();
  if (ctx.neighbors.kind() != ListKind::half || shares.team < 2 || !shares.covers(ctx.state.size())) {
    compute_forces(ctx, NoShear{});
    return;
  }
  for (int t = 0; t < shares.team; ++t) detail::export_halo(ctx.state, shares, t);
  for (int t = 0; t < shares.team; ++t) detail::half_share(ctx, shares, t, [] {});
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
