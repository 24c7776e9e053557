// Study files: strict parsing and the expansion into cases (base, preset, case, seed).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "json_reader.hpp"
#include "figure.hpp"
#include "scene_json.hpp"
#include "study.hpp"

using namespace vem::studies;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}
std::string error_of(const std::string& text) {
  try {
    const auto s = load_study(write("bad_study.json", text));
    for (const auto& [name, p] : s.presets) expand_cases(s, name);
  } catch (const vem::protocol::InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Studies, CasesMergeBasePresetCaseAndSeed) {
  const auto s = load_study(write("s.json", R"({
    "figure": "figX", "caption": "test", "derive": "inflection_vs_n",
    "scene": {"structural": {"volume_fraction": 0.3}, "expansion": {"q_max": 1.5}},
    "presets": {"ci": {"scene": {"structural": {"count": 300}},
                       "cases": [{"voids": {"count": 100}}, {"voids": {"count": 200}, "structural": {"count": 400}}],
                       "seeds": [4, 5]}}})"));
  const auto cases = expand_cases(s, "ci");
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].scene.structural.count, 300);
  EXPECT_EQ(cases[0].scene.voids.count, 100);
  EXPECT_DOUBLE_EQ(cases[0].scene.structural.volume_fraction, 0.3);
  EXPECT_EQ(cases[0].seed, 4u);
  EXPECT_EQ(cases[1].seed, 5u);
  EXPECT_EQ(cases[2].scene.structural.count, 400);  // the case overrides the preset
  EXPECT_EQ(cases[3].scene.voids.count, 200);
  EXPECT_NE(cases[0].scene_hash, cases[1].scene_hash);
  EXPECT_EQ(cases[2].label, "structural.count 400, voids.count 200, seed 4");  // keys sorted
}

TEST(Studies, TheRepositorysStudiesAllParseAndExpand) {
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(VEM_SOURCE_DIR "/studies"))
    if (e.path().extension() == ".json" && e.path().filename().string().rfind("fig", 0) == 0) {
      const auto s = load_study(e.path().string());
      ++files;
      if (!s.uses.empty()) continue;
      for (const char* preset : {"ci", "paper"}) EXPECT_FALSE(expand_cases(s, preset).empty()) << s.figure << " " << preset;
    }
  EXPECT_EQ(files, 8u);
}

TEST(Studies, ErrorsNameTheFilePresetAndCase) {
  std::string e = error_of(R"({"figure": "f", "presets": {"ci": {"cases": [{}, {"voids": {"count": -1}}]}}})");
  EXPECT_NE(e.find("bad_study.json (preset ci, case 1): /voids/count: expected an integer >= 0"), std::string::npos) << e;
  e = error_of(R"({"figure": "f", "presets": {"ci": {"cases": {"a": 1}}}})");
  EXPECT_NE(e.find("/presets/ci/cases: expected an array of scene overrides"), std::string::npos) << e;
  e = error_of(R"({"figure": "f", "presets": {"ci": {"seedz": [1]}}})");
  EXPECT_NE(e.find("/presets/ci/seedz: unknown key"), std::string::npos) << e;
  e = error_of(R"({"figure": "f", "derive": "everything", "presets": {"ci": {}}})");
  EXPECT_NE(e.find("/derive: expected one of"), std::string::npos) << e;
  e = error_of(R"({"caption": "no figure", "presets": {"ci": {}}})");
  EXPECT_NE(e.find("/figure: expected the figure's name"), std::string::npos) << e;
  e = error_of(R"({"figure": "f", "presets": {"ci": {"seeds": [1e400]}}})");
  EXPECT_NE(e.find("bad_study.json: malformed JSON"), std::string::npos) << e;
  try {
    load_study(::testing::TempDir());
    ADD_FAILURE() << "a folder was read as a study";
  } catch (const vem::protocol::InputError& err) {
    EXPECT_NE(std::string(err.what()).find("is a folder, not a study file"), std::string::npos) << err.what();
  }
  e = error_of(R"({"figure": "f"})");
  EXPECT_NE(e.find("/presets: expected presets with cases, or \"uses\""), std::string::npos) << e;
}

// Runs relaxed for less than the converged length (or adaptively) are named; converged ones not.
TEST(Studies, UnconvergedRelaxationIsLabelled) {
  auto run = [](const char* relaxation, double k_nv) {
    vem::studies::CaseResult r;
    r.c.scene = vem::protocol::parse_scene(nlohmann::json::parse(std::string(R"({"voids": {"k_n": )") +
                                                                 std::to_string(k_nv) + R"(}, "expansion": {"relaxation": )" +
                                                                 relaxation + "}}"),
                                           "t.json")
                    .scene;
    return r;
  };
  EXPECT_EQ(vem::reproduce::unconverged_relaxation({run("{}", 100), run(R"({"length": 30000})", 100)}), "");
  EXPECT_EQ(vem::reproduce::unconverged_relaxation({run(R"({"length": 3000})", 1e-5)}), "");  // soft voids
  EXPECT_EQ(vem::reproduce::unconverged_relaxation(
                {run(R"({"length": 1000})", 100), run(R"({"length": 1000})", 100), run("{}", 100)}),
            "1000 t0 per cycle (converged: 1e+04 t0) for 2 of 3 runs");
  EXPECT_EQ(vem::reproduce::unconverged_relaxation({run(R"({"mode": "adaptive"})", 100)}),
            "the adaptive rule for 1 of 1 runs");
}
