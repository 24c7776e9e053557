// Two independent copies stepped at once (two_copies.hpp): they share nothing, so every run, alone
// or beside the other, steps the very trajectory of one system stepped on its own, and the
// nesting leaves the caller's thread count as it was. No time is compared with a bound: timings
// belong to `vem bench`.
#include <gtest/gtest.h>

#include <omp.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "two_copies.hpp"

namespace vem::bench {
namespace {

// A jostled lattice: particles a little out of place and overlapping, so the steps move them.
void lattice(vem::dem::EngineConfig& cfg, vem::dem::ParticleState& s, int side) {
  cfg.species = {{"S", 1000.0, 1e3, 0.0, 0.0}};
  cfg.box = vem::dem::PeriodicBox::cube(side);
  cfg.skin = 0.05;
  cfg.damping = {vem::dem::DampingKind::viscous, 0.5, 1.0, {}};
  cfg.inertia = {vem::dem::InertiaKind::floor, 1.0, 0};
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const double j = 0.03 * ((x * 7 + y * 13 + z * 5) % 11 - 5) / 5.0;
        s.position.push_back({x + 0.5 + j, y + 0.5 - j, z + 0.5 + 0.5 * j});
        s.radius.push_back(0.52);
        s.species.push_back(0);
      }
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
