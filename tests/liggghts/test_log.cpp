// Reading LIGGGHTS' log: the timing line and the end-of-run statistics that `vem bench` reports
// beside the engine's (builds, pairs per atom, memory), run by run. Lines as LIGGGHTS 3.8.0 writes
// them (the first run's as it wrote them on 2 ranks); no LIGGGHTS needed.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runner.hpp"

namespace vem::liggghts {
namespace {

const std::vector<std::string> kTwoRuns = {
    "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)",
    "  2 by 1 by 1 MPI processor grid",
    "Memory usage per processor = 4.5613 Mbytes",
    "Loop time of 1.53105 on 2 procs for 2000 steps with 12000 atoms, finish time Mon Dec 21 16:14:43 2026",
    "Pair  time (%) = 1.1 (75.0)",
    "Neigh time (%) = 0.2 (10.0)",
    "Total # of neighbors = 20716",
    "Ave neighs/atom = 1.72633",
    "Neighbor list builds = 65",
    "Dangerous builds = 0",
    "Memory usage per processor = 4.9 Mbytes",
    "Loop time of 0.5 on 2 procs for 500 steps with 12000 atoms",
    "Ave neighs/atom = 1.8",
    "Neighbor list builds = 7",
    "Dangerous builds = 1",
};

TEST(LiggghtsLog, SplitsTheRunsAndSumsTheirTimes) {
  const RunOutcome o = summarize_log(kTwoRuns);
  EXPECT_DOUBLE_EQ(o.loop_time, 1.53105 + 0.5);
  EXPECT_EQ(o.steps, 2500u);
  ASSERT_EQ(o.runs.size(), 2u);
  EXPECT_DOUBLE_EQ(o.runs[0].loop_time, 1.53105);
  EXPECT_EQ(o.runs[0].steps, 2000u);
  EXPECT_EQ(o.runs[0].neighbor_builds, 65u);
  EXPECT_EQ(o.runs[0].dangerous_builds, 0u);
  EXPECT_DOUBLE_EQ(o.runs[0].neighbors_per_atom, 1.72633);
  EXPECT_DOUBLE_EQ(o.runs[0].memory_mbytes_per_rank, 4.5613);
  EXPECT_DOUBLE_EQ(o.runs[1].loop_time, 0.5);
  EXPECT_EQ(o.runs[1].steps, 500u);
  EXPECT_EQ(o.runs[1].neighbor_builds, 7u);
  EXPECT_EQ(o.runs[1].dangerous_builds, 1u);
  EXPECT_DOUBLE_EQ(o.runs[1].neighbors_per_atom, 1.8);
  EXPECT_DOUBLE_EQ(o.runs[1].memory_mbytes_per_rank, 4.9);
}

TEST(LiggghtsLog, ARunWithoutAMemoryLineStillOpensABlock) {
  const RunOutcome o = summarize_log({"Loop time of 1 on 1 procs for 10 steps with 3 atoms", "Neighbor list builds = 2",
                                      "Loop time of 2 on 1 procs for 20 steps with 3 atoms", "Neighbor list builds = 3"});
  ASSERT_EQ(o.runs.size(), 2u);
  EXPECT_EQ(o.runs[0].neighbor_builds, 2u);
  EXPECT_EQ(o.runs[1].steps, 20u);
  EXPECT_EQ(o.runs[1].neighbor_builds, 3u);
  EXPECT_EQ(o.steps, 30u);
}

TEST(LiggghtsLog, ALogWithoutStatisticsGivesZeros) {
  const RunOutcome o = summarize_log({"LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)", "ERROR: Lost atoms"});
  EXPECT_EQ(o.steps, 0u);
  EXPECT_EQ(o.loop_time, 0.0);
  EXPECT_TRUE(o.runs.empty());
}

}  // namespace
}  // namespace vem::liggghts
