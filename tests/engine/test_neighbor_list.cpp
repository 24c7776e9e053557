// The Verlet-list force path against a brute-force all-pairs minimum-image computation, at every
// step of 1000-step trajectories with radius growth every 50 steps, for radius ratios 1:200 and
// 3:1. The engine's force array after advance(1) holds F(n) at x(n), so each step stores x(n) and
// r(n) before the step and recomputes the forces there independently.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dem/spatial_order.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

struct Growth {
  std::uint8_t species;
  double factor;  // radius multiplied by this every `every` steps
};

struct TrajectoryStats {
  std::vector<std::size_t> contacts_per_pair;  // summed over all steps
  std::size_t builds = 0;
  std::size_t growths = 0;
};

std::vector<std::uint32_t> row_of(const NeighborList& list, std::uint32_t i) {
  std::vector<std::uint32_t> row;
  for (const auto part : list.row_parts(i)) row.insert(row.end(), part.begin(), part.end());
  return row;
}

bool in_row(const NeighborList& list, std::uint32_t i, std::uint32_t j) {
  const auto row = row_of(list, i);
  return std::find(row.begin(), row.end(), j) != row.end();
}

// Pair (i, j) is listed: in both rows of a full list; in exactly one row of a half list.
bool listed(const NeighborList& list, std::uint32_t i, std::uint32_t j) {
  if (list.kind() == ListKind::full) return in_row(list, i, j) && in_row(list, j, i);
  return in_row(list, i, j) != in_row(list, j, i);
}

// The list's two parts and the force pass's shares. Interior entries (before offsets()[n]) join
// two particles of one domain, boundary entries (after it) two domains, each part rows
// ascending; a team takes whole domains (thread domain * team / kForceDomains), and every
// particle belongs to one thread, whose stretches are ascending, disjoint and cover every
// particle; boundary[t] is exactly the boundary entries, in order, that name one of t's
// particles, each read where it is (itself when t's, else n + its slot); remote[t] is exactly
// the particles, ascending, of other threads that those entries name, and the exporters fill
// every slot of every halo exactly once, each with one of its own particles.
void expect_shares_well_formed(const NeighborList& list) {
  const ForceShares& sh = list.force_shares();
  const std::size_t n = list.particle_count();
  const auto& domain = list.domain_of_block();
  const auto& offsets = list.offsets();
  const auto& boundary_offsets = list.boundary_offsets();
  ASSERT_EQ(domain.size(), (n + kForceRows - 1) / kForceRows);
  ASSERT_EQ(boundary_offsets.size(), n + 1);
  EXPECT_EQ(boundary_offsets[0], offsets[n]);
  EXPECT_EQ(boundary_offsets[n], list.entries());
  auto domain_of = [&](std::uint32_t p) { return domain[p / kForceRows]; };
  std::size_t wrong_part = 0, wrong_row = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      wrong_part += domain_of(list.indices()[k]) != domain_of(i);
      wrong_row += list.owners()[k] != i;
    }
    for (std::uint32_t k = boundary_offsets[i]; k < boundary_offsets[i + 1]; ++k) {
      wrong_part += domain_of(list.indices()[k]) == domain_of(i);
      wrong_row += list.owners()[k] != i;
    }
  }
  EXPECT_EQ(wrong_part, 0u) << "entries in the wrong part";
  EXPECT_EQ(wrong_row, 0u) << "entries under the wrong row";
  ASSERT_GE(sh.team, 1);
  ASSERT_EQ(sh.rows.size(), static_cast<std::size_t>(sh.team));
  ASSERT_EQ(sh.remote.size(), static_cast<std::size_t>(sh.team));
  ASSERT_EQ(sh.boundary.size(), static_cast<std::size_t>(sh.team));
  ASSERT_EQ(sh.thread_of_block.size(), domain.size());
  for (std::size_t b = 0; b < domain.size(); ++b)
    EXPECT_EQ(sh.thread_of_block[b], domain[b] * sh.team / kForceDomains) << "block " << b;
  std::vector<int> covered(n, 0);
  for (int t = 0; t < sh.team; ++t) {
    std::uint32_t last_end = 0;
    for (const ForceShares::Rows& r : sh.rows[static_cast<std::size_t>(t)]) {
      EXPECT_LT(r.begin, r.end);
      EXPECT_GE(r.begin, last_end);
      last_end = r.end;
      for (std::uint32_t i = r.begin; i < r.end && i < n; ++i) {
        ++covered[i];
        EXPECT_TRUE(sh.mine(i, t)) << i;
      }
    }
  }
  EXPECT_EQ(std::count(covered.begin(), covered.end(), 1), static_cast<std::ptrdiff_t>(n));
  if (sh.team == 1) return;
  ASSERT_EQ(sh.exports.size(), static_cast<std::size_t>(sh.team));
  ASSERT_EQ(sh.halo.size(), static_cast<std::size_t>(sh.team));
  std::vector<std::vector<int>> filled(static_cast<std::size_t>(sh.team));
  for (int t = 0; t < sh.team; ++t) {
    const auto tu = static_cast<std::size_t>(t);
    std::vector<std::uint32_t> read;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> expected;
    for (std::size_t k = offsets[n]; k < list.entries(); ++k) {
      const std::uint32_t i = list.owners()[k], j = list.indices()[k];
      if (!sh.mine(i, t) && !sh.mine(j, t)) continue;
      expected.emplace_back(i, j);
      if (!sh.mine(i, t)) read.push_back(i);
      if (!sh.mine(j, t)) read.push_back(j);
    }
    std::sort(read.begin(), read.end());
    read.erase(std::unique(read.begin(), read.end()), read.end());
    const auto& remote = sh.remote[tu];
    EXPECT_EQ(remote, read) << "thread " << t;
    EXPECT_FALSE(read.empty()) << "thread " << t << ": two threads' particles must meet somewhere";
    ASSERT_EQ(sh.boundary[tu].size(), expected.size()) << "thread " << t;
    std::size_t wrong = 0;
    auto right_place = [&](std::uint32_t p, std::uint32_t place) {
      return sh.mine(p, t) ? place == p : place >= n && place - n < remote.size() && remote[place - n] == p;
    };
    // t's particle first: the entry's row, or its partner where the row is another thread's.
    for (std::size_t m = 0; m < expected.size(); ++m) {
      const ForceShares::Boundary& e = sh.boundary[tu][m];
      const auto [row, partner] = expected[m];
      const bool swapped = !sh.mine(row, t);
      wrong += e.i != (swapped ? partner : row) || e.j != (swapped ? row : partner) || !right_place(e.j, e.place_j);
    }
    EXPECT_EQ(wrong, 0u) << "thread " << t << ": boundary entries out of order, not the thread's particle first, "
                            "or read from the wrong place";
    EXPECT_EQ(sh.halo[tu].size(), remote.size());
    filled[tu].assign(remote.size(), 0);
  }
  for (int u = 0; u < sh.team; ++u)
    for (const ForceShares::Export& e : sh.exports[static_cast<std::size_t>(u)]) {
      ASSERT_LT(e.reader, filled.size());
      ASSERT_LT(e.slot, filled[e.reader].size());
      EXPECT_TRUE(sh.mine(e.particle, u)) << "thread " << u << " exports particle " << e.particle;
      EXPECT_EQ(sh.remote[e.reader][e.slot], e.particle);
      ++filled[e.reader][e.slot];
    }
  for (int t = 0; t < sh.team; ++t) {
    const auto& f = filled[static_cast<std::size_t>(t)];
    EXPECT_EQ(std::count(f.begin(), f.end(), 1), static_cast<std::ptrdiff_t>(f.size())) << "halo of thread " << t;
  }
}

