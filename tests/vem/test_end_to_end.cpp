// End to end: small VEM runs (N_S 400, n 0.5, Phi_S 0.4, the paper's stiffnesses and damping,
// 1000 t0 of relaxation per cycle, a tenth of the converged default), asserting the shape of
// Fig. 1 without tuning anything:
//   - Phi_T at the inflection within [0.55, 0.66];
//   - CN rises by at least 2 within a window of 0.15 in q n^(1/3);
//   - the stage-I slope is below a fifth of the maximum slope;
// and determinism: the same scene gives the same curve, on 1 or 2 threads.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "protocol.hpp"
#include "scene_json.hpp"

using namespace vem::protocol;

namespace {

Scene small_scene(std::uint64_t seed, double relaxation_t0 = 1000) {
  nlohmann::json j = {{"structural", {{"count", 400}, {"volume_fraction", 0.4}}},
                      {"voids", {{"count", 200}}},
                      {"expansion", {{"q_max", 1.6}, {"relaxation", {{"mode", "fixed"}, {"length", relaxation_t0}}}}},
                      {"record", {{"positions", false}, {"snapshots", {{"at_inflection", false}}}}},
                      {"seed", seed}};
  return parse_scene(j, "small.json").scene;
}

RunResult run_in(const Scene& s, const std::string& name) {
  RunOptions o;
  o.dir = ::testing::TempDir() + "/e2e_" + name;
  o.force = true;
  return run_scene(s, o);
}

// Largest rise of CN over any window of `width` in x.
double max_rise(const std::vector<double>& x, const std::vector<double>& y, double width) {
  double best = 0;
  for (std::size_t a = 0; a < x.size(); ++a)
    for (std::size_t b = a; b < x.size() && x[b] - x[a] <= width + 1e-12; ++b) best = std::max(best, y[b] - y[a]);
  return best;
}

}  // namespace

TEST(EndToEnd, CurveHasTheThreeStagesOfFig1) {
  // Phi_T,i and the rise are judged on the mean over the seeds (the curve's shape, not one
  // realisation of it). The error-against-run-time study measured Phi_T,i 0.592 +- 0.005 (three
  // seeds) at this length and n; with the adaptive rule (the former default) the mean sat at the
  // threshold, 0.549-0.561 depending on the particles' labelling.
  const double n = 0.5;
  double phi_sum = 0, rise_sum = 0;
  const std::uint64_t seeds[] = {1, 2, 3};
  for (std::uint64_t seed : seeds) {
    const auto res = run_in(small_scene(seed), "shape" + std::to_string(seed));
    ASSERT_TRUE(res.inflection.found);
    std::vector<double> x, cn;
    for (const auto& r : res.curve) {
      x.push_back(r.q * std::cbrt(n));
      cn.push_back(r.cn);
    }
    const double q_i = res.inflection.q_i;
    const double phi_t_i = 0.4 * (1 + q_i * q_i * q_i * n);
    phi_sum += phi_t_i;
    rise_sum += max_rise(x, cn, 0.15);
    RecordProperty("phi_t_i_seed" + std::to_string(seed), std::to_string(phi_t_i));
    RecordProperty("rise_seed" + std::to_string(seed), std::to_string(max_rise(x, cn, 0.15)));
    // Stage I: the first half of the way to the inflection, slope from a straight-line fit.
    double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
    for (const auto& r : res.curve)
      if (r.q <= q_i / 2) {
        sx += r.q; sy += r.cn; sxx += r.q * r.q; sxy += r.q * r.cn; m += 1;
      }
    ASSERT_GT(m, 10);
    const double slope_I = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    EXPECT_LT(std::abs(slope_I), res.inflection.slope / 5) << "seed " << seed;
    // Stage III: past the inflection, strain energy rises (the packing is compressed).
    EXPECT_GT(res.curve.back().strain_energy_dimless, 10 * res.curve[res.inflection.index].strain_energy_dimless + 1e-9);
    // Never a garbage curve.
    for (const auto& r : res.curve) {
      ASSERT_TRUE(std::isfinite(r.cn) && std::isfinite(r.strain_energy) && std::isfinite(r.kinetic_energy));
      ASSERT_GE(r.cn, 0.0);
      ASSERT_LE(r.cn, 12.5);
    }
  }
  const double phi_mean = phi_sum / 3, rise_mean = rise_sum / 3;
  EXPECT_GE(phi_mean, 0.55);
  EXPECT_LE(phi_mean, 0.66);
  EXPECT_GE(rise_mean, 2.0);
  std::printf("shape of Fig. 1 at N_S 400, n 0.5, seeds 1-3: mean Phi_T,i %.4f, mean rise %.3f\n", phi_mean, rise_mean);
}

TEST(EndToEnd, DeterministicAndIndependentOfThreadCount) {
  Scene s = small_scene(11, 100);
  s.expansion.q_max = 0.8;  // enough cycles for contacts and rebuilds, quick
  omp_set_num_threads(1);
  const auto a = run_in(s, "det1");
  omp_set_num_threads(2);
  const auto b = run_in(s, "det2");
  const auto c = run_in(s, "det3");
  ASSERT_EQ(a.curve.size(), b.curve.size());
  ASSERT_EQ(b.curve.size(), c.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) {
    auto strip = [](CycleRecord r) { r.wall_time = 0; return csv_row(r); };
    ASSERT_EQ(strip(a.curve[k]), strip(b.curve[k])) << "row " << k;
    ASSERT_EQ(strip(b.curve[k]), strip(c.curve[k])) << "row " << k;
  }
  // The same trajectory rebuilds its list on the same steps: the counts agree, and run.json
  // writes what the run returned (the list is built at least once, at most once a step).
  EXPECT_EQ(a.list_builds, b.list_builds);
  EXPECT_EQ(b.list_builds, c.list_builds);
  EXPECT_GT(a.list_builds, 0u);
  EXPECT_LE(a.list_builds, a.invocation_steps);
  EXPECT_EQ(a.invocation_steps, a.total_steps);  // not resumed
  std::ifstream in(::testing::TempDir() + "/e2e_det1/run.json");
  const nlohmann::json run = nlohmann::json::parse(in);
  EXPECT_EQ(run.at("list_builds").at("count").get<std::uint64_t>(), a.list_builds);
  EXPECT_EQ(run.at("list_builds").at("steps").get<std::uint64_t>(), a.invocation_steps);
}
