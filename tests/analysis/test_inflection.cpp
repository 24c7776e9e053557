// The inflection of CN(q): the synthetic truth itself, recovery from noiseless curves, and clean
// refusals ("no inflection") on curves without a steep stage.
#include <gtest/gtest.h>

#include <cmath>

#include "inflection.hpp"
#include "synthetic.hpp"

namespace vem::analysis {
namespace {

using testing::Richards;

std::vector<Curve> make_seeds(const Richards& t, double step, double q_end, int count,
                              double sigma, double rho, std::uint64_t seed) {
  testing::Normal normal(seed);
  const auto q = testing::grid(0.005, step, q_end);
  std::vector<Curve> out;
  for (int s = 0; s < count; ++s)
    out.push_back(testing::noisy_curve([&](double x) { return t.f(x); }, q, sigma, rho, normal));
  return out;
}

InflectionOptions fast() {
  InflectionOptions o;
  o.bootstrap.resamples = 50;
  return o;
}

// The oracle: q_i by bisection of the analytic f'' agrees with a dense search for the largest
// f' (step 1e-6), and the analytic derivatives agree with finite differences.
TEST(SyntheticTruth, SteepestPointIsTheAnalyticInflection) {
  for (double k : {9.0, 20.0}) {
    Richards t;
    t.k = k;
    const double qi = t.q_i();
    double best = 0, arg = 0;
    for (double q = 0.8; q < 1.2; q += 1e-6)
      if (t.df(q) > best) {
        best = t.df(q);
        arg = q;
      }
    EXPECT_NEAR(qi, arg, 2e-6);
    EXPECT_NEAR(t.df(qi), best, 1e-9 * best);
    EXPECT_NEAR(t.d2f(qi), 0.0, 1e-8);
    EXPECT_GT(qi, t.qm);  // the quadratic baseline moves it above the Richards inflection
    const double h = 1e-5;
    EXPECT_NEAR((t.f(qi + h) - t.f(qi - h)) / (2 * h), t.df(qi), 1e-6);
    EXPECT_NEAR((t.df(qi + h) - t.df(qi - h)) / (2 * h), t.d2f(qi), 1e-4);
  }
}

TEST(Inflection, NoiselessCurveFineSampling) {
  const Richards t;
  const auto r = analyze_inflection(make_seeds(t, 0.005, 1.45, 5, 0.0, 0.0, 1), fast());
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_EQ(r.estimator, InflectionEstimator::pspline);
  EXPECT_NEAR(r.q_i.value, t.q_i(), 0.002);
  EXPECT_NEAR(r.cn_i.value, t.f(t.q_i()), 0.01);
  EXPECT_NEAR(r.slope.value / t.df(t.q_i()), 1.0, 0.01);
  EXPECT_EQ(r.smoothing_rule, "leave-one-seed-out cv");
  EXPECT_EQ(r.seeds, 5u);
  EXPECT_EQ(r.resamples, 50u);
  EXPECT_EQ(r.failed_resamples, 0u);
  // Identical seeds: every resample is the same curve.
  EXPECT_NEAR(r.q_i.se, 0.0, 1e-9);
  // The other estimators are reported; on noiseless data the model-free ones are close too,
  // the logistic model is off in q_i by its misfit of the asymmetric step.
  ASSERT_TRUE(r.sigmoid.found && r.local_linear.found && r.difference.found);
  EXPECT_NEAR(r.difference.slope / t.df(t.q_i()), 1.0, 0.01);
  EXPECT_NEAR(r.local_linear.q_i, t.q_i(), 0.01);
  EXPECT_GT(std::fabs(r.sigmoid.q_i - t.q_i()), 5 * std::fabs(r.q_i.value - t.q_i()));
  EXPECT_GT(r.width, 0.05);
  EXPECT_LT(r.window_lo, r.q_i.value);
  EXPECT_GT(r.window_hi, r.q_i.value);
}

TEST(Inflection, NoiselessCurveCoarseSampling) {
  const Richards t;
  const auto r = analyze_inflection(make_seeds(t, 0.05, 1.45, 5, 0.0, 0.0, 1), fast());
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_NEAR(r.q_i.value, t.q_i(), 0.01);
  EXPECT_NEAR(r.cn_i.value, t.f(t.q_i()), 0.1);
  EXPECT_NEAR(r.slope.value / t.df(t.q_i()), 1.0, 0.05);
}

// On noisy fine-sampled data the literal Delta CN / Delta q of the mean curve picks the largest
// noise increment: several times the smoothed slope (why the estimator must be fixed).
TEST(Inflection, EstimatorsDifferOnNoisyData) {
  const Richards t;
  const auto r = analyze_inflection(make_seeds(t, 0.005, 1.45, 5, 0.1, 0.9, 2), fast());
  ASSERT_TRUE(r.found) << r.message;
  ASSERT_TRUE(r.difference.found);
  EXPECT_GT(r.difference.slope, 1.3 * r.slope.value);
  EXPECT_TRUE(r.q_i.covers(t.q_i()));
  EXPECT_GT(r.q_i.se, 0.0);
  EXPECT_LE(r.q_i.lo, r.q_i.pct_lo);  // the reported interval is the wider one
  EXPECT_GE(r.q_i.hi, r.q_i.pct_hi);
}

TEST(Inflection, FlatCurveHasNoInflection) {
  testing::Normal normal(5);
  std::vector<Curve> seeds;
  for (int s = 0; s < 5; ++s)
    seeds.push_back(testing::noisy_curve([](double) { return 0.5; },
                                         testing::grid(0.005, 0.005, 1.45), 0.1, 0.9, normal));
  const auto r = analyze_inflection(seeds, fast());
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.message.find("no inflection"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isnan(r.q_i.value));
  EXPECT_TRUE(std::isnan(r.slope.value));
  EXPECT_EQ(r.resamples, 0u);
}

TEST(Inflection, StraightRampHasNoInflection) {
  testing::Normal normal(6);
  std::vector<Curve> seeds;
  for (int s = 0; s < 5; ++s)
    seeds.push_back(testing::noisy_curve([](double q) { return 0.5 + 4.0 * q; },
                                         testing::grid(0.005, 0.005, 1.45), 0.1, 0.9, normal));
  const auto r = analyze_inflection(seeds, fast());
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.message.find("no inflection"), std::string::npos) << r.message;
}

TEST(Inflection, CurveStoppedBeforeTheInflectionHasNone) {
  const Richards t;  // q_i = 1.003; the run stops in the rise at q = 0.9
  const auto r = analyze_inflection(make_seeds(t, 0.005, 0.9, 5, 0.1, 0.9, 7), fast());
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.message.find("no inflection"), std::string::npos) << r.message;
}

