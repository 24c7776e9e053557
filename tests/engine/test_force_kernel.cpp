// The frictionless force pass against its formula, written out here one entry at a time:
//   every F starts at +0; for each entry k in list order (a half list of several domains: its
//   interior entries, rows ascending, then its boundary entries, rows ascending), with s its
//   scale, F_i += d s for its row i and, with a half list, F_j -= d s for its partner j,
// with d = minimum image of x_i - x_j, r = |d|, reach = r_i + r_j, s = k (reach - r) / r for
// entries in contact and no term otherwise (r >= reach, or r = 0). The engine buffers the
// contacts and evaluates two at a time where SSE2 is there, and on several threads each thread
// adds only its own particles' terms (force_kernel.hpp); it must give these very bits, for full
// and half lists, odd entry counts per block, coincident particles, pairs across every face of
// the box, and every team size.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "dem/force_kernel.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/rng.hpp"
#include "dem/species.hpp"
#include "dem/step_context.hpp"

namespace vem::dem {
namespace {

struct Packing {
  PeriodicBox box{Vec3{9.0, 7.5, 11.0}};  // m
  PairTable pairs{std::vector<Species>{{"S", 1000.0, 1e3, 0.0, 0.0}, {"V", 100.0, 37.0, 0.0, 0.0}}};
  ParticleState state;

  // n spheres at a volume fraction near 0.5 (random overlaps of a few per cent, several contacts
  // per particle), radii spread around 1 and 0.5 m, listed species by species.
  explicit Packing(std::size_t n) {
    state.resize(n, false);
    Random rng(11);
    const std::size_t n_s = n * 2 / 3;
    const double volume = box.volume();
    const double r_s = std::cbrt(0.5 * volume / (4.18879 * (n_s + 0.125 * static_cast<double>(n - n_s))));
    for (std::size_t i = 0; i < n; ++i) {
      const bool big = i < n_s;
      state.species[i] = big ? 0 : 1;
      state.radius[i] = (big ? r_s : 0.5 * r_s) * (0.8 + 0.2 * rng.uniform());
      state.position[i] = {rng.uniform() * box.edges().x, rng.uniform() * box.edges().y, rng.uniform() * box.edges().z};
    }
    // Coincident particles (r = 0: no force, and no NaN from 0 / 0) and one on a corner.
    state.position[1] = state.position[0];
    state.position[n_s + 1] = state.position[n_s];
    state.position[2] = {0.0, 0.0, 0.0};
  }
};

std::vector<Vec3> reference_forces(const Packing& p, const NeighborList& list, std::size_t& contacts) {
  const ParticleState& s = p.state;
  std::vector<Vec3> f(s.size());
  contacts = 0;
  for (std::size_t k = 0; k < list.entries(); ++k) {
    const std::uint32_t i = list.owners()[k], j = list.indices()[k];
    const Vec3 d = p.box.min_image(s.position[i] - s.position[j]);
    const double r2 = dot(d, d), reach = s.radius[i] + s.radius[j];
    if (!(r2 < reach * reach) || r2 == 0.0) continue;
    ++contacts;
    const double r = std::sqrt(r2);
    const Vec3 term = d * (p.pairs.k_n(s.species[i], s.species[j]) * (reach - r) / r);
    f[i] += term;
    if (list.kind() == ListKind::half) f[j] -= term;
  }
  return f;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// Returns the number of blocks of 64 rows with an odd number of entries (a vector loop's tail).
// The list is built on `build_threads` and the forces computed on the threads set now.
std::size_t expect_formula_bits(std::size_t n, ListKind kind, int build_threads = omp_get_max_threads()) {
  Packing p(n);
  NeighborList list(0.1, kind);
  const int now = omp_get_max_threads();
  omp_set_num_threads(build_threads);
  list.build(p.state, p.box);
  omp_set_num_threads(now);
  std::size_t contacts = 0;
  const std::vector<Vec3> expected = reference_forces(p, list, contacts);
  StepContext ctx{p.state, p.box, p.pairs, list, 1e-3};
  compute_forces(ctx, NoShear{});

  std::size_t odd_blocks = 0, wrapped = 0, coincident = 0;
  for (std::size_t b = 0; b * 64 < n; ++b) odd_blocks += (list.offsets()[std::min(n, b * 64 + 64)] - list.offsets()[b * 64]) % 2;
  const Vec3& l = p.box.edges();
  for (std::size_t k = 0; k < list.entries(); ++k) {
    const Vec3 d = p.state.position[list.owners()[k]] - p.state.position[list.indices()[k]];
    coincident += d.x == 0.0 && d.y == 0.0 && d.z == 0.0;
    wrapped += !(std::fabs(d.x) < l.x / 2 && std::fabs(d.y) < l.y / 2 && std::fabs(d.z) < l.z / 2);
  }
  // The packing exercises what it should: contacts and entries out of contact, pairs across the
  // box's faces, and the coincident pairs (r = 0) in the list.
  EXPECT_GT(contacts, n);
  EXPECT_LT(contacts, list.entries());
  EXPECT_GT(wrapped, 0u);
  EXPECT_EQ(coincident, kind == ListKind::full ? 4u : 2u);  // the two coincident pairs are listed

  std::size_t differ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 &a = p.state.force[i], &b = expected[i];
    const bool same = same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
    if (!same && differ++ < 5)
      ADD_FAILURE() << "particle " << i << ": (" << a.x << ", " << a.y << ", " << a.z << ") against ("
                    << b.x << ", " << b.y << ", " << b.z << ")";
    // Finite everywhere, the coincident particles (0, 1; n_s, n_s + 1) included: the reference
    // gives their pair no force, and the bits above say the engine does the same.
    EXPECT_TRUE(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z)) << "particle " << i;
  }
  EXPECT_EQ(differ, 0u);
  return odd_blocks;
}

TEST(ForceKernel, HalfListGivesTheFormulasBits) {
  std::size_t odd_blocks = 0;
  for (std::size_t n : {300u, 2053u, 5121u}) {
    SCOPED_TRACE(n);
    odd_blocks += expect_formula_bits(n, ListKind::half);
  }
  EXPECT_GT(odd_blocks, 0u);
}

// On several threads each thread adds its own particles' terms: its interior entries', then the
// boundary entries that name them, those across to another thread evaluated by both: the same
// bits at every team size (5121 and 20000 particles are split into domains; 2, 3 and 4 threads
// take them in groups of different sizes).
TEST(ForceKernel, HalfListGivesTheFormulasBitsOnEveryTeam) {
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3, 4})
    for (std::size_t n : {5121u, 20000u}) {
      SCOPED_TRACE(::testing::Message() << threads << " threads, " << n << " particles");
      omp_set_num_threads(threads);
      expect_formula_bits(n, ListKind::half);
      // The team ran: the list's shares are for this team, and every thread's boundary entries
      // include some across to another thread (read from its halo).
      Packing p(n);
      NeighborList list(0.1, ListKind::half);
      list.build(p.state, p.box);
      const ForceShares& shares = list.force_shares();
      EXPECT_EQ(shares.team, threads);
      EXPECT_GT(list.entries(), list.offsets()[n]);  // a boundary part
      for (int t = 0; t < shares.team && threads > 1; ++t) {
        const auto& b = shares.boundary[static_cast<std::size_t>(t)];
        EXPECT_GT(std::count_if(b.begin(), b.end(), [&](const ForceShares::Boundary& e) { return shares.mine(e.i, t) != shares.mine(e.j, t); }), 0)
            << "thread " << t;
      }
    }
  omp_set_num_threads(saved);
}

