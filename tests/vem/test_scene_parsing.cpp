// Scene files: every error class stops the run before it starts, with the file, the JSON pointer,
// what was found and what was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "scene_json.hpp"

using namespace vem::protocol;
using nlohmann::json;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scene(json::parse(text), "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(SceneParsing, DefaultsAreThePapersWhereItGivesThem) {
  const Scene s = parse_scene(json::object(), "s.json").scene;
  EXPECT_EQ(s.structural.count, 8000);
  EXPECT_DOUBLE_EQ(s.structural.radius, 2.5e-7);
  EXPECT_DOUBLE_EQ(s.structural.volume_fraction, 0.4);
  EXPECT_DOUBLE_EQ(s.structural.material.density, 3690);
  EXPECT_DOUBLE_EQ(s.structural.material.k_n, 1e3);
  EXPECT_DOUBLE_EQ(s.structural.material.k_s, 1e-2);
  EXPECT_DOUBLE_EQ(s.voids.material.density, 369);
  EXPECT_DOUBLE_EQ(s.voids.material.k_n, 1e2);
  EXPECT_DOUBLE_EQ(s.voids.material.k_s, 1e-2);
  EXPECT_DOUBLE_EQ(s.voids.start_q, 0.005);
  EXPECT_DOUBLE_EQ(s.increment(), 0.005);
  EXPECT_EQ(s.growth.steps, 10);
  EXPECT_EQ(s.damping, vem::dem::DampingKind::local);
  EXPECT_DOUBLE_EQ(s.damping_coefficient, 0.7);
  EXPECT_DOUBLE_EQ(s.record.cn_epsilon, 0.01);
}

TEST(SceneParsing, BoxEdgeFollowsEq6) {
  const Scene s = parse_scene(json::parse(R"({"structural": {"count": 4000, "volume_fraction": 0.3}})"), "s.json").scene;
  const double expected = 2.5e-7 * std::cbrt(4.0 * 3.14159265358979323846 * 4000 / (3.0 * 0.3));
  EXPECT_NEAR(s.box_edge(), expected, 1e-15 * expected);
  // Check the definition itself: N_S spheres of r_S fill Phi_S of the box.
  const double phi = 4000 * 4.0 / 3.0 * 3.14159265358979323846 * std::pow(2.5e-7, 3) / std::pow(s.box_edge(), 3);
  EXPECT_NEAR(phi, 0.3, 1e-12);
}

TEST(SceneParsing, ResolvedSceneRoundTripsWithTheSameHash) {
  const Scene a = parse_scene(json::parse(R"({"voids": {"count": 300}, "seed": 7})"), "s.json").scene;
  const Scene b = parse_scene(scene_to_json(a), "resolved.json").scene;
  EXPECT_EQ(scene_hash(a), scene_hash(b));
  const Scene c = parse_scene(json::parse(R"({"voids": {"count": 300}, "seed": 8})"), "s.json").scene;
  EXPECT_NE(scene_hash(a), scene_hash(c));
}

TEST(SceneParsing, UnknownKeysAreErrorsAtTheirPath) {
  EXPECT_NE(error_of(R"({"structurl": {}})").find("s.json: /structurl: unknown key \"structurl\""), std::string::npos);
  EXPECT_NE(error_of(R"({"voids": {"cont": 3}})").find("s.json: /voids/cont: unknown key \"cont\"; expected one of:"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"expansion": {"relaxation": {"tolF": 1}}})").find("/expansion/relaxation/tolF: unknown key"),
            std::string::npos);
}

