// A CN(q) figure carries the structures of its first finished seed into its folder
// (snapshots/seed-N/*.data, beside curve.csv): the packings a reader can look at and reuse, not
// per-cycle positions. A regenerated figure holds only the new run's structures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/read_file.hpp"
#include "figure.hpp"
#include "published.hpp"
#include "report.hpp"
#include "study.hpp"

namespace fs = std::filesystem;

namespace vem::reproduce {
namespace {

using test_support::read_file;

struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name) : dir(fs::temp_directory_path() / name) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

// Fig. 1's shape on its runs' grid: a sigmoid in q with its inflection at 1.3, one per seed.
vem::studies::StudySpec tiny_study(const fs::path& dir) {
  const fs::path path = dir / "tiny.json";
  std::ofstream(path) << R"({"figure": "tiny", "caption": "snapshot test", "derive": "cn_curve",
    "scene": {"structural": {"count": 300, "volume_fraction": 0.4}, "voids": {"count": 75},
              "expansion": {"q_max": 2.0}},
    "presets": {"ci": {"seeds": [2, 5]}}})";
  return vem::studies::load_study(path.string());
}

std::vector<vem::studies::CaseResult> runs_with_folders(const vem::studies::StudySpec& study, const fs::path& dir) {
  std::vector<vem::studies::CaseResult> runs;
  for (const auto& c : vem::studies::expand_cases(study, "ci")) {
    vem::studies::CaseResult r;
    r.c = c;
    r.dir = (dir / ("run-" + std::to_string(c.seed))).string();
    for (int k = 0; k <= 400; ++k) {
      vem::protocol::CycleRecord row;
      row.q = 0.005 * k;
      row.cn = 0.5 + 5.0 / (1.0 + std::exp(-(row.q - 1.3) / 0.05)) + 0.01 * std::sin(37.0 * k + c.seed);
      r.curve.push_back(row);
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

TEST(Snapshots, ACurveFigureCarriesItsFirstSeedsStructures) {
  Scratch s("vem-test-snapshots");
  const auto study = tiny_study(s.dir);
  auto runs = runs_with_folders(study, s.dir);
  runs[0].failed = true;  // seed 2 did not finish: reproduce-paper hands the figure seed 5 alone
  fs::create_directories(runs[1].dir + "/snapshots");
  std::ofstream(runs[1].dir + "/snapshots/final.data") << "final of seed 5\n";
  std::ofstream(runs[1].dir + "/snapshots/inflection.data") << "inflection of seed 5\n";
  std::ofstream(runs[1].dir + "/snapshots/final.xyz") << "not carried\n";
  const auto published = load_published(std::string(VEM_SOURCE_DIR) + "/validation/published/paper_values.json");
  ResultsByFigure results{{"tiny", {runs[1]}}};  // as reproduce-paper does: failed runs are listed, not derived
  DeriveOptions o;
  o.resamples = 50;
  const auto f = derive_figure(study, results, published, o);
  ASSERT_EQ(f.copies.size(), 2u);
  bool noted = false;
  for (const auto& n : f.notes)
    noted |= n.find("structures of seed 5") != std::string::npos && n.find("`tiny/snapshots/seed-5/`") != std::string::npos &&
             n.find("final.data, inflection.data") != std::string::npos;
  EXPECT_TRUE(noted) << "no note names the structures";

  const fs::path out = s.dir / "out";
  fs::create_directories(out / "tiny/snapshots/seed-9");
  std::ofstream(out / "tiny/snapshots/seed-9/final.data") << "a former run's\n";
  write_figure(out.string(), f);
  EXPECT_EQ(read_file(out / "tiny/snapshots/seed-5/final.data"), "final of seed 5\n");
  EXPECT_EQ(read_file(out / "tiny/snapshots/seed-5/inflection.data"), "inflection of seed 5\n");
  EXPECT_FALSE(fs::exists(out / "tiny/snapshots/seed-5/final.xyz"));
  EXPECT_FALSE(fs::exists(out / "tiny/snapshots/seed-9")) << "a former run's structures stayed";
  EXPECT_TRUE(fs::exists(out / "tiny/curve.csv"));
}

TEST(Snapshots, ARunWithoutStructuresCarriesNone) {
  Scratch s("vem-test-snapshots-none");
  const auto study = tiny_study(s.dir);
  const auto runs = runs_with_folders(study, s.dir);  // no snapshots/ folders
  const auto published = load_published(std::string(VEM_SOURCE_DIR) + "/validation/published/paper_values.json");
  DeriveOptions o;
  o.resamples = 50;
  const auto f = derive_figure(study, ResultsByFigure{{"tiny", runs}}, published, o);
  EXPECT_TRUE(f.copies.empty());
  for (const auto& n : f.notes) EXPECT_EQ(n.find("structures of seed"), std::string::npos) << n;
}

}  // namespace
}  // namespace vem::reproduce
