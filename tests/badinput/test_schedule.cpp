// The study runner starts the case with the most left to run first: a case resumed from a
// checkpoint half-way counts for the half of its expansion still ahead, one still growing (no
// checkpoint) for all of it, and a finished one not at all. With two cores, a fresh three-hour case
// that waited behind two half-done ones would leave a core idle for hours at the end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../stability/run_child.hpp"
#include "case_runner.hpp"
#include "study.hpp"

namespace fs = std::filesystem;
using namespace vem::studies;

namespace {

// Three seeds of one scene: equal full costs, so only how far each got tells them apart.
std::vector<Case> three_seeds(const std::string& dir) {
  const std::string path = dir + "/three.json";
  std::ofstream(path) << R"({"figure": "three", "caption": "schedule test", "derive": "cn_curve",
    "scene": {"structural": {"count": 300, "volume_fraction": 0.4}, "voids": {"count": 150},
              "expansion": {"q_max": 2.0, "relaxation": {"mode": "fixed", "length": 20}}},
    "presets": {"paper": {"seeds": [1, 2, 3]}}})";
  return expand_cases(load_study(path), "paper");
}

// A run folder that stopped after a cycle at `q`, with or without a checkpoint to resume from.
void stopped_at(const std::string& dir, double q, bool checkpoint) {
  fs::create_directories(dir);
  std::ofstream(dir + "/curve.csv") << "cycle,q,CN\n1,0.005,0\n2," << q << ",0.5\n";
  if (checkpoint) std::ofstream(dir + "/checkpoint.bin") << "x";
}

RunnerOptions options(const std::string& dir) {
  RunnerOptions o;
  o.cache_dir = dir + "/cache";
  o.engine_id = "0123456789abcdef";
  return o;
}

}  // namespace

TEST(Schedule, AResumedCaseCountsOnlyTheExpansionLeft) {
  const std::string dir = vem::testing::scratch("schedule_remaining");
  const auto cases = three_seeds(dir);
  const auto o = options(dir);
  const double full = remaining_cost(cases[0], case_dir(cases[0], o));  // no folder yet
  ASSERT_GT(full, 0.0);
  stopped_at(case_dir(cases[0], o), 1.5, true);
  const double start_q = cases[0].scene.voids.start_q;  // where the expansion begins
  EXPECT_NEAR(remaining_cost(cases[0], case_dir(cases[0], o)) / full, (2.0 - 1.5) / (2.0 - start_q), 1e-12);
  stopped_at(case_dir(cases[1], o), 1.5, false);  // rows but no checkpoint: starts over
  EXPECT_DOUBLE_EQ(remaining_cost(cases[1], case_dir(cases[1], o)), full);
}

TEST(Schedule, TheFreshCaseStartsBeforeHalfDoneOnesAndFinishedOnesAreLeftOut) {
  const std::string dir = vem::testing::scratch("schedule_order");
  const auto cases = three_seeds(dir);
  const auto o = options(dir);
  EXPECT_EQ(schedule(cases, o), (std::vector<std::size_t>{0, 1, 2}));  // equal: the study's order
  stopped_at(case_dir(cases[0], o), 1.0, true);
  stopped_at(case_dir(cases[1], o), 1.4, true);
  EXPECT_EQ(schedule(cases, o), (std::vector<std::size_t>{2, 0, 1}));
  // Seed 1 finished: run.json says so and its curve is there.
  std::ofstream(case_dir(cases[0], o) + "/run.json") << R"({"status": "finished"})";
  std::ofstream(case_dir(cases[0], o) + "/curve.json") << "[]";
  EXPECT_EQ(schedule(cases, o), (std::vector<std::size_t>{2, 1}));
}

TEST(Schedule, ACaseSharedByTwoFiguresIsScheduledOnce) {
  const std::string dir = vem::testing::scratch("schedule_shared");
  auto cases = three_seeds(dir);
  cases.push_back(cases[1]);
  cases.back().figure = "other";
  EXPECT_EQ(schedule(cases, options(dir)), (std::vector<std::size_t>{0, 1, 2}));
}
