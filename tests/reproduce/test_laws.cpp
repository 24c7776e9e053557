// The law checks CI relies on must pass on curves that obey the laws and fail on deliberately
// wrong ones (e.g. q_i ~ n^(-1/2)).
#include <gtest/gtest.h>

#include <cmath>

#include "laws.hpp"
#include "report.hpp"

using namespace vem::reproduce;
using vem::analysis::Curve;

namespace {

// A VEM-like curve: flat stage I, logistic rise at q_i of height `rise` and width w, slow stage III.
Curve vem_like(double q_i, double w, double rise, double dq = 0.005, double q_max = 2.0) {
  Curve c;
  for (double q = 0.005; q <= q_max + 1e-12; q += dq) {
    c.q.push_back(q);
    c.cn.push_back(0.4 + 0.1 * q + rise / (1 + std::exp(-(q - q_i) / w)) + 1.5 * std::max(0.0, q - q_i - 3 * w));
  }
  return c;
}

double max_slope(const Curve& c) {
  double s = 0;
  for (std::size_t k = 1; k < c.q.size(); ++k) s = std::max(s, (c.cn[k] - c.cn[k - 1]) / (c.q[k] - c.q[k - 1]));
  return s;
}

bool all_pass(const std::vector<LawCheck>& laws) {
  for (const auto& l : laws)
    if (!l.pass) return false;
  return true;
}

}  // namespace

TEST(Laws, ThreeStagesHoldOnAVemLikeCurve) {
  const Curve c = vem_like(1.0, 0.03, 3.0);
  const auto laws = three_stage_laws({c, c}, 0.5, 1.0, max_slope(c));
  EXPECT_TRUE(all_pass(laws)) << laws[0].detail << " / " << laws[1].detail;
}

TEST(Laws, ThreeStagesFailWithoutAFlatStageOrASteepRise) {
  // A straight ramp: stage I as steep as the "transition".
  Curve ramp;
  for (double q = 0.005; q <= 2.0; q += 0.005) {
    ramp.q.push_back(q);
    ramp.cn.push_back(3.0 * q);
  }
  auto laws = three_stage_laws({ramp}, 0.5, 1.0, 3.0);
  EXPECT_FALSE(laws[0].pass);  // stage I not flat
  EXPECT_FALSE(laws[1].pass);  // rise 3 * 0.15 / 0.79 = 0.57 < 2
  // A rise too gentle: width 0.3 spreads 3 units of CN over ~1.5 in q.
  const Curve gentle = vem_like(1.0, 0.3, 3.0);
  laws = three_stage_laws({gentle}, 0.5, 1.0, max_slope(gentle));
  EXPECT_FALSE(laws[1].pass) << laws[1].detail;
}

TEST(Laws, EqSevenHoldsForQiProportionalToNToTheMinusOneThird) {
  const std::vector<double> n = {0.05, 0.125, 0.25, 0.5, 1.0, 2.0};
  std::vector<double> q, phi;
  const double jitter[] = {0.01, -0.008, 0.004, -0.006, 0.009, -0.003};  // seed-to-seed size
  for (std::size_t k = 0; k < n.size(); ++k) {
    q.push_back(0.82 * std::pow(n[k], -1.0 / 3.0) * (1 + jitter[k]));
    phi.push_back(0.4 * (1 + std::pow(q.back(), 3) * n[k]));
  }
  EXPECT_TRUE(all_pass(n_sweep_laws(n, q, phi)));
}

TEST(Laws, EqSevenFailsForQiProportionalToNToTheMinusOneHalf) {
  const std::vector<double> n = {0.05, 0.125, 0.25, 0.5, 1.0, 2.0};
  std::vector<double> q, phi;
  for (double x : n) {
    q.push_back(0.82 * std::pow(x, -0.5));
    phi.push_back(0.6);
  }
  const auto laws = n_sweep_laws(n, q, phi);
  EXPECT_FALSE(laws[0].pass) << laws[0].detail;
  EXPECT_TRUE(laws[1].pass);
}

TEST(Laws, PhiTiOutsideItsRangeFails) {
  const std::vector<double> n = {0.25, 0.5, 1.0};
  std::vector<double> q;
  for (double x : n) q.push_back(0.82 * std::pow(x, -1.0 / 3.0));
  EXPECT_FALSE(n_sweep_laws(n, q, {0.60, 0.62, 0.67})[1].pass);
  EXPECT_FALSE(n_sweep_laws(n, q, {0.54, 0.62, 0.63})[1].pass);
}

TEST(Drift, ValuesThatMovedBeyondTheirUncertaintyAreReported) {
  nlohmann::json ref = {{"comparisons", {{{"figure", "fig2"}, {"id", "q_i_n13"}, {"value", 0.80}, {"uncertainty", 0.01}}}}};
  nlohmann::json same = ref;
  EXPECT_TRUE(drift(ref, same, 3.0).empty());
  nlohmann::json near = ref;
  near["comparisons"][0]["value"] = 0.83;  // 2.1 combined sigma
  EXPECT_TRUE(drift(ref, near, 3.0).empty());
  nlohmann::json far = ref;
  far["comparisons"][0]["value"] = 0.86;  // 4.2 combined sigma
  EXPECT_EQ(drift(ref, far, 3.0).size(), 1u);
}
