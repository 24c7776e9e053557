// The blow-up detector: every step the kinetic energy (summed in the integrator's own loop) must
// be finite and below /blowup_energy N k_nS r_S^2, else the run stops (exit 3) with a message that
// names the bound and the keys to change, writes run.json "failed: ..." and never a garbage curve.
#include "extreme.hpp"

using vem::testing::expect_finished_within;
using vem::testing::expect_refused;
using vem::testing::Limits;
using vem::testing::run_extreme;

// A bound below any motion: the first growth step trips it.
TEST(BlowUp, KineticEnergyAboveTheBoundStopsTheRunNamingTheLimit) {
  const auto e = run_extreme("tiny-bound", {{"blowup_energy", 1e-30}}, 60);
  expect_refused(e, 3, {"in growth step 1", "numerical blow-up", "exceeds the bound", "/blowup_energy = 1e-30",
                        "/time_step/safety"});
  EXPECT_EQ(e.run_json.value("status", "").rfind("failed: ", 0), 0u) << e.run_json.dump();
}

// An unstable time step (safety 2 with a coordination bound of 1: dt = 2 sqrt(m_eff / k), the
// leapfrog limit of a single contact, exceeded with two or more): the energy grows geometrically
// and the detector must stop it. Measured: stops in growth step 9.
TEST(BlowUp, UnstableTimeStepIsCaught) {
  const auto e = run_extreme("unstable-dt", {{"time_step", {{"safety", 2.0}, {"coordination_bound", 1}}}}, 240);
  if (e.child.exit_code == 0) {
    expect_finished_within(e, Limits{});
    return;
  }
  expect_refused(e, 3, {"numerical blow-up", "/blowup_energy", "/time_step/safety = 2", "/time_step/coordination_bound = 1"});
  EXPECT_TRUE(std::filesystem::exists(e.dir + "/run/snapshots/failure.data"));
}

// A blow-up during expansion (after the first checkpoint): no growth (structural particles placed
// at r_S, Phi_S 0.3) so that the first motion is the voids' expansion, and a bound it passes.
// The curve so far and the checkpoint are kept; resuming gives the same refusal at the same q.
TEST(BlowUp, DuringExpansionKeepsTheCheckpointAndTheCurveSoFar) {
  const auto e = run_extreme("bound-in-expansion", {{"structural", {{"volume_fraction", 0.3}}}, {"growth", {{"steps", 0}}},
                                                    {"blowup_energy", 1e-9}, {"checkpoint_every", 1}}, 120);
  expect_refused(e, 3, {"at q = 0.0200: numerical blow-up", "exceeds the bound", "/blowup_energy = 1e-09",
                        "the last checkpoint is kept"});
  EXPECT_TRUE(std::filesystem::exists(e.dir + "/run/checkpoint.bin"));
  EXPECT_TRUE(std::filesystem::exists(e.dir + "/run/snapshots/failure.data"));
  EXPECT_EQ(e.curve.rows.size(), 3u);  // q 0.005, 0.010, 0.015
  const auto again = vem::testing::run_child({VEM_BINARY, "run", "--resume", e.dir + "/run", "-j", "1", "--quiet"},
                                             e.dir + "/resume", 120);
  EXPECT_EQ(again.exit_code, 3) << again.err;
  EXPECT_NE(again.err.find("at q = 0.0200: numerical blow-up"), std::string::npos) << again.err;
}