TEST(Inflection, SeedsOfDifferentLengths) {
  const Richards t;
  auto seeds = make_seeds(t, 0.005, 1.45, 5, 0.05, 0.8, 8);
  for (std::size_t s = 0; s < seeds.size(); ++s) {  // stopped at different cycles
    const std::size_t keep = seeds[s].q.size() - 10 * s;
    seeds[s].q.resize(keep);
    seeds[s].cn.resize(keep);
  }
  const auto r = analyze_inflection(seeds, fast());
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_NEAR(r.q_i.value, t.q_i(), 0.03);
}

TEST(Inflection, OneSeedGivesValuesWithoutIntervals) {
  const Richards t;
  const auto r = analyze_inflection(make_seeds(t, 0.005, 1.45, 1, 0.05, 0.8, 9), fast());
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_EQ(r.smoothing_rule, "gcv");
  EXPECT_NEAR(r.q_i.value, t.q_i(), 0.03);
  EXPECT_TRUE(std::isnan(r.q_i.se));
  EXPECT_EQ(r.resamples, 0u);
}

TEST(Inflection, DeterministicForAGivenSeed) {
  const Richards t;
  const auto seeds = make_seeds(t, 0.05, 1.45, 4, 0.1, 0.5, 10);
  auto o = fast();
  const auto a = analyze_inflection(seeds, o), b = analyze_inflection(seeds, o);
  EXPECT_EQ(a.q_i.se, b.q_i.se);
  EXPECT_EQ(a.slope.lo, b.slope.lo);
  o.bootstrap.seed += 1;
  const auto c = analyze_inflection(seeds, o);
  EXPECT_EQ(a.q_i.value, c.q_i.value);
  EXPECT_NE(a.q_i.se, c.q_i.se);
}

TEST(Inflection, OtherEstimatorsCanBeChosen) {
  const Richards t;
  const auto seeds = make_seeds(t, 0.005, 1.45, 5, 0.05, 0.8, 11);
  for (auto e : {InflectionEstimator::sigmoid, InflectionEstimator::local_linear}) {
    auto o = fast();
    o.estimator = e;
    const auto r = analyze_inflection(seeds, o);
    ASSERT_TRUE(r.found) << to_string(e) << ": " << r.message;
    EXPECT_EQ(r.estimator, e);
    const PointEstimate& p = e == InflectionEstimator::sigmoid ? r.sigmoid : r.local_linear;
    EXPECT_EQ(r.q_i.value, p.q_i);
    EXPECT_GT(r.slope.se, 0.0);
  }
}

TEST(Inflection, MalformedInputIsRefused) {
  EXPECT_THROW(analyze_inflection({}), AnalysisError);
  Curve c;
  c.q = {0.1, 0.2, 0.3};
  c.cn = {1.0, 2.0};
  EXPECT_THROW(analyze_inflection({c}), AnalysisError);
  c.cn = {1.0, 2.0, 3.0};
  c.q = {0.1, 0.3, 0.2};
  EXPECT_THROW(analyze_inflection({c}), AnalysisError);
  c.q = {0.1, 0.2, 0.3};
  EXPECT_THROW(analyze_inflection({c}), AnalysisError);  // too short for a smoother
}

}  // namespace
}  // namespace vem::analysis
