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
  EXPECT_DOUBLE_EQ(o.loop_time(), 1.53105 + 0.5);
  EXPECT_EQ(o.steps(), 2500u);
  // loop time, steps, builds, dangerous builds, neighbours per atom, MiB per rank
  const RunStats expected[2] = {{1.53105, 2000, 65, 0, 1.72633, 4.5613}, {0.5, 500, 7, 1, 1.8, 4.9}};
  ASSERT_EQ(o.runs.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    const RunStats &got = o.runs[r], &want = expected[r];
    EXPECT_DOUBLE_EQ(got.loop_time, want.loop_time) << "run " << r;
    EXPECT_EQ(got.steps, want.steps) << "run " << r;
    EXPECT_EQ(got.neighbor_builds, want.neighbor_builds) << "run " << r;
    EXPECT_EQ(got.dangerous_builds, want.dangerous_builds) << "run " << r;
    EXPECT_DOUBLE_EQ(got.neighbors_per_atom, want.neighbors_per_atom) << "run " << r;
    EXPECT_DOUBLE_EQ(got.memory_mbytes_per_rank, want.memory_mbytes_per_rank) << "run " << r;
  }
}

TEST(LiggghtsLog, ARunWithoutAMemoryLineStillOpensABlock) {
  const RunOutcome o = summarize_log({"Loop time of 1 on 1 procs for 10 steps with 3 atoms", "Neighbor list builds = 2",
                                      "Loop time of 2 on 1 procs for 20 steps with 3 atoms", "Neighbor list builds = 3"});
  ASSERT_EQ(o.runs.size(), 2u);
  EXPECT_EQ(o.runs[0].neighbor_builds, 2u);
  EXPECT_EQ(o.runs[1].steps, 20u);
  EXPECT_EQ(o.runs[1].neighbor_builds, 3u);
  EXPECT_EQ(o.steps(), 30u);
}

TEST(LiggghtsLog, ALogWithoutStatisticsGivesZeros) {
  const RunOutcome o = summarize_log({"LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)", "ERROR: Lost atoms"});
  EXPECT_EQ(o.steps(), 0u);
  EXPECT_EQ(o.loop_time(), 0.0);
  EXPECT_TRUE(o.runs.empty());
}

}  // namespace
}  // namespace vem::liggghts
