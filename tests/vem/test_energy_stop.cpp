// The energy stop rule ends a run at the same distance in q past its threshold at every
// increment: the curve then extends equally far beyond the inflection, whatever the resolution.
#include <gtest/gtest.h>

#include "protocol.hpp"
#include "scene_json.hpp"

using namespace vem::protocol;

namespace {

RunResult run_with_increment(double increment) {
  nlohmann::json j = {{"structural", {{"count", 200}, {"volume_fraction", 0.4}}},
                      {"voids", {{"count", 100}}},
                      {"growth", {{"relaxation", {{"mode", "fixed"}, {"length", 30}}}}},
                      {"expansion", {{"increment_q", increment},
                                     {"q_max", 3.0},
                                     {"energy_stop", {{"threshold", 1e-4}, {"q_past", 0.1}}},
                                     {"relaxation", {{"mode", "fixed"}, {"length", 20}}}}},
                      {"record", {{"positions", false}, {"snapshots", {{"at_inflection", false}}}}},
                      {"seed", 4}};
  RunOptions o;
  o.dir = ::testing::TempDir() + "/energy_stop_" + std::to_string(increment);
  o.force = true;
  return run_scene(parse_scene(j, "energy_stop.json").scene, o);
}

}  // namespace

TEST(EnergyStop, RunsTheSameDistanceInQAtEveryIncrement) {
  for (double increment : {0.01, 0.02}) {
    const RunResult res = run_with_increment(increment);
    ASSERT_NE(res.stop_reason.find("strain energy passed"), std::string::npos) << res.stop_reason;
    std::size_t first = 0;
    while (first < res.curve.size() && !(res.curve[first].strain_energy_dimless > 1e-4)) ++first;
    ASSERT_LT(first, res.curve.size());
    const double past = res.curve.back().q - res.curve[first].q;
    EXPECT_GE(past, 0.1 - 1e-9) << "increment " << increment;
    EXPECT_LT(past, 0.1 + increment) << "increment " << increment;
    EXPECT_LT(res.curve.back().q, 2.9) << "the rule, not q_max, ended the run";
  }
}

TEST(EnergyStop, TheCountOfCyclesIsRefusedWithItsReplacement) {
  const nlohmann::json j = {{"expansion", {{"energy_stop", {{"cycles", 20}}}}}};
  try {
    parse_scene(j, "old.json");
    FAIL() << "accepted energy_stop.cycles";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("old.json"), std::string::npos) << what;
    EXPECT_NE(what.find("/expansion/energy_stop/cycles"), std::string::npos) << what;
    EXPECT_NE(what.find("q_past"), std::string::npos) << what;
  }
}
