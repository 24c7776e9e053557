// REPORT.md's provenance: the command's own wall time stands beside the runs' summed run time,
// with the scheduling that produced it, so a reader can tell a cached rerun from a fresh one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/read_file.hpp"
#include "published.hpp"
#include "report.hpp"

namespace vem::reproduce {
namespace {

using test_support::read_file;

TEST(Report, ProvenanceGivesTheCommandsWallTimeAndTheRunsSummedTime) {
  const auto published = load_published(std::string(VEM_SOURCE_DIR) + "/validation/published/paper_values.json");
  Provenance p;
  p.command = "vem reproduce-paper --preset ci";
  p.commit = "0123456789ab";
  p.preset = "ci";
  p.wall_time = 1026.0;         // 17.1 min of runs
  p.command_wall_time = 555.0;  // 9.2 min on two cores
  p.jobs = 2;
  p.threads_per_case = 1;
  p.runs_total = 60;
  const auto dir = std::filesystem::temp_directory_path() / "vem-test-report";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "REPORT.md").string();
  write_report(path, p, published, {});
  const std::string text = read_file(path);
  EXPECT_NE(text.find("total run time of the runs 17.1 min"), std::string::npos) << text;
  EXPECT_NE(text.find("wall time of the command: 9.2 min (2 case(s) at once, 1 thread(s) each"), std::string::npos)
      << text;
  std::filesystem::remove_all(dir);
}

// `--only fig1` of the paper preset: the figures left out are listed with what they would cost,
// estimated from the report's own runs (particle-runs x steps per run / one run's speed).
TEST(Report, FiguresLeftOutAreListedWithTheirEstimatedCost) {
  const auto published = load_published(std::string(VEM_SOURCE_DIR) + "/validation/published/paper_values.json");
  Provenance p;
  p.preset = "paper";
  p.steps_per_run = 1.0e7;
  p.particle_steps_per_s = 1.25e7;
  MissingFigure fig2;
  fig2.figure = "fig2";
  fig2.runs = 16;
  fig2.finished = 1;
  fig2.particle_runs = 180000;  // 1.8e12 particle-steps, 1.44e5 s = 40 h at 1.25e7 per second
  MissingFigure fig3;
  fig3.figure = "fig3";
  fig3.uses = {"fig2"};
  p.missing = {fig2, fig3};
  const auto dir = std::filesystem::temp_directory_path() / "vem-test-report-missing";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "REPORT.md").string();
  write_report(path, p, published, {});
  const std::string text = read_file(path);
  EXPECT_NE(text.find("## Not in this report"), std::string::npos) << text;
  EXPECT_NE(text.find("| fig2 | 16 | 1 | 180000 | 1.8e+12 | 40.00 h |"), std::string::npos) << text;
  EXPECT_NE(text.find("| fig3 | derived from fig2 |"), std::string::npos) << text;
  // Nothing left out: no section.
  p.missing.clear();
  write_report(path, p, published, {});
  const std::string whole = read_file(path);
  EXPECT_NE(whole.find("# Reproduction of"), std::string::npos);
  EXPECT_EQ(whole.find("## Not in this report"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vem::reproduce