// The list has no self entries or duplicates; a full list is symmetric; a half list holds each
// pair in one row only, and its force shares are well formed.
void expect_well_formed(const NeighborList& list) {
  ASSERT_EQ(list.owners().size(), list.entries());
  for (std::uint32_t i = 0; i < list.particle_count(); ++i) {
    auto row = row_of(list, i);
    std::sort(row.begin(), row.end());
    EXPECT_EQ(std::adjacent_find(row.begin(), row.end()), row.end()) << "duplicate in row " << i;
    for (std::uint32_t j : row) {
      EXPECT_NE(j, i);
      if (list.kind() == ListKind::full) {
        EXPECT_TRUE(in_row(list, j, i)) << i << "-" << j;
      } else {
        EXPECT_FALSE(in_row(list, j, i)) << i << "-" << j << " listed twice";
      }
    }
  }
  expect_shares_well_formed(list);
}

TrajectoryStats run_against_brute_force(System& sys, std::size_t steps, std::size_t every,
                                        const std::vector<Growth>& growth) {
  TrajectoryStats stats;
  const std::size_t ns = sys.pairs().species_count();
  stats.contacts_per_pair.assign(ns * ns, 0);
  std::size_t force_failures = 0, list_failures = 0;
  for (std::size_t step = 0; step < steps; ++step) {
    if (step > 0 && step % every == 0) {
      for (const Growth& g : growth) {
        double r = 0;
        for (std::size_t i = 0; i < sys.state().size(); ++i)
          if (sys.state().species[i] == g.species) r = sys.state().radius[i];
        sys.set_species_radius(g.species, r * g.factor);
      }
      ++stats.growths;
    }
    const std::vector<Vec3> x = sys.state().position;
    const std::vector<double> r = sys.state().radius;
    const std::vector<std::uint8_t> sp = sys.state().species;
    sys.advance(1);
    const test::PairForces bf = test::brute_force(x, r, sp, sys.box(), sys.pairs());
    const auto& f = sys.state().force;
    for (std::size_t i = 0; i < x.size(); ++i) {
      // Same per-pair arithmetic, different summation order: round-off of the sum only.
      const double tol = 1e-12 * bf.scale[i];
      if (!(norm(f[i] - bf.force[i]) <= tol) && force_failures++ < 5)
        ADD_FAILURE() << "step " << step << " particle " << i << " species " << int(sp[i])
                      << ": engine (" << f[i].x << "," << f[i].y << "," << f[i].z << ") brute ("
                      << bf.force[i].x << "," << bf.force[i].y << "," << bf.force[i].z << ")";
    }
    // Every pair in contact at x(n) is in the list used for step n.
    const NeighborList& list = sys.neighbors();
    for (const auto& [i, j] : bf.contact_pairs)
      if (!listed(list, i, j) && list_failures++ < 5)
        ADD_FAILURE() << "step " << step << ": contact " << i << "-" << j << " missing from the list";
    for (std::size_t k = 0; k < bf.contacts_per_pair.size(); ++k)
      stats.contacts_per_pair[k] += bf.contacts_per_pair[k];
  }
  EXPECT_EQ(force_failures, 0u);
  EXPECT_EQ(list_failures, 0u);
  // Frictionless scenes run on a half list.
  EXPECT_EQ(sys.neighbors().kind(), sys.frictional() ? ListKind::full : ListKind::half);
  expect_well_formed(sys.neighbors());
  stats.builds = sys.neighbors().builds();
  return stats;
}

