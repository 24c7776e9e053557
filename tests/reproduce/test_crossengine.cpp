// The cross-engine section of reproduce-paper on a tiny study: both engines run every case, the
// viscous comparison becomes a law per case with its measured deltas, the local comparison and
// the Eq. 7 comparison become notes, the tables hold one row per case and mode and both engines'
// mean curves; a case that cannot be compared is a failed law with its reason, not an exception.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "crossengine.hpp"
#include "study.hpp"

namespace vem::reproduce {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

std::size_t lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(CrossEngine, BothEnginesEveryCaseLawsNotesAndTables) {
  // Case 0: a small Fig. 1-like case. Case 1: translation refused (voids inserted after growth):
  // it must come back as a failed law that names the reason.
  const auto study = vem::studies::load_study(write("crossengine.json", R"({
    "figure": "crossengine", "caption": "test", "derive": "crossengine",
    "scene": {"structural": {"volume_fraction": 0.4},
              "growth": {"relaxation": {"mode": "fixed", "length": 50, "tol_delta": 0.05}},
              "expansion": {"increment_q": 0.02, "energy_stop": {"threshold": 0}, "q_max": 1.6,
                            "relaxation": {"mode": "fixed", "length": 10}},
              "record": {"positions": false, "snapshots": {"at_inflection": false}}},
    "presets": {"ci": {"cases": [{"structural": {"count": 200}, "voids": {"count": 100}},
                                 {"structural": {"count": 200}, "voids": {"count": 100, "insert": "after_growth"}}],
                       "seeds": [1, 2]}}})"));
  const auto published = load_published(std::string(VEM_SOURCE_DIR) + "/validation/published/paper_values.json");
  CrossengineOptions o;
  o.work_dir = ::testing::TempDir() + "/crossengine_work";
  std::filesystem::remove_all(o.work_dir);
  const FigureResult f = derive_crossengine(study, "ci", published, o);
  ASSERT_EQ(f.laws.size(), 2u);
  EXPECT_NE(f.laws[0].detail.find("delta q_i"), std::string::npos) << f.laws[0].detail;
  EXPECT_NE(f.laws[0].detail.find("2 seeds"), std::string::npos) << f.laws[0].detail;
  EXPECT_FALSE(f.laws[1].pass);
  EXPECT_NE(f.laws[1].detail.find("not compared"), std::string::npos) << f.laws[1].detail;
  EXPECT_NE(f.laws[1].detail.find("after_growth"), std::string::npos) << f.laws[1].detail;
  // Case 0 ran 2 seeds x 2 modes x 2 engines.
  EXPECT_EQ(f.runs, 8u);
  EXPECT_GT(f.run_time, 0.0);
  ASSERT_TRUE(f.tables.count("features.csv"));
  EXPECT_EQ(lines(f.tables.at("features.csv")), 1u + 2u);  // header + viscous + local of case 0
  ASSERT_TRUE(f.tables.count("curves_case0.csv"));
  EXPECT_GT(lines(f.tables.at("curves_case0.csv")), 20u);
  bool local_note = false, eq7_note = false;
  for (const auto& n : f.notes) {
    local_note = local_note || n.find("LIGGGHTS emulation") != std::string::npos;
    eq7_note = eq7_note || n.find("Eq. 7") != std::string::npos;
  }
  EXPECT_TRUE(local_note);
  EXPECT_TRUE(eq7_note);
}

}  // namespace
}  // namespace vem::reproduce
