// Bit-identical trajectories on 1 and 2 OpenMP threads: full neighbour list rows summed in a fixed
// order, row chunks concatenated in thread order, reductions over fixed blocks.
//
// The scene has more than 4096 particles: below that size the engine's loops run on one thread
// (parallel.hpp, kParallelMin), and the comparison would not involve a second thread at all.
#include <gtest/gtest.h>

#include <cstring>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

// Jittered FCC, 11^3 cells of edge 2 (5324 spheres), two species, overlaps of a few per cent.
ParticleState dense_scene() {
  ParticleState st = test::fcc_lattice(11, 2.0, 0.75);
  Random rng(2718);
  for (std::size_t i = 0; i < st.size(); ++i) {
    st.position[i] += Vec3{rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)};
    if (i % 3 == 0) {
      st.species[i] = 1;
      st.radius[i] = 0.7;
    }
    st.velocity.push_back({rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)});
  }
  return st;
}

struct Result {
  ParticleState state;
  double kinetic_energy;
  std::size_t builds;
};

Result run(const EngineConfig& cfg, const ParticleState& st, int threads) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
  EXPECT_EQ(omp_get_max_threads(), threads);
#else
  (void)threads;
#endif
  System sys(cfg, st);
  sys.advance(250);
  sys.set_species_radius(1, 0.72);  // a growth step in the middle, as the protocol does
  sys.advance(250);
  return {sys.state(), sys.kinetic_energy(), sys.neighbors().builds()};
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The same particles stored species by species (all of species 0, then species 1), as the
// protocol stores them: the threaded loops then split each species' run alike (Segments).
ParticleState species_blocked(const ParticleState& mixed) {
  ParticleState st;
  for (std::uint8_t sp = 0; sp < 2; ++sp)
    for (std::size_t i = 0; i < mixed.size(); ++i)
      if (mixed.species[i] == sp) {
        st.position.push_back(mixed.position[i]);
        st.velocity.push_back(mixed.velocity[i]);
        st.radius.push_back(mixed.radius[i]);
        st.species.push_back(sp);
      }
  return st;
}

void expect_thread_independent(const EngineConfig& cfg, bool blocked = false) {
  const ParticleState st = blocked ? species_blocked(dense_scene()) : dense_scene();
  if (blocked) {
    EXPECT_EQ(Segments::of_species(st.species).count, 2u);
  }
  ASSERT_GT(st.size(), 4096u);
#ifdef _OPENMP
  const int saved = omp_get_max_threads();
#endif
  const Result one = run(cfg, st, 1);
  const Result two = run(cfg, st, 2);
#ifdef _OPENMP
  omp_set_num_threads(saved);
#endif
  EXPECT_TRUE(same_bits(one.state.position, two.state.position));
  EXPECT_TRUE(same_bits(one.state.velocity, two.state.velocity));
  EXPECT_TRUE(same_bits(one.state.force, two.state.force));
  EXPECT_TRUE(same_bits(one.state.angular_velocity, two.state.angular_velocity));
  EXPECT_EQ(std::memcmp(&one.kinetic_energy, &two.kinetic_energy, sizeof(double)), 0);
  EXPECT_EQ(one.builds, two.builds);
  // The trajectory did something: particles moved and the list was rebuilt by motion.
  EXPECT_GT(one.builds, 3u);
  double moved = 0.0;
  for (std::size_t i = 0; i < st.size(); ++i)
    moved = std::max(moved, norm(test::nearest_image(one.state.position[i] - st.position[i],
                                                     cfg.box.edges())));
  EXPECT_GT(moved, cfg.skin);
}

TEST(Determinism, FrictionlessUndampedOneVersusTwoThreads) {
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 0.0, 0.0}, {"b", 1500.0, 6e4, 0.0, 0.0}};
  expect_thread_independent(make_config(sp, PeriodicBox::cube(22.0), 0.1, DampingKind::none, 0, 0.4));
}

