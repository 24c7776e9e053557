// Two regimes and their crossover (the paper's K_n^c, Figs. 7 and 8): exact data give back the
// crossover and both regimes; noisy data give a profile interval that covers the true crossover.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "segmented_fit.hpp"
#include "synthetic.hpp"

namespace vem::analysis {
namespace {

std::vector<double> logspace(double lo, double hi, int n) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(std::pow(10.0, lo + (hi - lo) * i / (n - 1)));
  return x;
}

// Eq. 2 below K_c, a plateau above (continuous at K_c), on Fig. 7's K_n range.
double fig7(double k, double kc) { return 1.16 + 0.02 * std::log(std::min(k, kc)); }
double fig8(double k, double kc) { return 410.3 * std::pow(std::min(k, kc), 0.2); }

TEST(SegmentedFit, ExactLogLinearWithPlateau) {
  const double kc = 5.4e-4;
  const auto x = logspace(-8, 1, 19);
  std::vector<double> y;
  for (double k : x) y.push_back(fig7(k, kc));
  const SegmentedFit f = fit_two_regime(x, y);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.crossover / kc, 1.0, 1e-6);
  EXPECT_EQ(f.lower_model, FitModel::logarithmic);
  EXPECT_NEAR(f.lower_a, 1.16, 1e-9);
  EXPECT_NEAR(f.lower_b, 0.02, 1e-10);
  EXPECT_NEAR(f.plateau, fig7(1.0, kc), 1e-10);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_NEAR(f.eval(1e-6), fig7(1e-6, kc), 1e-10);
  EXPECT_LE(f.crossover_lo, kc * (1 + 1e-6));
  EXPECT_GE(f.crossover_hi, kc * (1 - 1e-6));
}

TEST(SegmentedFit, ExactPowerLawWithPlateauOnLogLog) {
  const double kc = 3.5e-4;
  const auto x = logspace(-8, 1, 19);
  std::vector<double> y;
  for (double k : x) y.push_back(fig8(k, kc));
  SegmentedOptions o;
  o.y_axis = Axis::log;
  const SegmentedFit f = fit_two_regime(x, y, o);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_EQ(f.lower_model, FitModel::power);
  EXPECT_NEAR(f.crossover / kc, 1.0, 1e-6);
  EXPECT_NEAR(f.lower_a / 410.3, 1.0, 1e-8);
  EXPECT_NEAR(f.lower_b, 0.2, 1e-9);
  EXPECT_NEAR(f.plateau, fig8(kc, kc), 1e-8);
}

TEST(SegmentedFit, TwoLinesContinuous) {
  std::vector<double> x, y;
  for (int i = 0; i <= 20; ++i) {
    x.push_back(i * 0.1);
    y.push_back(x.back() < 1.23 ? 2.0 * (x.back() - 1.23) : 0.5 * (x.back() - 1.23));
  }
  SegmentedOptions o;
  o.x_axis = Axis::linear;
  o.upper = UpperRegime::line;
  const SegmentedFit f = fit_two_regime(x, y, o);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.crossover, 1.23, 1e-8);
  EXPECT_NEAR(f.b1, 2.0, 1e-9);
  EXPECT_NEAR(f.b2, 0.5, 1e-9);
  EXPECT_EQ(f.parameters, 4u);
}

// Noise of 0.004 in q_i (a few per mille, as Fig. 7's scatter): over 200 realisations the 95 %
// profile interval covers K_c in at least 90 % of them, and the log10 crossover is unbiased
// within 0.05 decades.
TEST(SegmentedFit, ProfileIntervalCoversTheCrossover) {
  const double kc = 5.4e-4;
  const auto x = logspace(-8, 1, 19);
  testing::Normal normal(17);
  int cover = 0, bounded = 0;
  double bias = 0;
  const int R = 200;
  for (int r = 0; r < R; ++r) {
    std::vector<double> y;
    for (double k : x) y.push_back(fig7(k, kc) + 0.004 * normal());
    const SegmentedFit f = fit_two_regime(x, y);
    ASSERT_TRUE(f.ok) << f.message;
    cover += f.crossover_lo <= kc && kc <= f.crossover_hi;
    bounded += f.lo_bounded && f.hi_bounded;
    bias += std::log10(f.crossover / kc) / R;
  }
  std::printf("K_n^c 5.4e-4, sd 0.004: log10 bias %+.4f, coverage %d/%d, bounded %d/%d\n", bias,
              cover, R, bounded, R);
  EXPECT_GE(cover, 180) << "coverage " << cover / double(R);
  EXPECT_GT(bounded, 190);
  EXPECT_LT(std::fabs(bias), 0.05);
}

