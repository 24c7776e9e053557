// The parts of a step timed on their own (phase_times.hpp): what they refuse, that every part is
// run (a part left out would read 0 ns), and how a step's cost is weighted from them. No time is
// compared with a bound: timings belong to `vem bench`.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include "../support/lattice.hpp"
#include "phase_times.hpp"

namespace vem::bench {
namespace {

vem::dem::System lattice(double mu, vem::dem::DampingKind damping, int side = 12) {
  vem::dem::System sys(test_support::lattice_config(side, damping, mu), test_support::lattice_state(side, 0.505, false));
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

// The split's work is timed only where the force pass splits: on two threads and enough
// particles (16^3 = kParallelMin), not on one.
TEST(PhaseTimes, TheSharesInTurnAreTimedWhereTheForcePassSplits) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  EXPECT_EQ(time_phases(lattice(0.0, vem::dem::DampingKind::viscous, 16), 2).shares_in_turn_ns, 0.0);
  omp_set_num_threads(2);
  const PhaseTimes two = time_phases(lattice(0.0, vem::dem::DampingKind::viscous, 16), 2);
  omp_set_num_threads(saved);
  EXPECT_GT(two.shares_in_turn_ns, 0.0);
  EXPECT_TRUE(std::isfinite(two.shares_in_turn_ns));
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
