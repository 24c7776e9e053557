// The team's step part by part (step_parts.hpp): the team's run with the clock's marks steps the
// very trajectory of the one-thread run (the marks change nothing), every part of every thread is
// timed with its marks in the step's order (no part negative), and what it refuses. The parts add
// up to the step by construction, so that is not tested. No time is compared with a bound:
// timings belong to `vem bench`.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include "../support/lattice.hpp"
#include "step_parts.hpp"

namespace vem::bench {
namespace {

// A jostled lattice of side^3 particles (support/lattice.hpp), so the steps move them; from
// 16^3 = 4096 on, its half list has several domains.
vem::dem::System lattice(int side, vem::dem::DampingKind damping = vem::dem::DampingKind::viscous) {
  vem::dem::System sys(test_support::lattice_config(side, damping), test_support::lattice_state(side, 0.52, true));
  sys.advance(1);
  return sys;
}

class StepPartsTest : public ::testing::Test {
 protected:
  void SetUp() override { saved_ = omp_get_max_threads(); }
  void TearDown() override { omp_set_num_threads(saved_); }
  int saved_ = 1;
};

TEST_F(StepPartsTest, TheTeamStepsTheOneThreadTrajectoryAndEveryPartIsTimed) {
  for (auto d : {vem::dem::DampingKind::local, vem::dem::DampingKind::viscous}) {
    omp_set_num_threads(2);
    const vem::dem::System sys = lattice(17, d);
    const StepParts p = time_step_parts(sys, 60, 1);
    EXPECT_EQ(omp_get_max_threads(), 2);
    EXPECT_TRUE(p.same_end) << vem::dem::to_string(d);
    EXPECT_EQ(p.steps, 60u);
    EXPECT_GE(p.builds, 1u);  // the first step's build
    ASSERT_EQ(p.shares.size(), 2u);
    std::size_t entries = 0;
    for (const StepParts::Share& s : p.shares) {
      // A steady clock: a part is negative only where a mark came out of the step's order.
      for (double ns : {s.start_ns, s.export_ns, s.interior_ns, s.wait_ns, s.boundary_ns, s.update_ns, s.end_ns})
        EXPECT_GE(ns, 0.0);
      EXPECT_GT(s.interior_ns, 0.0);
      EXPECT_GT(s.boundary_ns, 0.0);
      EXPECT_GT(s.update_ns, 0.0);
      EXPECT_GT(s.interior_entries, 0u);
      EXPECT_GT(s.boundary_entries, 0u);  // a slab's two faces: pairs across the threads
      entries += s.interior_entries + s.boundary_entries;
    }
    const std::size_t n = sys.state().size();
    EXPECT_GE(entries, 3 * n);  // a cubic lattice's 6 neighbours, each pair once (those across the threads twice)
    EXPECT_GT(p.one_forces_ns, 0.0);
    EXPECT_GT(p.one_update_ns, 0.0);
    EXPECT_GT(p.team_step_ns, 0.0);
  }
}

TEST_F(StepPartsTest, TheTableHasARowPerThread) {
  omp_set_num_threads(2);
  const vem::dem::System sys = lattice(17);
  const std::string t = step_parts_table({{"a state", time_step_parts(sys, 5, 1)}});
  EXPECT_NE(t.find(" | 1 of 2 | "), std::string::npos) << t;
  EXPECT_NE(t.find(" | 2 of 2 | "), std::string::npos) << t;
  std::size_t rows = 0;
  for (std::size_t at = t.find("\n| a state | "); at != std::string::npos; at = t.find("\n| a state | ", at + 1)) ++rows;
  EXPECT_EQ(rows, 2u) << t;
  EXPECT_EQ(step_parts_table({}), "");
}

TEST_F(StepPartsTest, RefusesWhatDoesNotSplit) {
  omp_set_num_threads(2);
  EXPECT_THROW(time_step_parts(lattice(8), 5, 1), std::invalid_argument);  // one domain: no split
  const vem::dem::System sys = lattice(17);
  EXPECT_THROW(time_step_parts(sys, 0, 1), std::invalid_argument);
  EXPECT_THROW(time_step_parts(sys, 5, 0), std::invalid_argument);
  omp_set_num_threads(1);
  EXPECT_THROW(time_step_parts(sys, 5, 1), std::invalid_argument);  // a team of one
  omp_set_num_threads(2);
  EXPECT_THROW(time_step_parts(lattice(17, vem::dem::DampingKind::fire), 5, 1), std::invalid_argument);
}

}  // namespace
}  // namespace vem::bench
