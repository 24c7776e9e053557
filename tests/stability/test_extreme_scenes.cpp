// Extreme scenes (issue 7, item 2): each either finishes within stated limits (every number of
// every row finite, kinetic energy below the blow-up bound, strain energy and overlaps bounded)
// or stops early with a message naming the limit and what to change; never a crash, a hang or a
// garbage curve. Small N_S (200-400) where N itself is not the point; each run is bounded in wall
// time (SIGKILL past the limit counts as a failure: "never a hang").
//
// The limits (Limits in extreme.hpp), for the paper's materials (k_nV = k_nS / 10):
//   - E / (N k_nS r_S^2) <= 0.05: the energy rule stops a run 20 cycles (0.1 in q) after this
//     passes 1e-4; measured ends are 6e-4 - 6e-3. 0.05 is every contact overlapping by ~0.6 r_S.
//   - largest overlap of any contact <= 1 r_S: at the end of stage III the largest overlaps
//     (void-structural and void-void, the soft pairs) measured 0.27 - 0.8 r_S.
//   - largest structural-structural overlap in the final state <= 0.2 r_S (measured 0.04 - 0.09);
//     0.4 r_S when the voids are stiffer than the structure (K_n 10: measured 0.27).
#include <cmath>

#include "extreme.hpp"

using vem::testing::expect_finished_within;
using vem::testing::expect_refused;
using vem::testing::Limits;
using vem::testing::run_extreme;
using nlohmann::json;

namespace {
constexpr double kLimit = 240.0;  // s of wall time per run (a loaded 2-core machine); a hang is killed
}

// K_n = k_nV / k_nS = 10: voids stiffer than the structure. The time step follows the stiffest
// pair (void-void, k 5e3 N/m, at the void mass floor m_S/10): it must fall by sqrt(10) against
// K_n = 1, as the paper notes ("for k_nV > k_nS the time step falls").
TEST(ExtremeScenes, VoidsTenTimesStifferThanTheStructure) {
  const auto stiff = run_extreme("kn10", {{"structural", {{"count", 200}}}, {"voids", {{"count", 100}, {"k_n", 1e4}}}}, kLimit);
  Limits lim;
  lim.ss_overlap_ratio = 0.4;  // the structure is the soft party: the voids squeeze it
  expect_finished_within(stiff, lim);
  const auto one = run_extreme("kn1", {{"structural", {{"count", 200}}}, {"voids", {{"count", 100}, {"k_n", 1e3}}},
                                       {"expansion", {{"q_max", 0.05}}}}, kLimit);
  ASSERT_EQ(one.child.exit_code, 0) << one.child.err;
  const double dt10 = stiff.curve.col("dt").front(), dt1 = one.curve.col("dt").front();
  EXPECT_LT(dt10, dt1);
  EXPECT_NEAR(dt10 / dt1, 1.0 / std::sqrt(10.0), 1e-9);
  std::printf("[stability] dt at K_n 10: %.4g s, at K_n 1: %.4g s (ratio %.4f, expected 1/sqrt(10))\n", dt10, dt1,
              dt10 / dt1);
}

// K_n = 1e-8 (k_nV 1e-5 N/m): voids softer than anything in the paper's Fig. 6. They pass through
// the structure almost freely; the run must still finish with a clean curve. Short: q_max 0.6,
// expansion cap 100 t0.
TEST(ExtremeScenes, VoidsAHundredMillionTimesSofter) {
  const auto e = run_extreme("kn1e-8", {{"voids", {{"k_n", 1e-5}}},
                                        {"expansion", {{"q_max", 0.6}, {"relaxation", {{"cap", 100}}}}}}, kLimit);
  Limits lim;
  lim.max_overlap_ratio = 1.0 + 0.6;  // a void may sit inside a structural particle: r_S + r_V
  lim.ss_overlap_ratio = 0.05;
  lim.strain_energy_dimless = 1e-4;   // never reaches the energy rule's threshold
  expect_finished_within(e, lim);
  EXPECT_EQ(e.run_json.value("stop_reason", ""), "q_max reached");
}

TEST(ExtremeScenes, DiluteStructurePhiS020) {
  expect_finished_within(run_extreme("phi0.20", {{"structural", {{"volume_fraction", 0.2}}}}, kLimit), Limits{});
}

TEST(ExtremeScenes, PapersUpperBoundPhiS055) {
  expect_finished_within(run_extreme("phi0.55", {{"structural", {{"volume_fraction", 0.55}}}}, kLimit), Limits{});
}

// Near or beyond the paper's upper bound (Phi_S < ~0.62): a result, or growth refused with its
// diagnostic; never a hang. Both are measured to finish at N_S 300 (frictionless random close
// packing is ~0.64); both warn that they are beyond the paper's range.
void near_the_bound(const std::string& name, double phi) {
  const auto e = run_extreme(name, {{"structural", {{"volume_fraction", phi}}}}, kLimit);
  EXPECT_NE(e.child.err.find("is above the paper's range"), std::string::npos) << e.child.err;
  if (e.child.exit_code == 3)
    expect_refused(e, 3, {"the structure is still stressed after growth", "/growth/relaxation/cap"});
  else
    expect_finished_within(e, Limits{});
}

