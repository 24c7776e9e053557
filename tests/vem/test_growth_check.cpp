// The growth check judges the structure: soft voids (K_n 1e-4) engulfed by growing structural
// particles overlap them by more than tol_delta and never balance, but the structure is relaxed
// and the run goes on. A jammed structure (Phi_S 0.70) is still refused
// (tests/stability/test_extreme_scenes.cpp).
#include <gtest/gtest.h>

#include "protocol.hpp"
#include "scene_json.hpp"

using namespace vem::protocol;

TEST(GrowthCheck, EngulfedSoftVoidsDoNotMakeTheStructureStressed) {
  // Fig. 6's ci case k_nS 1e3, k_nV 0.1 (K_n 1e-4): refused after growth while the check looked
  // at every pair (largest overlap 0.013 r_S, unbalanced-force ratio 1). Whether a void ends up
  // engulfed depends on the trajectory, so three seeds run: every one must pass growth, and at
  // least one must show the engulfed case (a void overlap above tol_delta), or the test proves
  // nothing. (With the one-pass forces of eef4340 all three engulf: largest overlaps 0.012 -
  // 0.022 r_S, a void's.)
  // Seeds 1 and 3 also end growth by its cap, local damping leaving a gas that has not cooled, with
  // a collision in progress (S-S overlap 1.4 - 1.7e-4 r_S, above tol_delta 1e-4) that stores less
  // than the quiet level: the check passes them (refused before the check weighed the energy).
  int engulfed = 0, capped = 0;
  for (const int seed : {1, 2, 3}) {
    const nlohmann::json j = {{"structural", {{"count", 400}, {"volume_fraction", 0.4}, {"k_n", 1e3}, {"k_s", 1e-2}}},
                              {"voids", {{"count", 200}, {"k_n", 0.1}, {"k_s", 1e-5}}},
                              {"expansion", {{"q_max", 0.011}, {"relaxation", {{"mode", "fixed"}, {"length", 10}}}}},
                              {"record", {{"positions", false}, {"snapshots", {{"at_inflection", false}}}}},
                              {"seed", seed}};
    const Scene s = parse_scene(j, "engulfed.json").scene;
    RunOptions o;
    o.dir = ::testing::TempDir() + "/growth_engulfed_" + std::to_string(seed);
    o.force = true;
    const RunResult res = run_scene(s, o);  // throws RunFailure if growth is refused
    ASSERT_FALSE(res.curve.empty());
    const CycleRecord& grown = res.curve.front();  // the state after growth
    engulfed += grown.max_overlap_ratio > s.growth.relaxation.tol_delta;
    capped += grown.cap_hit;
    EXPECT_EQ(res.stop_reason, "q_max reached") << "seed " << seed;
  }
  EXPECT_GT(engulfed, 0) << "no seed left a void overlap above tol_delta: not the engulfed case";
  EXPECT_GT(capped, 0) << "no seed's growth reached its cap: the check's cap path is not exercised";
}

// The other side of the energy test: a jammed structure (Phi_S 0.70, beyond random close packing)
// whose growth relaxation is cut by a cap of 2 t0 ends by its cap, not by force balance, with
// overlaps that store far more than the quiet level: refused, and the message says so.
TEST(GrowthCheck, AJammedStructureCutByTheCapIsRefused) {
  const nlohmann::json j = {{"structural", {{"count", 300}, {"volume_fraction", 0.70}}},
                            {"voids", {{"count", 150}}},
                            {"growth", {{"relaxation", {{"cap", 2}, {"check_every", 1}}}}},
                            {"expansion", {{"q_max", 0.011}}},
                            {"record", {{"positions", false}, {"snapshots", {{"at_inflection", false}}}}},
                            {"seed", 1}};
  const Scene s = parse_scene(j, "jammed.json").scene;
  RunOptions o;
  o.dir = ::testing::TempDir() + "/growth_jammed_cap";
  o.force = true;
  try {
    run_scene(s, o);
    FAIL() << "a jammed structure passed the growth check";
  } catch (const RunFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ended by its cap"), std::string::npos) << what;
    EXPECT_NE(what.find("times the quiet level"), std::string::npos) << what;
  }
}