TEST(NeighborList, MatchesBruteForceAtRatio1to200WithGrowth) {
  // Species 0: R = 1; species 1: r = 0.005 R (the paper's initial voids), grown by 15% every 50
  // steps (to 0.07 R). Masses floored at r = 0.3 R so that both species move within 1000 steps.
  const std::vector<Species> sp = {{"S", 1000.0, 1e4, 0.0, 0.0}, {"V", 1000.0, 2e4, 0.0, 0.0}};
  auto cfg = make_config(sp, PeriodicBox::cube(8.0), 0.1, DampingKind::none, 0.0, 0.5,
                         InertiaKind::floor);
  cfg.inertia.floor_radius = 0.3;
  Random rng(12345);
  ParticleState st = test::random_scene(rng, cfg.box, {{0, 1.0, 50}, {1, 0.005, 150}}, 0.9, 0.2);
  // Clumps of four voids inside a ball of radius 0.004: void-void contacts from the start.
  for (int c = 0; c < 10; ++c) {
    const Vec3 centre{rng.uniform(0, 8), rng.uniform(0, 8), rng.uniform(0, 8)};
    for (int q = 0; q < 4; ++q) {
      st.position.push_back(centre + Vec3{rng.uniform(-0.004, 0.004), rng.uniform(-0.004, 0.004),
                                          rng.uniform(-0.004, 0.004)});
      st.radius.push_back(0.005);
      st.species.push_back(1);
      st.velocity.push_back({rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)});
    }
  }
  System sys(cfg, st);
  const TrajectoryStats s = run_against_brute_force(sys, 1000, 50, {{1, 1.15}});
  EXPECT_EQ(s.growths, 19u);
  EXPECT_GT(s.builds, s.growths + 20) << "motion never invalidated the list";
  EXPECT_LT(s.builds, 900u) << "every step rebuilt: stale lists never exercised";
  EXPECT_GT(s.contacts_per_pair[0 * 2 + 0], 0u);
  EXPECT_GT(s.contacts_per_pair[0 * 2 + 1], 0u);
  EXPECT_GT(s.contacts_per_pair[1 * 2 + 1], 0u);
}