// The team's shares run in turn on one thread (what vem bench times as the split's work) give
// the parallel pass's bits, for teams of 2 - 4; a list of one share falls back to the pass.
TEST(ForceKernel, SharesInTurnGiveTheParallelPassBits) {
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3, 4}) {
    SCOPED_TRACE(::testing::Message() << threads << " threads");
    omp_set_num_threads(threads);
    Packing p(20000);
    NeighborList list(0.1, ListKind::half);
    list.build(p.state, p.box);
    ASSERT_EQ(list.force_shares().team, threads);
    StepContext ctx{p.state, p.box, p.pairs, list, 1e-3};
    compute_forces(ctx, NoShear{});
    const std::vector<Vec3> parallel = p.state.force;
    for (Vec3& f : p.state.force) f = Vec3{1.0, 2.0, 3.0};  // the pass must overwrite every force
    compute_forces_shares_in_turn(ctx);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < parallel.size(); ++i) {
      const Vec3 &a = p.state.force[i], &b = parallel[i];
      differ += !(same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z));
    }
    EXPECT_EQ(differ, 0u);
  }
  omp_set_num_threads(saved);
}

// A list built for one team and forces computed on another (the thread count changed since the
// build): one thread does it all, the same bits.
TEST(ForceKernel, HalfListBuiltForAnotherTeamGivesTheSameBits) {
  const int saved = omp_get_max_threads();
  for (auto [build, now] : {std::pair{2, 1}, std::pair{1, 2}, std::pair{3, 2}}) {
    SCOPED_TRACE(::testing::Message() << "built on " << build << ", forces on " << now);
    omp_set_num_threads(now);
    expect_formula_bits(20000, ListKind::half, build);
  }
  omp_set_num_threads(saved);
}

TEST(ForceKernel, FullListGivesTheFormulasBits) {
  std::size_t odd_blocks = 0;
  for (std::size_t n : {300u, 2053u}) {
    SCOPED_TRACE(n);
    odd_blocks += expect_formula_bits(n, ListKind::full);
  }
  EXPECT_GT(odd_blocks, 0u);
}

}  // namespace
}  // namespace vem::dem
