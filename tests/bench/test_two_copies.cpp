// Two independent copies stepped at once (two_copies.hpp): they share nothing, so every run, alone
// or beside the other, steps the very trajectory of one system stepped on its own, and the
// nesting leaves the caller's thread count as it was. No time is compared with a bound: timings
// belong to `vem bench`.
#include <gtest/gtest.h>

#include <omp.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "../support/lattice.hpp"
#include "two_copies.hpp"

namespace vem::bench {
namespace {

// A jostled lattice (support/lattice.hpp): the steps move it.
void lattice(vem::dem::EngineConfig& cfg, vem::dem::ParticleState& s, int side) {
  cfg = test_support::lattice_config(side, vem::dem::DampingKind::viscous);
  s = test_support::lattice_state(side, 0.52, true);
}

TEST(TwoCopies, EveryRunStepsTheTrajectoryOfOneSystemAlone) {
  vem::dem::EngineConfig cfg;
  vem::dem::ParticleState s;
  lattice(cfg, s, 8);
  const int saved = omp_get_max_threads();
  const TwoCopies c = time_two_copies(cfg, s, 20, 50, 2);
  EXPECT_EQ(omp_get_max_threads(), saved);
  EXPECT_TRUE(c.same_end);
  vem::dem::System alone(cfg, s);
  alone.advance(20);
  alone.advance(50);
  EXPECT_GT(alone.kinetic_energy(), 0.0);  // the particles moved
  EXPECT_EQ(std::bit_cast<std::uint64_t>(c.end_kinetic_energy), std::bit_cast<std::uint64_t>(alone.kinetic_energy()));
  EXPECT_GT(c.alone_ns, 0.0);
  EXPECT_GT(c.together_ns, 0.0);
  EXPECT_TRUE(std::isfinite(c.ceiling()));
}

TEST(TwoCopies, RefusesNoSteps) {
  vem::dem::EngineConfig cfg;
  vem::dem::ParticleState s;
  lattice(cfg, s, 4);
  EXPECT_THROW(time_two_copies(cfg, s, 0, 0, 1), std::invalid_argument);
  EXPECT_THROW(time_two_copies(cfg, s, 0, 10, 0), std::invalid_argument);
}

}  // namespace
}  // namespace vem::bench