TEST(NeighborList, MatchesBruteForceAtRatio3to1WithGrowth) {
  // Species 0: R = 1; species 1: 3 R; both grown by 0.4% every 50 steps (ratio kept).
  // Minimum image: 2 * 3 * 1.004^19 + 0.2 = 6.68 < 7 = l/2.
  const std::vector<Species> sp = {{"S", 1000.0, 1e4, 0.0, 0.0}, {"B", 500.0, 3e4, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(14.0), 0.2, DampingKind::none, 0.0, 0.5);
  Random rng(777);
  const ParticleState st =
      test::random_scene(rng, cfg.box, {{1, 3.0, 6}, {0, 1.0, 120}}, 0.85, 0.2);
  System sys(cfg, st);
  const TrajectoryStats s = run_against_brute_force(sys, 1000, 50, {{0, 1.004}, {1, 1.004}});
  EXPECT_EQ(s.growths, 19u);
  EXPECT_GT(s.builds, s.growths + 20) << "motion never invalidated the list";
  EXPECT_LT(s.builds, 900u) << "every step rebuilt: stale lists never exercised";
  EXPECT_GT(s.contacts_per_pair[0 * 2 + 0], 0u);
  EXPECT_GT(s.contacts_per_pair[0 * 2 + 1], 0u);
  EXPECT_GT(s.contacts_per_pair[1 * 2 + 1], 0u);
}

class ListKinds : public ::testing::TestWithParam<ListKind> {};

TEST_P(ListKinds, ListsEveryPairWithinCutoffAtBuild) {
  // Directly on NeighborList: after build, (i, j) is listed if |d| < r_i + r_j + skin and not if
  // |d| >= r_i + r_j + skin + margin (the float copy's rounding bound), and needs_rebuild trips
  // exactly when the two largest displacements plus growths reach the skin.
  const PeriodicBox box = PeriodicBox::cube(10.0);
  Random rng(99);
  ParticleState st = test::random_scene(rng, box, {{0, 0.4, 200}, {1, 0.05, 300}, {2, 1.2, 4}}, 0.0, 0.0);
  for (std::size_t i = 0; i < st.size(); ++i) st.force.push_back({});
  const double skin = 0.15;
  NeighborList list(skin, GetParam());
  EXPECT_TRUE(list.needs_rebuild(st, box));
  list.build(st, box);
  EXPECT_FALSE(list.needs_rebuild(st, box));
  EXPECT_EQ(list.margin(), std::ldexp(10.0, -21));  // l_max 2^-21: 3e-5 of this skin
  std::size_t inside_pairs = 0, near_pairs = 0;
  for (std::uint32_t i = 0; i < st.size(); ++i)
    for (std::uint32_t j = i + 1; j < st.size(); ++j) {
      const Vec3 d = test::nearest_image(st.position[i] - st.position[j], box.edges());
      const double cut = st.radius[i] + st.radius[j] + skin;
      const bool inside = dot(d, d) < cut * cut;
      const bool near = dot(d, d) < (cut + list.margin()) * (cut + list.margin());
      if (inside) {
        EXPECT_TRUE(listed(list, i, j)) << i << "-" << j;
      }
      if (!near) {
        EXPECT_FALSE(listed(list, i, j)) << i << "-" << j;
      }
      inside_pairs += inside;
      near_pairs += near;
    }
  const std::size_t per_pair = GetParam() == ListKind::full ? 2 : 1;
  EXPECT_GE(list.entries(), per_pair * inside_pairs);
  EXPECT_LE(list.entries(), per_pair * near_pairs);
  EXPECT_GT(inside_pairs, 100u);
  expect_well_formed(list);
  // One particle alone may move almost the whole skin: no other moved to meet it (the rest are
  // within the float rounding, under margin, of their reference).
  ParticleState moved = st;
  moved.position[3] = box.wrap(moved.position[3] + Vec3{0.0, 0.1499, 0.0});
  EXPECT_FALSE(list.needs_rebuild(moved, box));
  moved.position[3] = box.wrap(st.position[3] + Vec3{0.0, 0.1501, 0.0});
  EXPECT_TRUE(list.needs_rebuild(moved, box));
  // Two particles just under half the skin each keep the list; growth taking their sum past it
  // does not.
  moved = st;
  moved.position[3] = box.wrap(moved.position[3] + Vec3{0.0, 0.0749, 0.0});
  moved.position[7] = box.wrap(moved.position[7] + Vec3{-0.0749, 0.0, 0.0});
  EXPECT_FALSE(list.needs_rebuild(moved, box));
  moved.radius[3] += 0.0004;
  EXPECT_TRUE(list.needs_rebuild(moved, box));
  // Across the boundary the displacement is measured by minimum image.
  ParticleState across = st;
  across.position[0] = {9.99, 5, 5};
  list.build(across, box);
  across.position[0] = {0.05, 5, 5};  // moved 0.06 through the face
  EXPECT_FALSE(list.needs_rebuild(across, box));
}

TEST_P(ListKinds, TwoParticlesHeadOnTripTheRuleJustBeforeTheyTouch) {
  // Two spheres of radius 0.5 on the x axis, 2e-5 beyond the listing cut (1 + skin, widened by
  // margin ~ 5e-6): not listed. Each moves toward the other by s, so they touch once 2 s passes
  // skin + 2e-5. The rule (the two largest displacements sum to the skin) must trip before that,
  // and no sooner than the sum reaches the skin; one particle alone may cover almost the whole
  // skin, since the other is still where the list saw it. Once next to a face, once across it.
  const PeriodicBox box = PeriodicBox::cube(10.0);
  const double skin = 0.15, gap = 2e-5;
  for (const double x0 : {3.0, 9.6}) {
    ParticleState st;
    st.resize(2, false);
    st.position = {{x0, 5.0, 5.0}, box.wrap(Vec3{x0 + 1.0 + skin + gap, 5.0, 5.0})};
    st.radius = {0.5, 0.5};
    NeighborList list(skin, GetParam());
    list.build(st, box);
    ASSERT_LT(2 * list.margin(), gap);
    EXPECT_EQ(list.entries(), 0u) << x0;
    auto approach = [&](double s0, double s1) {
      ParticleState m = st;
      m.position[0] = box.wrap(st.position[0] + Vec3{s0, 0.0, 0.0});
      m.position[1] = box.wrap(st.position[1] - Vec3{s1, 0.0, 0.0});
      return m;
    };
    auto touching = [&](const ParticleState& m) {
      return norm(box.min_image(m.position[0] - m.position[1])) < m.radius[0] + m.radius[1];
    };
    const ParticleState apart = approach(0.0749, 0.0749), met = approach(0.0751, 0.0751);
    EXPECT_FALSE(touching(apart));
    EXPECT_FALSE(list.needs_rebuild(apart, box)) << x0;
    EXPECT_TRUE(touching(met));
    EXPECT_TRUE(list.needs_rebuild(met, box)) << x0;
    // The rule measures the sum, not the larger of the two twice.
    const ParticleState alone = approach(0.1499, 0.0), both = approach(0.1, 0.0501);
    EXPECT_FALSE(touching(alone));
    EXPECT_FALSE(list.needs_rebuild(alone, box)) << x0;
    EXPECT_TRUE(list.needs_rebuild(both, box)) << x0;
    const NeighborList::Displacement d = list.displacement(both, box);
    EXPECT_NEAR(d.worst, 0.1, 1e-6);
    EXPECT_NEAR(d.pair, 0.1501, 1e-6);
  }
}

TEST(NeighborList, ForceSharesOfTwoToFourThreadsNameEachThreadsBoundaryEntriesRemoteParticlesAndHalo) {
  // The force pass's split for teams of 2 - 4 (expect_shares_well_formed: the list's parts, the
  // stretches, the boundary entries and the remote particles each thread reads, against their
  // definitions).
  const PeriodicBox box = PeriodicBox::cube(24.0);
  Random rng(8);
  const ParticleState st = test::random_scene(rng, box, {{0, 0.5, 3000}, {1, 0.25, 2000}}, 0.0, 0.0);
  const int saved_threads = omp_get_max_threads();
  for (int threads : {2, 3, 4}) {
    omp_set_num_threads(threads);
    NeighborList list(0.1, ListKind::half);
    list.build(st, box);
    EXPECT_EQ(list.force_shares().team, threads);
    expect_shares_well_formed(list);
  }
  omp_set_num_threads(saved_threads);
}

TEST(NeighborList, TheListsPartsAndDomainsDoNotDependOnTheTeam) {
  // The order of each particle's force sum is the list's: its domains, parts and entries must be
  // the same whatever team built it (1 - 4 threads), and a half list this size has both parts.
  const PeriodicBox box = PeriodicBox::cube(24.0);
  Random rng(9);
  const ParticleState st = test::random_scene(rng, box, {{0, 0.5, 3000}, {1, 0.25, 2000}}, 0.0, 0.0);
  const int saved_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  NeighborList one(0.1, ListKind::half);
  one.build(st, box);
  EXPECT_GT(one.offsets()[st.size()], 0u);
  EXPECT_GT(one.entries(), one.offsets()[st.size()]);
  const auto& d = one.domain_of_block();
  EXPECT_EQ(*std::max_element(d.begin(), d.end()), kForceDomains - 1);
  for (int threads : {2, 3, 4}) {
    SCOPED_TRACE(threads);
    omp_set_num_threads(threads);
    NeighborList list(0.1, ListKind::half);
    list.build(st, box);
    EXPECT_EQ(list.domain_of_block(), one.domain_of_block());
    EXPECT_EQ(list.offsets(), one.offsets());
    EXPECT_EQ(list.boundary_offsets(), one.boundary_offsets());
    EXPECT_EQ(list.indices(), one.indices());
    EXPECT_EQ(list.owners(), one.owners());
  }
  omp_set_num_threads(saved_threads);
}

TEST(NeighborList, TheDomainsArePlacesTheSameForEverySpecies) {
  // Structural particles fill the box, voids only its lower half, each species in Morton order
  // (as the protocol places them). Cut by each run's own cost, the voids' domains would all lie
  // in the lower half, beside the structural domains of the lower half and of the upper: the
  // pairs between them boundary entries. As places, along the curve (each block at the median
  // code of every fourth of its particles) the domains ascend across both runs, and each holds
  // an eighth of the list's cost (a row's entries plus one) to within one block's.
  const PeriodicBox box = PeriodicBox::cube(24.0);
  Random rng(21);
  ParticleState st = test::random_scene(rng, box, {{0, 0.5, 3000}}, 0.0, 0.0);
  const ParticleState voids = test::random_scene(rng, PeriodicBox({24.0, 24.0, 12.0}), {{1, 0.25, 1500}}, 0.0, 0.0);
  for (std::size_t begin : {std::size_t{0}, st.size()}) {
    const ParticleState& from = begin == 0 ? st : voids;
    const auto order = morton_order(from.position, box);
    ParticleState sorted = from;
    apply_order(sorted.position, order);
    if (begin == 0) {
      st = sorted;
      continue;
    }
    st.position.insert(st.position.end(), sorted.position.begin(), sorted.position.end());
    st.radius.insert(st.radius.end(), sorted.radius.begin(), sorted.radius.end());
    st.species.insert(st.species.end(), sorted.species.begin(), sorted.species.end());
  }
  NeighborList list(0.1, ListKind::half);
  list.build(st, box);
  const auto& domain = list.domain_of_block();
  const std::size_t n = st.size(), blocks = domain.size();
  std::vector<std::uint32_t> median(blocks);
  std::vector<double> cost(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    std::vector<std::uint32_t> codes;
    for (std::size_t i = b * kForceRows; i < std::min(n, (b + 1) * kForceRows); ++i) {
      if ((i - b * kForceRows) % 4 == 0) codes.push_back(morton_code(st.position[i], box));
      cost[b] += static_cast<double>(list.row_size(i) + 1);
    }
    std::nth_element(codes.begin(), codes.begin() + static_cast<std::ptrdiff_t>(codes.size() / 2), codes.end());
    median[b] = codes[codes.size() / 2];
  }
  std::size_t out_of_order = 0;
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t c = 0; c < blocks; ++c) out_of_order += median[b] < median[c] && domain[b] > domain[c];
  EXPECT_EQ(out_of_order, 0u);
  const std::size_t first_void_block = 3000 / kForceRows + 1;
  EXPECT_LT(*std::max_element(domain.begin() + static_cast<std::ptrdiff_t>(first_void_block), domain.end()), kForceDomains - 1)
      << "the voids' blocks reach the last domain, in the upper half";
  std::vector<double> domain_cost(kForceDomains, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) domain_cost[domain[b]] += cost[b];
  const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
  const double widest = *std::max_element(cost.begin(), cost.end());
  for (int d = 0; d < kForceDomains; ++d) EXPECT_NEAR(domain_cost[static_cast<std::size_t>(d)], total / kForceDomains, widest) << d;
  expect_shares_well_formed(list);
}

