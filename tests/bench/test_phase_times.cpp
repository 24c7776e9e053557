// The parts of a step timed on their own (phase_times.hpp): what they refuse, that every part is
// run (a part left out would read 0 ns), and how a step's cost is weighted from them. No time is
// compared with a bound: timings belong to `vem bench`.
#include <gtest/gtest.h>

#include <cmath>

#include "phase_times.hpp"

namespace vem::bench {
namespace {

vem::dem::System lattice(double mu, vem::dem::DampingKind damping) {
  vem::dem::EngineConfig cfg;
  cfg.species = {{"S", 1000.0, 1e3, mu > 0 ? 1e3 : 0.0, mu}};
  cfg.box = vem::dem::PeriodicBox::cube(12.0);
  cfg.skin = 0.05;
  cfg.damping = {damping, 0.5, 1.0, {}};
  cfg.inertia = {vem::dem::InertiaKind::floor, 1.0, 0};
  vem::dem::ParticleState s;
  for (int z = 0; z < 12; ++z)
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) {
        s.position.push_back({x + 0.5, y + 0.5, z + 0.5});
        s.radius.push_back(0.505);
        s.species.push_back(0);
      }
  vem::dem::System sys(cfg, std::move(s));
  sys.advance(1);
  return sys;
}

TEST(PhaseTimes, EveryPartIsRunForEveryDamping) {
  for (auto d : {vem::dem::DampingKind::none, vem::dem::DampingKind::local, vem::dem::DampingKind::viscous}) {
    const vem::dem::System sys = lattice(0.0, d);
    const PhaseTimes t = time_phases(sys, 3);
    for (double ns : {t.build_ns, t.forces_ns, t.update_ns, t.measure_ns}) {
      EXPECT_GT(ns, 0.0) << vem::dem::to_string(d);
      EXPECT_TRUE(std::isfinite(ns));
    }
  }
}

TEST(PhaseTimes, RefusesAFrictionalSystemAndNoRepeats) {
  EXPECT_THROW(time_phases(lattice(0.5, vem::dem::DampingKind::local), 3), std::invalid_argument);
  EXPECT_THROW(time_phases(lattice(0.0, vem::dem::DampingKind::local), 0), std::invalid_argument);
}

TEST(PhaseTimes, AStepWeighsTheBuildAndTheMeasurementByHowOftenARunDoesThem) {
  const PhaseTimes t{400.0, 40.0, 10.0, 3.0};
  EXPECT_DOUBLE_EQ(t.step_ns(0.0, 0.0), 50.0);
  EXPECT_DOUBLE_EQ(t.step_ns(0.033, 0.082), 50.0 + 0.033 * 400.0 + 0.082 * 3.0);
}

}  // namespace
}  // namespace vem::bench
