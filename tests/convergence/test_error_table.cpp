// The error table on synthetic runs with known inflections: CN(q) curves from an asymmetric
// Richards step (q_i = qm exactly when the baseline is linear) with AR(1) seed noise, grouped as
// the runs of three settings of one sweep. The errors against the reference must recover the
// known shifts, the knee must be the cheapest setting inside the seed-to-seed band, and the
// intercept fit must return known limits.
#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>

#include "error_report.hpp"
#include "error_table.hpp"
#include "scene_json.hpp"
#include "synthetic.hpp"

namespace vem::convergence {
namespace {

namespace at = vem::analysis::testing;

std::vector<vem::protocol::CycleRecord> synthetic_run(double qm, std::uint64_t seed, double sigma) {
  at::Richards truth;
  truth.b2 = 0.0;  // linear baseline: the steepest point is qm itself
  truth.qm = qm;
  at::Normal normal(seed);
  const double rho = 0.5;
  double noise = 0.0;
  std::vector<vem::protocol::CycleRecord> rows;
  int cycle = 0;
  for (double q : at::grid(0.005, 0.005, 2.0)) {
    noise = rho * noise + std::sqrt(1 - rho * rho) * sigma * normal();
    vem::protocol::CycleRecord r;
    r.cycle = cycle++;
    r.q = q;
    r.cn = truth.f(q) + noise;
    r.t0_spent = 10.0;
    rows.push_back(r);
  }
  return rows;
}

struct Fixture {
  SweepStudy study;
  std::vector<SettingCases> settings;
  std::vector<vem::studies::CaseResult> results;
};

// One base, one sweep of three settings: "ref" (qm 1.0, 100 s per run), "near" (qm 1.002,
// 10 s, the default), "far" (qm 1.3, 1 s).
Fixture fixture() {
  Fixture f;
  f.study.name = "synthetic";
  f.study.bases["b"] = nlohmann::json::object();
  f.study.base_order = {"b"};
  Preset p;
  p.seeds = {1, 2, 3, 4, 5, 6};
  Sweep sw;
  sw.name = "knob";
  sw.bases = {"b"};
  sw.settings = {{"ref", 3.0, {}}, {"near", 2.0, {}}, {"far", 1.0, {}}};
  sw.reference = "ref";
  sw.default_label = "near";
  p.sweeps = {sw};
  f.study.presets["p"] = p;
  const double qm[3] = {1.0, 1.002, 1.3}, wall[3] = {100.0, 10.0, 1.0};
  const auto scene = vem::protocol::parse_scene(nlohmann::json{{"structural", {{"count", 400}}}, {"voids", {{"count", 200}}}}, "synthetic").scene;
  for (std::size_t k = 0; k < 3; ++k) {
    SettingCases sc;
    sc.base = "b";
    sc.sweep = "knob";
    sc.setting_index = k;
    for (std::uint64_t seed : p.seeds) {
      vem::studies::Case c;
      c.scene = scene;
      c.seed = seed;
      c.label = sw.settings[k].label;
      sc.cases.push_back(c);
      vem::studies::CaseResult r;
      r.c = c;
      r.wall_time = wall[k];
      r.curve = synthetic_run(qm[k], 1000 * k + seed, 0.02);
      f.results.push_back(r);
    }
    f.settings.push_back(sc);
  }
  return f;
}

TEST(ErrorTable, RecoversKnownShiftsAndTheKnee) {
  const Fixture f = fixture();
  const auto bases = analyse(f.study, "p", f.settings, f.results, 200);
  ASSERT_EQ(bases.size(), 1u);
  const auto& b = bases[0];
  ASSERT_EQ(b.sweeps.size(), 1u);
  const auto& s = b.sweeps[0].settings;
  ASSERT_EQ(s.size(), 3u);
  for (const auto& x : s) ASSERT_TRUE(x.found) << x.label << ": " << x.message;
  // The reference recovers its known inflection; errors are the known shifts.
  EXPECT_NEAR(s[0].q[0].value, 1.0, 4 * s[0].q[0].u + 0.005);
  EXPECT_DOUBLE_EQ(s[0].error[0].value, 0.0);
  EXPECT_NEAR(s[2].error[0].value, 0.3, 4 * s[2].error[0].u + 0.005);
  // Phi_T,i = Phi_S (1 + n q_i^3): its error follows from q_i's.
  const double phi_s = 0.4, n = 0.5;
  EXPECT_NEAR(s[2].error[3].value, phi_s * n * (std::pow(s[2].q[0].value, 3) - std::pow(s[0].q[0].value, 3)), 1e-9);
  // The band is the seed-to-seed scatter at the default ("near").
  EXPECT_EQ(b.band_from, "knob / near");
  for (std::size_t k = 0; k < kQuantities; ++k) EXPECT_GT(b.band[k], 0.0);
  EXPECT_EQ(b.sweeps[0].knee, "near");
  EXPECT_TRUE(b.sweeps[0].default_inside_band);
  EXPECT_DOUBLE_EQ(s[1].wall_per_run, 10.0);
  EXPECT_DOUBLE_EQ(s[1].t0_per_cycle, 10.0);
}

TEST(ErrorTable, KneeIsTheCheapestInsideTheBand) {
  std::vector<SettingResult> s(3);
  const std::array<double, kQuantities> band = {0.1, 0.1, 0.1, 0.1};
  for (auto& x : s) x.found = true;
  s[0].label = "tight";
  s[0].wall_per_run = 50;
  s[1].label = "mid";
  s[1].wall_per_run = 5;
  s[2].label = "loose";
  s[2].wall_per_run = 1;
  for (std::size_t k = 0; k < kQuantities; ++k) {
    s[0].error[k] = {0.0, 0.0};
    s[1].error[k] = {0.05, 0.01};
    s[2].error[k] = {k == 3 ? 0.2 : 0.01, 0.01};  // one quantity outside is enough to fail
  }
  std::string why;
  EXPECT_EQ(find_knee(s, band, why), "mid");
  s[1].failures.push_back("a run stopped");
  EXPECT_EQ(find_knee(s, band, why), "tight");
  const std::array<double, kQuantities> nan_band = {NAN, NAN, NAN, NAN};
  EXPECT_EQ(find_knee(s, nan_band, why), "");
  EXPECT_NE(why.find("no setting"), std::string::npos);
}

TEST(ErrorTable, InterceptFitReturnsKnownLimits) {
  // Exact y = 2 + 3 t.
  const std::vector<double> t = {0.1, 0.01, 0.001, 0.0001};
  std::vector<double> y, u(4, 0.01);
  for (double x : t) y.push_back(2.0 + 3.0 * x);
  const Value a = fit_intercept(t, y, u);
  EXPECT_NEAR(a.value, 2.0, 1e-12);
  // The covariance of a weighted fit with equal weights: var(a) = u^2 sum t^2 / (n sum t^2 - (sum t)^2).
  double st = 0, stt = 0;
  for (double x : t) {
    st += x;
    stt += x * x;
  }
  EXPECT_NEAR(a.u, 0.01 * std::sqrt(stt / (4 * stt - st * st)), 1e-12);
  // Scatter beyond the stated uncertainties inflates u(a).
  y[1] += 0.5;
  EXPECT_GT(fit_intercept(t, y, u).u, 10 * a.u);
  // chi^2 per degree of freedom: 0 for exact data; large when the approach is not a + b t
  // (values still growing like log x, as a relaxation that has not converged).
  double chi = -1;
  fit_intercept(t, std::vector<double>{2.3, 2.03, 2.003, 2.0003}, u, &chi);
  EXPECT_LT(chi, 1e-6);
  std::vector<double> x = {300, 1000, 3000, 10000}, tx, ylog;
  for (double v : x) {
    tx.push_back(1.0 / v);
    ylog.push_back(0.5 + 0.012 * std::log(v));
  }
  fit_intercept(tx, ylog, std::vector<double>(4, 0.001), &chi);
  EXPECT_GT(chi, kMaxChi2Dof);
  // Too few points: nothing.
  EXPECT_FALSE(std::isfinite(fit_intercept({1.0}, {1.0}, {0.1}).value));
}

}  // namespace
}  // namespace vem::convergence

namespace vem::convergence {
namespace {

// A base whose reference has no inflection has no error to draw: no plot, no gnuplot failure.
TEST(ErrorReport, ABaseWithoutErrorsGetsNoPlot) {
  BaseResult b;
  b.base = "no_reference";
  SweepResult sw;
  sw.sweep = "increment";
  SettingResult ref, other;
  ref.label = "0.0025";
  ref.reference = true;  // found = false: its curves had no inflection
  other.label = "0.005";
  other.found = true;
  other.wall_per_run = 5.0;
  for (auto& e : other.error) e.value = std::nan("");  // no reference value to subtract
  sw.settings = {ref, other};
  b.sweeps = {sw};
  const std::string dir = ::testing::TempDir() + "/evr_no_errors";
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(write_plots(dir, {b}).empty());
  EXPECT_FALSE(std::filesystem::exists(dir + "/no_reference/plot.png"));
}

}  // namespace
}  // namespace vem::convergence