TEST(ExtremeScenes, BeyondThePapersRangePhiS060) { near_the_bound("phi0.60", 0.60); }
TEST(ExtremeScenes, BeyondThePapersRangePhiS063) { near_the_bound("phi0.63", 0.63); }

// Phi_S 0.70: between random close packing (~0.64) and the densest packing (0.7405, refused at
// parse time). Frictionless growth jams: the run must stop after growth saying why and what to change.
TEST(ExtremeScenes, BeyondRandomClosePackingPhiS070IsRefusedAfterGrowth) {
  const auto e = run_extreme("phi0.70", {{"structural", {{"volume_fraction", 0.70}}}}, kLimit);
  expect_refused(e, 3, {"the structure is still stressed after growth", "largest overlap", "Phi_S 0.7",
                        "/growth/relaxation/cap", "/growth/relaxation/tol_delta"});
}

// n = N_V / N_S = 4: many voids; the inflection moves to q_i ~ 0.82 / 4^(1/3) = 0.52.
TEST(ExtremeScenes, ManyVoidsN4) {
  expect_finished_within(run_extreme("n4", {{"structural", {{"count", 200}}}, {"voids", {{"count", 800}}}}, kLimit),
                         Limits{});
}

// n = 0.05: few, large voids (q_i ~ 0.82 / 0.05^(1/3) = 2.2); q_max 3 (minimum image allows 3.6
// at N_S 400). Increment 0.01 to keep it short.
TEST(ExtremeScenes, FewVoidsN005) {
  const auto e = run_extreme("n0.05", {{"structural", {{"count", 400}}}, {"voids", {{"count", 20}}},
                                       {"expansion", {{"q_max", 3.0}, {"increment_q", 0.01}}}}, kLimit);
  expect_finished_within(e, Limits{});
}

// r_V0 = 1e-4 r_S: radius ratio 1:10000 at the start (the neighbour grids must cope), with an
// explicit increment of 0.01.
TEST(ExtremeScenes, TinyVoidStartRadius) {
  expect_finished_within(run_extreme("rv0-1e-4", {{"voids", {{"start_q", 1e-4}}}, {"expansion", {{"increment_q", 0.01}}}}, kLimit),
                         Limits{});
}

// r_V0 = 1e-4 r_S with the default increment (= r_V0): 6000 cycles to q 0.6. Most cycles have no
// contact and cost only their record; the run must finish in bounded time and memory. (Before the
// checkpoint appended its rows instead of rewriting the whole curve, this took 89 s instead of 14 s
// here, and grew with the square of the number of cycles.)
TEST(ExtremeScenes, TinyVoidStartRadiusWithItsDefaultIncrement) {
  const auto e = run_extreme("rv0-default-inc", {{"voids", {{"start_q", 1e-4}}}, {"expansion", {{"q_max", 0.6}}}}, kLimit);
  expect_finished_within(e, Limits{});
  EXPECT_EQ(e.curve.rows.size(), 6000u);  // q = 1e-4 (row 0) .. 0.6
  EXPECT_LT(e.child.max_rss_kb, 200 * 1024) << "peak memory of a 450-particle run";
}

// A huge increment, 0.2 r_S per cycle (40 times the paper's): each cycle is a violent compression
// that the relaxation cap cannot settle. It must not blow up silently: it finishes with bounded
// energies and its under-relaxed cycles flagged (cap_hit), or the blow-up detector stops it.
TEST(ExtremeScenes, HugeIncrement) {
  const auto e = run_extreme("huge-increment", {{"expansion", {{"increment_q", 0.2}, {"q_max", 1.6}}}}, kLimit);
  if (e.child.exit_code == 3) {
    expect_refused(e, 3, {"numerical blow-up", "/blowup_energy", "/time_step/safety"});
    return;
  }
  Limits lim;
  lim.max_overlap_ratio = 2 * 1.605;   // voids of 1.605 r_S may interpenetrate (measured 1.97)
  lim.strain_energy_dimless = 0.2;     // measured 0.035: compressed well past stage III
  lim.ss_overlap_ratio = 0.4;          // measured 0.15
  expect_finished_within(e, lim);
  int capped = 0;
  for (double x : e.curve.col("cap_hit")) capped += x > 0.5;
  EXPECT_GT(capped, 0) << "the under-relaxed cycles must be flagged";
}

// N_S 10: the box of Eq. 6 is too small for minimum image; refused at parse time (exit 2).
TEST(ExtremeScenes, TenStructuralParticlesAreRefused) {
  const auto e = run_extreme("ns10", {{"structural", {{"count", 10}}}}, 30);
  expect_refused(e, 2, {"/structural/count", "too small for minimum image", "use more structural particles or a smaller q_max"});
  EXPECT_LT(e.child.wall_s, 10.0);
}