TEST_P(ListKinds, BuildInsideAnotherParallelRegionScansEveryRow) {
  // A build asks for every thread. Inside another parallel region it gets a team of one, and it
  // must split the rows among the threads that came: split among the two it asked for, the
  // thread that came would scan half the rows and leave the rest empty.
  const PeriodicBox box = PeriodicBox::cube(24.0);
  Random rng(5);
  const ParticleState st = test::random_scene(rng, box, {{0, 0.5, 3000}, {1, 0.25, 2000}}, 0.0, 0.0);
  ASSERT_GE(st.size(), static_cast<std::size_t>(kParallelMin));  // large enough to thread
  const int saved_threads = omp_get_max_threads();
  const int saved_levels = omp_get_max_active_levels();
  omp_set_num_threads(2);
  omp_set_max_active_levels(1);  // no nested teams: the inner region runs on one thread
  NeighborList outside(0.1, GetParam());
  outside.build(st, box);
  NeighborList inner_a(0.1, GetParam()), inner_b(0.1, GetParam());
  NeighborList* inner[2] = {&inner_a, &inner_b};
#pragma omp parallel num_threads(2)
  inner[omp_get_thread_num() % 2]->build(st, box);
  omp_set_max_active_levels(saved_levels);
  omp_set_num_threads(saved_threads);
  EXPECT_GT(outside.entries(), st.size() / 2);  // a scene with pairs to list
  for (const NeighborList* list : inner) {
    if (list->offsets().empty()) continue;  // the outer region came with one thread
    EXPECT_EQ(list->offsets(), outside.offsets());
    EXPECT_EQ(list->boundary_offsets(), outside.boundary_offsets());
    EXPECT_EQ(list->indices(), outside.indices());
    expect_well_formed(*list);
  }
  EXPECT_FALSE(inner_a.offsets().empty());
}