TEST(SegmentedFit, NoKinkGivesAnUnboundedInterval) {
  const auto x = logspace(-8, 1, 19);
  testing::Normal normal(23);
  std::vector<double> y;
  for (double k : x) y.push_back(1.16 + 0.02 * std::log(k) + 0.004 * normal());
  const SegmentedFit f = fit_two_regime(x, y);
  ASSERT_TRUE(f.ok);
  EXPECT_FALSE(f.hi_bounded);  // a plateau beyond the data is as good as any
}

TEST(SegmentedFit, PaperSeparateFitsMeetAtTheCrossover) {
  const double kc = 5.4e-4;
  const auto x = logspace(-8, 1, 19);
  std::vector<double> y;
  for (double k : x) y.push_back(fig7(k, kc));
  // Split between the last point below K_c (10^-3.5) and the first above it (10^-3).
  const SeparateFits s = crossover_of_separate_fits(x, y, 4e-4);
  ASSERT_TRUE(s.lower.ok);
  EXPECT_NEAR(s.crossover / kc, 1.0, 1e-8);
  EXPECT_NEAR(s.plateau, fig7(1.0, kc), 1e-12);
}

// Fig. 7's ci sweep: two k_nS at K_n 1e-4, the only K_n in the lower regime, and a plateau from
// 1e-3 up. Two points at one x fix a level, not a slope: the scan must not put the crossover
// just past them (a slope from a vanishing lever arm: a = -2.3, b = -20 in the report of
// 81056fe), and without a second distinct x below the plateau there is no lower regime at all.
TEST(SegmentedFit, RepeatedXDoesNotMakeASlopedRegime) {
  const std::vector<double> x = {1e-4, 1e-4, 1e-3, 1e-2, 0.1, 0.1, 1.0};
  const std::vector<double> y = {1.0028, 1.0418, 0.9025, 0.9462, 0.9984, 0.9859, 1.0113};
  const SegmentedFit one_x = fit_two_regime(x, y);
  if (one_x.ok) {
    EXPECT_GE(one_x.crossover, 1e-3 * (1 - 1e-9)) << "lower regime on one distinct x";
  }
  // With the plateau's points moved up one decade the lower regime has one distinct x: refused.
  const std::vector<double> x2 = {1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1.0};
  const SegmentedFit refused = fit_two_regime(x2, {1.0, 1.01, 1.02, 0.99, 1.0, 1.03});
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.message.find("distinct"), std::string::npos) << refused.message;
  // Exact data with each x given twice: the same answer as once.
  const double kc = 5.4e-4;
  std::vector<double> xx, yy;
  for (double k : logspace(-8, 1, 19))
    for (int rep = 0; rep < 2; ++rep) {
      xx.push_back(k);
      yy.push_back(fig7(k, kc));
    }
  const SegmentedFit twice = fit_two_regime(xx, yy);
  ASSERT_TRUE(twice.ok) << twice.message;
  EXPECT_NEAR(twice.crossover / kc, 1.0, 1e-6);
  EXPECT_NEAR(twice.lower_b, 0.02, 1e-10);
}

TEST(SegmentedFit, BadInputIsRefused) {
  EXPECT_THROW(fit_two_regime({1, 2, 3}, {1, 2, 3}), AnalysisError);
  EXPECT_THROW(fit_two_regime({-1, 1, 2, 3, 4}, {1, 2, 3, 4, 5}), AnalysisError);  // log x
}

}  // namespace
}  // namespace vem::analysis
