// The paper's two-parameter fits: exact data give back the parameters with R^2 = 1, noisy data
// give calibrated standard errors and the R^2 of their scale.
#include <gtest/gtest.h>

#include <cmath>

#include "fits.hpp"
#include "synthetic.hpp"

namespace vem::analysis {
namespace {

std::vector<double> logspace(double lo, double hi, int n) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(std::pow(10.0, lo + (hi - lo) * i / (n - 1)));
  return x;
}

std::vector<double> linspace(double lo, double hi, int n) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(lo + (hi - lo) * i / (n - 1));
  return x;
}

template <class F>
std::vector<double> map_y(const std::vector<double>& x, F f) {
  std::vector<double> y;
  for (double v : x) y.push_back(f(v));
  return y;
}

TEST(Fits, ExactLinear) {  // Eq. 10 form: CN_i = 5.6 q_i^2 + K with x = q_i^2
  const auto x = linspace(0.3, 1.2, 12);
  const auto r = fit_linear(x, map_y(x, [](double v) { return 1.3 + 5.6 * v; }));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.a, 1.3, 1e-12);
  EXPECT_NEAR(r.b, 5.6, 1e-12);
  EXPECT_NEAR(r.r2, 1.0, 1e-12);
  EXPECT_LT(r.b_se, 1e-10);
  EXPECT_NEAR(r.eval(2.0), 12.5, 1e-10);
}

TEST(Fits, ExactPowerOnBothScales) {  // Eq. 3: dCN/dq|_i = 410.3 K_n^0.2
  const auto x = logspace(-8, -4, 9);
  const auto y = map_y(x, [](double v) { return 410.3 * std::pow(v, 0.2); });
  for (FitScale s : {FitScale::linear, FitScale::log}) {
    const auto r = fit_power(x, y, s);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_NEAR(r.a / 410.3, 1.0, 1e-8);
    EXPECT_NEAR(r.b, 0.2, 1e-9);
    EXPECT_NEAR(r.r2, 1.0, 1e-10);
    EXPECT_NEAR(r.r2_linear, 1.0, 1e-10);
    EXPECT_NEAR(r.r2_log, 1.0, 1e-10);
  }
}

TEST(Fits, ExactLogarithmic) {  // Eq. 2: q_i = 0.02 ln K_n + 1.16
  const auto x = logspace(-8, -4, 9);
  const auto r = fit_log(x, map_y(x, [](double v) { return 1.16 + 0.02 * std::log(v); }));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.a, 1.16, 1e-12);
  EXPECT_NEAR(r.b, 0.02, 1e-13);
  EXPECT_NEAR(r.r2, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(r.r2_log));
}

TEST(Fits, ExactExponentialOnBothScales) {  // Sect. 3.4: slope ~ exp(q_i)
  const auto x = linspace(0.8, 1.05, 8);
  const auto y = map_y(x, [](double v) { return 0.05 * std::exp(6.0 * v); });
  for (FitScale s : {FitScale::linear, FitScale::log}) {
    const auto r = fit_exponential(x, y, s);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_NEAR(r.a / 0.05, 1.0, 1e-8);
    EXPECT_NEAR(r.b, 6.0, 1e-8);
    EXPECT_NEAR(r.r2, 1.0, 1e-10);
  }
}

// Noisy power law with multiplicative noise: each scale's fit maximises R^2 on its own scale,
// and the parameters lie within their standard errors of the truth.
TEST(Fits, NoisyPowerScalesDiffer) {
  testing::Normal normal(3);
  const auto x = logspace(-8, -4, 15);
  std::vector<double> y;
  for (double v : x) y.push_back(410.3 * std::pow(v, 0.2) * std::exp(0.08 * normal()));
  const auto lin = fit_power(x, y, FitScale::linear);
  const auto log = fit_power(x, y, FitScale::log);
  ASSERT_TRUE(lin.ok && log.ok);
  EXPECT_EQ(lin.r2, lin.r2_linear);
  EXPECT_EQ(log.r2, log.r2_log);
  EXPECT_GE(lin.r2_linear, log.r2_linear - 1e-12);
  EXPECT_GE(log.r2_log, lin.r2_log - 1e-12);
  EXPECT_GT(log.r2_log, 0.8);
  EXPECT_LT(log.r2_log, 1.0);
  EXPECT_NEAR(log.b, 0.2, 4 * log.b_se);
  EXPECT_NEAR(lin.b, 0.2, 4 * lin.b_se);
}

// Standard errors are calibrated: over 1000 noisy lines and power laws the truth lies within
// t_{n-2, 0.975} SE in 95 % of the fits (binomial sd 0.7 %).
TEST(Fits, StandardErrorsCover) {
  testing::Normal normal(11);
  const auto x = linspace(1.0, 3.0, 20);
  const double t = 2.101;  // t_{18, 0.975}
  int cover_lin = 0, cover_pow = 0;
  const int R = 1000;
  for (int r = 0; r < R; ++r) {
    std::vector<double> yl, yp;
    for (double v : x) {
      yl.push_back(1.0 + 2.0 * v + 0.3 * normal());
      yp.push_back(2.0 * std::pow(v, 1.5) + 0.1 * normal());
    }
    const auto fl = fit_linear(x, yl);
    const auto fp = fit_power(x, yp);
    cover_lin += std::fabs(fl.b - 2.0) <= t * fl.b_se;
    cover_pow += std::fabs(fp.b - 1.5) <= t * fp.b_se;
  }
  EXPECT_NEAR(cover_lin / double(R), 0.95, 0.025);
  EXPECT_NEAR(cover_pow / double(R), 0.95, 0.025);
}

TEST(Fits, NoisyLinearR2MatchesSignalToNoise) {
  testing::Normal normal(5);
  const auto x = linspace(0.0, 1.0, 400);
  std::vector<double> y;
  for (double v : x) y.push_back(3.0 * v + 0.3 * normal());
  const auto r = fit_linear(x, y);
  // Expected R^2 = var(3x) / (var(3x) + 0.09) = 0.75 / 0.84.
  EXPECT_NEAR(r.r2, 0.75 / 0.84, 0.03);
}

TEST(Fits, SigmaWeightsDiscountAnOutlier) {
  auto x = linspace(1.0, 2.0, 10);
  auto y = map_y(x, [](double v) { return 1.0 + v; });
  std::vector<double> sigma(10, 0.01);
  y[4] += 5.0;
  sigma[4] = 1e4;
  const auto r = fit_linear(x, y, sigma);
  EXPECT_NEAR(r.b, 1.0, 1e-6);
  EXPECT_LT(r.r2, 0.5);  // R^2 stays the plain one: the outlier counts there
}

TEST(Fits, BadInputIsRefused) {
  const std::vector<double> x{0.0, 1.0, 2.0, 3.0}, y{1.0, 2.0, 3.0, 4.0};
  EXPECT_THROW(fit_log(x, y), AnalysisError);
  EXPECT_THROW(fit_power(x, y), AnalysisError);
  EXPECT_THROW(fit_linear({1.0, 2.0}, {1.0, 2.0}), AnalysisError);
  EXPECT_THROW(fit_linear({1.0, 2.0, 3.0}, {1.0, 2.0}), AnalysisError);
  EXPECT_THROW(fit_exponential({1.0, 2.0, 3.0}, {1.0, -2.0, 3.0}, FitScale::log), AnalysisError);
  EXPECT_THROW(fit_linear({1.0, 2.0, NAN}, {1.0, 2.0, 3.0}), AnalysisError);
  const auto r = fit_linear({1.0, 1.0, 1.0}, {1.0, 2.0, 3.0});
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace vem::analysis