TEST_P(ListKinds, MeasuresFromTheFloatCopyAndListsBySpeciesLargestRadius) {
  // The rule's reference is the scan's float copy of the positions, and each particle is listed
  // as large as the largest of its species, R_a. Right after a build the measure is the float
  // rounding (within margin) and no particle has grown; a particle smaller than R_a may move up to
  // skin + R_a - r_i (less the others' rounding) before the rule trips, and no contact is missed
  // while it does.
  const PeriodicBox box = PeriodicBox::cube(10.0);
  Random rng(17);
  // Species 0 holds two radii; species 1 one.
  ParticleState st = test::random_scene(rng, box, {{0, 0.4, 150}, {0, 0.2, 150}, {1, 0.05, 300}}, 0.0, 0.0);
  const double skin = 0.15;
  NeighborList list(skin, GetParam());
  list.build(st, box);
  const NeighborList::Displacement at_build = list.displacement(st, box);
  EXPECT_GT(at_build.moved, 0.0);  // random doubles are not floats
  EXPECT_LE(at_build.moved, list.margin());
  EXPECT_EQ(at_build.grown, 0.0);  // the largest of each species
  EXPECT_LE(at_build.worst, list.margin());
  EXPECT_LE(at_build.pair, 2 * list.margin());
  auto largest = [&](std::uint32_t i) { return st.species[i] == 0 ? 0.4 : 0.05; };
  std::size_t small_pairs = 0;
  for (std::uint32_t i = 0; i < st.size(); ++i)
    for (std::uint32_t j = i + 1; j < st.size(); ++j) {
      const Vec3 d = test::nearest_image(st.position[i] - st.position[j], box.edges());
      const double cut = largest(i) + largest(j) + skin;
      if (dot(d, d) < cut * cut) {
        EXPECT_TRUE(listed(list, i, j)) << i << "-" << j;
        small_pairs += st.radius[i] + st.radius[j] + skin < cut && dot(d, d) >= std::pow(st.radius[i] + st.radius[j] + skin, 2);
      }
      if (dot(d, d) >= (cut + list.margin()) * (cut + list.margin())) {
        EXPECT_FALSE(listed(list, i, j)) << i << "-" << j;
      }
    }
  EXPECT_GT(small_pairs, 10u);  // pairs listed only because R_a exceeds r_i
  expect_well_formed(list);
  // Particle 200 has r = 0.2 in species 0 (R = 0.4): it may move 0.15 + 0.2 less the rounding.
  ASSERT_EQ(st.radius[200], 0.2);
  ParticleState moved = st;
  moved.position[200] = box.wrap(moved.position[200] + Vec3{0.345, 0.0, 0.0});
  EXPECT_FALSE(list.needs_rebuild(moved, box));
  for (std::uint32_t j = 0; j < moved.size(); ++j) {
    if (j == 200) continue;
    const Vec3 d = test::nearest_image(moved.position[200] - moved.position[j], box.edges());
    const double contact = moved.radius[200] + moved.radius[j];
    if (dot(d, d) < contact * contact) {
      EXPECT_TRUE(listed(list, 200, j)) << "contact 200-" << j << " missed";
    }
  }
  moved.position[200] = box.wrap(st.position[200] + Vec3{0.355, 0.0, 0.0});
  EXPECT_TRUE(list.needs_rebuild(moved, box));
  // Growing past R_a counts like displacement.
  ParticleState grown = st;
  grown.radius[0] = 0.4 + 0.151;
  EXPECT_TRUE(list.needs_rebuild(grown, box));
  grown.radius[0] = 0.4 + 0.149;
  EXPECT_FALSE(list.needs_rebuild(grown, box));
}