TEST(Determinism, SpeciesInBlocksOneVersusTwoThreads) {
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 0.0, 0.0}, {"b", 1500.0, 6e4, 0.0, 0.0}};
  expect_thread_independent(make_config(sp, PeriodicBox::cube(22.0), 0.1, DampingKind::none, 0, 0.4), true);
}

// The stepper bounds the displacements since the build by the summed max |v| dt and measures them
// only when that bound reaches the rule (stepper.cpp); a call of one step at a time measures at
// every step. Both must rebuild at the same steps: same builds, same bits.
TEST(Determinism, BoundedRebuildRuleRebuildsWhereTheMeasuredRuleDoes) {
  // advance(1) measures the displacements at every step (the first step of an advance always
  // does); one advance(300) measures them only when its bound on them reaches the rule. The
  // rebuilds, and so the bits, must be the same.
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 0.0, 0.0}, {"b", 1500.0, 6e4, 0.0, 0.0}};
  const EngineConfig cfg = make_config(sp, PeriodicBox::cube(22.0), 0.1, DampingKind::none, 0, 0.4);
  const ParticleState st = species_blocked(dense_scene());
  System whole(cfg, st), stepped(cfg, st);
  whole.advance(300);
  for (int k = 0; k < 300; ++k) stepped.advance(1);
  EXPECT_GT(whole.neighbors().builds(), 3u);
  EXPECT_EQ(whole.neighbors().builds(), stepped.neighbors().builds());
  EXPECT_GE(stepped.neighbors().displacement_checks(), 300u);
  EXPECT_LT(whole.neighbors().displacement_checks(), 150u);  // the bound skipped most of them
  EXPECT_TRUE(same_bits(whole.state().position, stepped.state().position));
  EXPECT_TRUE(same_bits(whole.state().velocity, stepped.state().velocity));
}

TEST(Determinism, BoundedRebuildRuleMeasuresWithoutRebuildingWhereParticlesOnlyVibrate) {
  // A compressed FCC crystal with small random velocities and no damping: every particle vibrates
  // about its site with an amplitude far below skin / 2, so the list is never rebuilt, while the
  // path the bound sums grows without end. The bound must then reach the skin, measure, find no
  // rebuild due, and start again from the measured displacements.
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 0.0, 0.0}, {"b", 1500.0, 6e4, 0.0, 0.0}};
  const EngineConfig cfg = make_config(sp, PeriodicBox::cube(12.0), 0.1, DampingKind::none, 0, 0.4);
  ParticleState st = test::fcc_lattice(6, 2.0, 0.75);
  Random rng(31);
  for (std::size_t i = 0; i < st.size(); ++i)
    st.velocity.push_back({rng.uniform(-2e-3, 2e-3), rng.uniform(-2e-3, 2e-3), rng.uniform(-2e-3, 2e-3)});
  System whole(cfg, st), stepped(cfg, st);
  whole.advance(3000);
  for (int k = 0; k < 3000; ++k) stepped.advance(1);
  EXPECT_EQ(whole.neighbors().builds(), 1u);
  EXPECT_EQ(stepped.neighbors().builds(), 1u);
  EXPECT_GE(whole.neighbors().displacement_checks(), 3u);  // the start, and at least two trips
  EXPECT_LT(whole.neighbors().displacement_checks(), 100u);
  EXPECT_TRUE(same_bits(whole.state().position, stepped.state().position));
  EXPECT_TRUE(same_bits(whole.state().velocity, stepped.state().velocity));
}

TEST(Determinism, FrictionalLocalDampingOneVersusTwoThreads) {
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 5e4, 0.5}, {"b", 1500.0, 6e4, 3e4, 0.3}};
  expect_thread_independent(make_config(sp, PeriodicBox::cube(22.0), 0.1, DampingKind::local, 0.3, 0.4));
}

}  // namespace
}  // namespace vem::dem