TEST(SceneParsing, WrongTypesNameWhatWasFoundAndExpected) {
  EXPECT_EQ(error_of(R"({"voids": {"count": "many"}})"),
            "s.json: /voids/count: expected an integer >= 0 and <= 100000000, found the string \"many\"");
  EXPECT_EQ(error_of(R"({"voids": {"count": 0.5}})"),
            "s.json: /voids/count: expected an integer >= 0 and <= 100000000, found the number 0.5");
  EXPECT_EQ(error_of(R"({"damping": 3})"), "s.json: /damping: expected an object, found the number 3");
  EXPECT_EQ(error_of(R"({"record": {"positions": "yes"}})"),
            "s.json: /record/positions: expected true or false, found the string \"yes\"");
  EXPECT_EQ(error_of(R"({"damping": {"kind": "cundall"}})"),
            "s.json: /damping/kind: expected one of \"local\", \"viscous\", \"none\", \"fire\", found the string \"cundall\"");
  EXPECT_EQ(error_of(R"({"record": {"snapshots": {"q": [0.5, "x"]}}})"),
            "s.json: /record/snapshots/q/1: expected a number >= 0, found the string \"x\"");
  EXPECT_EQ(error_of(R"([1, 2])"), "s.json: /: expected an object, found an array [1,2]");
}

TEST(SceneParsing, IntegralFloatsAreAcceptedAsCounts) {
  EXPECT_EQ(parse_scene(json::parse(R"({"structural": {"count": 4000.0}})"), "s.json").scene.structural.count, 4000);
}

TEST(SceneParsing, OutOfRangeValues) {
  EXPECT_EQ(error_of(R"({"voids": {"count": -3}})"),
            "s.json: /voids/count: expected an integer >= 0 and <= 100000000, found the number -3");
  EXPECT_EQ(error_of(R"({"voids": {"k_n": 0}})"), "s.json: /voids/k_n: expected a number > 0, found the number 0");
  EXPECT_EQ(error_of(R"({"structural": {"radius": -1e-7}})"),
            "s.json: /structural/radius: expected a number > 0, found the number -1e-07");
  EXPECT_EQ(error_of(R"({"damping": {"coefficient": 1.0}})"),
            "s.json: /damping/coefficient: expected a number >= 0 and < 1, found the number 1.0");
  EXPECT_EQ(error_of(R"({"time_step": {"safety": 3}})"),
            "s.json: /time_step/safety: expected a number > 0 and <= 2, found the number 3");
}

TEST(SceneParsing, GeometricImpossibilityIsAnErrorBeyondThePapersRangeAWarning) {
  EXPECT_NE(error_of(R"({"structural": {"volume_fraction": 0.75}})")
                .find("/structural/volume_fraction: expected a structural volume fraction <= 0.7405"),
            std::string::npos);
  const auto p = parse_scene(json::parse(R"({"structural": {"volume_fraction": 0.6}})"), "s.json");
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("above the paper's range"), std::string::npos);
  EXPECT_TRUE(parse_scene(json::parse(R"({"structural": {"volume_fraction": 0.5}})"), "s.json").warnings.empty());
}

TEST(SceneParsing, TooSmallABoxIsRefusedForMinimumImage) {
  const std::string e = error_of(R"({"structural": {"count": 10}})");
  EXPECT_NE(e.find("s.json: /structural/count: the box of edge"), std::string::npos) << e;
  EXPECT_NE(e.find("too small for minimum image"), std::string::npos) << e;
  // The same count passes when the voids never grow as far.
  EXPECT_EQ(error_of(R"({"structural": {"count": 100}, "expansion": {"q_max": 1.5}})"), "(no error)");
}

TEST(SceneParsing, Contradictions) {
  EXPECT_NE(error_of(R"({"voids": {"start_q": 2}, "expansion": {"q_max": 1.5}})").find("/voids/start_q: expected a value below /expansion/q_max"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"voids": {"count": 0}, "growth": {"steps": 0}})").find("/voids/count"), std::string::npos);
}

TEST(SceneParsing, FilesMalformedOrMissing) {
  const std::string path = ::testing::TempDir() + "/malformed.json";
  std::ofstream(path) << "{\"voids\": {\"count\": 3,}}";
  try {
    load_scene(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": malformed JSON"), std::string::npos) << e.what();
  }
  try {
    load_scene(::testing::TempDir() + "/does-not-exist.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the scene file"), std::string::npos);
  }
}