TEST_P(ListKinds, ListsExactlyThePairsWithinTheCutOfTheFloatCopyAtItsEdge) {
  // The scan tests most candidates in float and only those near the cut exactly. Its list must
  // be the exact test's: (i, j) listed if and only if the separation of the float copies
  // (differenced in double, minimum image) is under (R_a + skin + margin) + R_b, the radii as
  // floats. Pairs are placed within 1e-6 to 1e-9 of that cut, on either side, inside the box and
  // through its faces and corners, in a box of unit scale and in one of the paper's (edges of
  // 1e-5 m), where a float prefilter without enough slack drops some of the inner ones, and in
  // one of 4e-18 m, below the lengths the float stage takes (the scan then tests every
  // candidate exactly).
  for (const double unit : {1.0, 2.5e-7, 1e-19}) {
    const PeriodicBox box = PeriodicBox::cube(44.0 * unit);
    const double radius[2] = {1.0 * unit, 0.5 * unit}, skin = 0.1 * unit;
    NeighborList list(skin, GetParam());
    Random rng(5);
    ParticleState st;
    auto add = [&](Vec3 x, std::uint8_t species) {
      st.position.push_back(box.wrap(x));
      st.velocity.push_back({});
      st.force.push_back({});
      st.radius.push_back(radius[species]);
      st.inv_mass.push_back(1.0);
      st.species.push_back(species);
    };
    // The margin is known before the build: l_max 2^-21.
    const double margin = std::ldexp(44.0 * unit, -21);
    auto cut_of = [&](std::uint8_t a, std::uint8_t b) {
      return static_cast<double>(static_cast<float>(radius[a])) + skin + margin + static_cast<double>(static_cast<float>(radius[b]));
    };
    const double offsets[] = {-1e-6, -1e-7, -3e-8, -1e-8, -1e-9, 1e-9, 1e-8, 3e-8, 1e-7};
    for (int p = 0; p < 160; ++p) {
      const std::uint8_t a = static_cast<std::uint8_t>(p % 2), b = static_cast<std::uint8_t>((p / 2) % 2);
      // A third of the pairs straddle a face (or an edge or a corner): one member near 0.
      Vec3 x{rng.uniform(0, 44.0) * unit, rng.uniform(0, 44.0) * unit, rng.uniform(0, 44.0) * unit};
      if (p % 3 == 0) x.x = rng.uniform(0, 0.5) * unit;
      if (p % 6 == 0) x.y = rng.uniform(0, 0.5) * unit;
      if (p % 12 == 0) x.z = rng.uniform(0, 0.5) * unit;
      const double ct = rng.uniform(-1, 1), phi = rng.uniform(0, 6.283185307179586), st2 = std::sqrt(1 - ct * ct);
      const Vec3 dir{st2 * std::cos(phi), st2 * std::sin(phi), ct};
      add(x, a);
      add(x - dir * (cut_of(a, b) * (1 + offsets[p % 9])), b);
    }
    list.build(st, box);
    ASSERT_EQ(list.margin(), margin);
    std::size_t listed_pairs = 0, at_edge = 0;
    for (std::uint32_t i = 0; i < st.size(); ++i)
      for (std::uint32_t j = i + 1; j < st.size(); ++j) {
        // Through volatiles: GCC 12 dropped such a round trip in the scan (neighbor_list.cpp).
        auto as_float = [](Vec3 v) {
          volatile float x = static_cast<float>(v.x), y = static_cast<float>(v.y), z = static_cast<float>(v.z);
          return Vec3{x, y, z};
        };
        const Vec3 d = box.min_image(as_float(st.position[i]) - as_float(st.position[j]));
        const double cut = std::max(cut_of(st.species[i], st.species[j]), cut_of(st.species[j], st.species[i]));
        const double cut_ab = cut_of(std::min(st.species[i], st.species[j]), std::max(st.species[i], st.species[j]));
        const bool inside = dot(d, d) < cut_ab * cut_ab;
        at_edge += std::abs(std::sqrt(dot(d, d)) / cut - 1) < 2e-6;
        EXPECT_EQ(listed(list, i, j), inside) << "unit " << unit << ", pair " << i << "-" << j << ": |d| / cut - 1 = "
                                              << std::sqrt(dot(d, d)) / cut_ab - 1;
        listed_pairs += inside;
      }
    EXPECT_GE(at_edge, 150u);
    EXPECT_GE(listed_pairs, 80u);
    expect_well_formed(list);
  }
}

