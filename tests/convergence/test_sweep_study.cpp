// The sweep-study loader: the committed study expands as documented, and broken files give
// errors naming the file, the JSON pointer and what was expected. The command end to end on the
// ci preset.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "json_reader.hpp"
#include "sweep_study.hpp"

namespace vem::convergence {
namespace {

namespace fs = std::filesystem;

std::string write_tmp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("vem_sweep_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string error_of(const std::string& path) {
  try {
    load_sweep_study(path);
  } catch (const vem::protocol::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kMinimal = R"({"study": "s", "bases": {"a": {"scene": {"voids": {"count": 100}}}},
  "presets": {"p": {"seeds": [1, 2], "sweeps": [
    {"name": "len", "with": {"expansion": {"relaxation": {"mode": "fixed"}}},
     "set": "/expansion/relaxation/length", "values": [10, 100],
     "extra": [{"label": "adaptive", "scene": {"expansion": {"relaxation": {"mode": "adaptive"}}}}],
     "reference": 100, "default": "adaptive"}]}}})";

TEST(SweepStudy, CommittedStudyExpands) {
  const auto st = load_sweep_study(std::string(VEM_SOURCE_DIR) + "/studies/error_vs_runtime.json");
  for (const char* preset : {"full", "ci"}) {
    const auto settings = expand(st, preset);
    EXPECT_FALSE(settings.empty()) << preset;
    for (const auto& s : settings) EXPECT_FALSE(s.cases.empty());
  }
}

TEST(SweepStudy, ValuesAreWrittenAtThePointerOnTopOfWith) {
  const auto st = load_sweep_study(write_tmp("min.json", kMinimal));
  const auto settings = expand(st, "p");
  ASSERT_EQ(settings.size(), 3u);
  ASSERT_EQ(settings[0].cases.size(), 2u);
  const auto& c = settings[0].cases[0];
  EXPECT_EQ(c.scene.expansion.relaxation.mode, vem::protocol::RelaxationSpec::Mode::fixed);
  EXPECT_DOUBLE_EQ(c.scene.expansion.relaxation.length, 10.0);
  EXPECT_EQ(c.scene.voids.count, 100);
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(settings[2].cases[0].scene.expansion.relaxation.mode, vem::protocol::RelaxationSpec::Mode::adaptive);
  EXPECT_EQ(st.presets.at("p").sweeps[0].reference, "100");
}

TEST(SweepStudy, ReferenceMustNameASetting) {
  std::string text = kMinimal;
  text.replace(text.find("\"reference\": 100"), 16, "\"reference\": 1000");
  const std::string p = write_tmp("ref.json", text);
  EXPECT_EQ(error_of(p), p + ": /presets/p/sweeps/0/reference: expected one of the sweep's settings: 10, 100, adaptive, found the number 1000");
}

TEST(SweepStudy, UnknownBaseAndUnknownKeyAreNamed) {
  std::string text = kMinimal;
  text.replace(text.find("\"name\": \"len\""), 13, "\"name\": \"len\", \"bases\": [\"b\"]");
  std::string p = write_tmp("base.json", text);
  EXPECT_EQ(error_of(p), p + ": /presets/p/sweeps/0/bases/0: expected one of the bases: a, found the string \"b\"");
  text = kMinimal;
  text.replace(text.find("\"name\": \"len\""), 13, "\"name\": \"len\", \"knobs\": 1");
  p = write_tmp("key.json", text);
  EXPECT_EQ(error_of(p).rfind(p + ": /presets/p/sweeps/0/knobs: unknown key \"knobs\"", 0), 0u) << error_of(p);
}

TEST(SweepStudy, ABadSceneValueNamesTheSetting) {
  std::string text = kMinimal;
  text.replace(text.find("[10, 100]"), 9, "[-5, 100]");
  const auto st = load_sweep_study(write_tmp("neg.json", text));
  try {
    expand(st, "p");
    FAIL() << "expected an error";
  } catch (const vem::protocol::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("setting -5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/expansion/relaxation/length"), std::string::npos) << e.what();
  }
}

TEST(ErrorVsRuntimeCommand, CiPresetWritesTheReport) {
  const fs::path dir = fs::temp_directory_path() / ("vem_evr_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string cmd = std::string("cd '") + VEM_SOURCE_DIR + "' && '" + VEM_BINARY +
                          "' error-vs-runtime --preset ci -J 2 --resamples 100 --cache '" + (dir / "cache").string() +
                          "' -o '" + (dir / "out").string() + "' > '" + (dir.string() + ".log") + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << dir.string() << ".log";
  std::ifstream in(dir / "out" / "values.json");
  const auto j = nlohmann::json::parse(in);
  const auto& base = j["bases"]["fig1_n0.25"];
  for (const char* q : {"q_i", "cn_i", "slope", "phi_t_i"}) EXPECT_TRUE(base["band"][q].is_number()) << q;
  for (const auto& [name, sw] : base["sweeps"].items()) {
    bool ref_seen = false;
    for (const auto& s : sw["settings"]) {
      EXPECT_TRUE(s["found"].get<bool>()) << name << " " << s["label"];
      EXPECT_GT(s["wall_per_run_s"].get<double>(), 0.0);
      if (s["label"] == sw["reference"]) {
        ref_seen = true;
        EXPECT_EQ(s["q_i"]["error"]["value"].get<double>(), 0.0);
      }
    }
    EXPECT_TRUE(ref_seen) << name;
    EXPECT_FALSE(sw["knee"].get<std::string>().empty()) << name;  // the reference always qualifies
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "REPORT.md"));
  EXPECT_TRUE(fs::exists(dir / "out" / "table.csv"));
  // A rerun finds every case in the cache.
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream again(dir / "out" / "values.json");
  const auto k = nlohmann::json::parse(again);
  EXPECT_EQ(k["provenance"]["cached"], k["provenance"]["runs"]);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vem::convergence
