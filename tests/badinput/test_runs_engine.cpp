// `reproduce-paper --runs-engine ID` analyses another engine's cached runs without running: a bad
// id and a study that runs engines itself are refused (exit 2, naming the option); a case that
// engine has not finished is reported as missing, never run by this binary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../stability/run_child.hpp"
#include "study.hpp"

namespace fs = std::filesystem;
using vem::testing::run_child;
using vem::testing::read_file;

namespace {

const std::string kRoot = std::string(BADINPUT_DIR) + "/../..";

std::vector<std::string> reproduce(const std::string& dir, const std::string& only, const std::string& engine) {
  return {VEM_BINARY, "reproduce-paper", "--preset", "ci", "--only", only, "--runs-engine", engine,
          "--studies", kRoot + "/studies", "--published", kRoot + "/validation/published/paper_values.json",
          "--cache", dir + "/cache", "--out", dir + "/out"};
}

}  // namespace

TEST(RunsEngine, AnIdThatIsNotSixteenHexDigitsIsRefused) {
  const std::string dir = vem::testing::scratch("runs_engine_bad_id");
  for (const std::string id : {"xyz", "4fea4727e38dc66", "4FEA4727E38DC667"}) {
    const auto r = run_child(reproduce(dir, "fig1", id), dir + "/vem", 60);
    EXPECT_EQ(r.exit_code, 2) << id;
    EXPECT_NE(r.err.find("--runs-engine: expected an engine id of 16 hex digits"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'" + id + "'"), std::string::npos) << r.err;
  }
}

TEST(RunsEngine, TheCrossEngineStudyIsRefused) {
  const std::string dir = vem::testing::scratch("runs_engine_crossengine");
  const auto r = run_child(reproduce(dir, "crossengine", "0123456789abcdef"), dir + "/vem", 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--runs-engine: crossengine runs both engines itself"), std::string::npos) << r.err;
}

TEST(RunsEngine, CasesThatEngineHasNotFinishedAreReportedAndNotRun) {
  const std::string dir = vem::testing::scratch("runs_engine_missing");
  fs::create_directories(dir + "/cache");
  const auto r = run_child(reproduce(dir, "fig1", "0123456789abcdef"), dir + "/vem", 120);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(r.wall_s, 60.0);  // nothing ran: Fig. 1's ci runs take about a minute of one core
  EXPECT_NE(r.out.find("failed run: fig1 base scene, seed 1: not finished by engine 0123456789abcdef in " + dir + "/cache: not run"),
            std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(dir + "/cache"));  // no run folder was started
  const std::string report = read_file(dir + "/out/REPORT.md");
  EXPECT_NE(report.find("- engine of the runs: 0123456789abcdef"), std::string::npos) << report;
}

TEST(RunsEngine, AnUnfinishedCaseIsReportedWithHowFarThatEngineGot) {
  const std::string dir = vem::testing::scratch("runs_engine_progress");
  const auto cases = vem::studies::expand_cases(vem::studies::load_study(kRoot + "/studies/fig1.json"), "ci");
  ASSERT_EQ(cases.size(), 3u);
  // Seed 1 holds a checkpoint and curve rows up to cycle 2; seed 2 is still growing; seed 3 never ran.
  const std::string engine = "0123456789abcdef";
  const std::string one = dir + "/cache/" + cases[0].scene_hash + "-" + engine;
  fs::create_directories(one);
  std::ofstream(one + "/checkpoint.bin") << "state";
  std::ofstream(one + "/curve.csv") << "cycle,q,cn\n0,0.005,0.1\n1,0.010,0.1\n2,0.015,0.2\n";
  fs::create_directories(dir + "/cache/" + cases[1].scene_hash + "-" + engine);
  const auto r = run_child(reproduce(dir, "fig1", engine), dir + "/vem", 120);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string report = read_file(dir + "/out/REPORT.md");
  EXPECT_NE(report.find("seed 1: not finished by engine " + engine + " in " + dir +
                        "/cache: at cycle 2 (q 0.0150), resumable from its checkpoint"),
            std::string::npos) << report;
  EXPECT_NE(report.find("seed 2: not finished by engine " + engine + " in " + dir +
                        "/cache: started, still in its growth steps"),
            std::string::npos) << report;
  EXPECT_NE(report.find("seed 3: not finished by engine " + engine + " in " + dir + "/cache: not run"),
            std::string::npos) << report;
  EXPECT_FALSE(fs::exists(one + "/run.json"));  // nothing was run or resumed
}