TEST(NeighborList, HoldsAtMostAnEighthMoreThanItsEntriesAfterTheListGrows) {
  // std::vector's growth doubles: a list that outgrew its capacity by a few entries would hold
  // twice the memory it needs from then on. The list (both parts' offsets, entries and owners)
  // and the grids hold their size plus at most an eighth, and no copy of the positions besides
  // the grids' floats, nor of the entries (one thread splits its rows into their parts through
  // the owners' array); the force shares of a team of one hold a thread per block.
  const PeriodicBox box = PeriodicBox::cube(16.0);
  Random rng(3);
  const ParticleState st = test::random_scene(rng, box, {{0, 0.5, 3000}, {1, 0.25, 2000}}, 0.0, 0.0);
  const int saved_threads = omp_get_max_threads();
  omp_set_num_threads(1);  // rows written in place: no per-thread buffers
  NeighborList list(0.1, ListKind::half);
  list.build(st, box);
  const std::size_t small = list.entries();
  list.set_skin(0.2);  // more pairs: the arrays must grow
  list.build(st, box);
  omp_set_num_threads(saved_threads);
  const std::size_t n = st.size(), e = list.entries();
  ASSERT_GT(e, small + small / 10);
  ASSERT_EQ(list.force_shares().team, 1);
  const std::size_t shares = list.force_shares().memory_bytes();
  EXPECT_LE(shares, n / 16 + 256);  // 2 bytes per block of 64 rows, and the vectors' own
  // both parts' offsets, entries and owners, the blocks' domains, the packed copy
  const std::size_t exact = (2 * (n + 1) + 2 * e) * sizeof(std::uint32_t) + (n + kForceRows - 1) / kForceRows + 16 * n + shares;
  const std::size_t cells = 2 * n + 2;  // a grid has at most about one cell per member
  EXPECT_GE(list.memory_bytes(), exact);
  EXPECT_LE(list.memory_bytes(), exact + (2 * e / 8 + 2) * sizeof(std::uint32_t) + cells * sizeof(std::uint32_t));
}

INSTANTIATE_TEST_SUITE_P(FullAndHalf, ListKinds, ::testing::Values(ListKind::full, ListKind::half),
                         [](const auto& info) { return info.param == ListKind::full ? "full" : "half"; });

// The cell a coordinate falls in, found with a product (cell_index_1d), is the one the division
// gives for coordinates on every cell face and a few ulps either side of it, where a product and
// a quotient can truncate differently, for grids from 1 to 100,003 cells and edges from 1e-5 m to
// 1e6 m, and for random coordinates in between: the grid, and so the list's order, is the same.
TEST(NeighborList, CellOfACoordinateIsTheDivisionsOnEveryFaceAndBesideIt) {
  std::size_t tested = 0, near_a_face = 0;
  Random rng(3);
  for (const double edge : {1e-5, 0.3, 1.0, 37.3, 1e6})
    for (const int n : {1, 3, 7, 10, 23, 49, 1000, 100003}) {
      const double cell = edge / n, inv = 1.0 / cell;
      auto check = [&](double x) {
        int want = static_cast<int>(x / cell);
        want = want < 0 ? 0 : (want >= n ? n - 1 : want);
        ASSERT_EQ(cell_index_1d(x, cell, inv, n), want) << "x " << x << ", edge " << edge << ", " << n << " cells";
        ++tested;
      };
      const int step = n > 1000 ? 97 : 1;
      for (int k = 0; k <= n; k += step) {
        double x = k * cell;
        for (int u = 0; u < 4; ++u) x = std::nextafter(x, -1.0);
        for (int u = 0; u < 9; ++u, x = std::nextafter(x, 2.0 * edge)) {
          check(x);
          const double q = x * inv;
          if (std::fabs(q - std::round(q)) < 1e-9) ++near_a_face;
        }
      }
      for (int r = 0; r < 2000; ++r) check(edge * rng.uniform());
    }
  EXPECT_GT(near_a_face, tested / 3) << "most of the coordinates must sit on a face or within ulps of it";
}

}  // namespace
}  // namespace vem::dem
