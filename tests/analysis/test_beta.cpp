// Eq. 1 and Eq. 13: Phi_T and the exponent beta above the inflection, from synthetic curves that
// follow CN - CN_i = C (Phi_T - Phi_T,i)^beta exactly above q_i.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "beta.hpp"
#include "phi_t.hpp"
#include "synthetic.hpp"

namespace vem::analysis {
namespace {

constexpr double kPhiS = 0.4, kN = 0.5, kQi = 1.03, kCNi = 3.0, kBeta = 0.37, kC = 9.0;

double phi_i() { return phi_t(kPhiS, kQi, kN); }

// Below q_i a steep approach (not used by the fit), above it Eq. 13 exactly.
double truth(double q) {
  const double x = phi_t(kPhiS, q, kN) - phi_i();
  return x > 0 ? kCNi + kC * std::pow(x, kBeta) : kCNi - 10.0 * (kQi - q);
}

std::vector<Curve> seeds(int count, double sigma, double rho, std::uint64_t seed) {
  testing::Normal normal(seed);
  const auto q = testing::grid(0.005, 0.005, 1.5);
  std::vector<Curve> out;
  for (int s = 0; s < count; ++s) out.push_back(testing::noisy_curve(truth, q, sigma, rho, normal));
  return out;
}

TEST(PhiT, Equation1) {
  EXPECT_DOUBLE_EQ(phi_t(0.4, 0.0, 0.5), 0.4);
  EXPECT_NEAR(phi_t(0.4, 0.82 / std::cbrt(0.5), 0.5), 0.4 * (1 + 0.82 * 0.82 * 0.82), 1e-12);
  Estimate q;
  q.value = 1.0;
  q.se = 0.01;
  q.lo = 0.98;
  q.hi = 1.02;
  q.pct_lo = 0.985;
  q.pct_hi = 1.015;
  const Estimate p = phi_t(0.4, q, 0.5);
  EXPECT_DOUBLE_EQ(p.value, 0.6);
  EXPECT_NEAR(p.se, 3 * 0.4 * 0.5 * 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(p.lo, phi_t(0.4, 0.98, 0.5));
  EXPECT_DOUBLE_EQ(p.hi, phi_t(0.4, 1.02, 0.5));
}

TEST(Beta, ExactPowerLawIsRecovered) {
  const InflectionPoint ip{kQi, kCNi, phi_i(), 0.005};
  BetaOptions o;
  o.bootstrap.resamples = 50;
  const BetaResult b = fit_beta(seeds(3, 0.0, 0.0, 1), kPhiS, kN, ip, o);
  ASSERT_TRUE(b.ok) << b.message;
  EXPECT_NEAR(b.beta.value, kBeta, 1e-8);
  EXPECT_NEAR(b.prefactor, kC, 1e-6);
  EXPECT_NEAR(b.r2, 1.0, 1e-12);
  EXPECT_GT(b.q_start, kQi);
  EXPECT_LT(b.q_start, kQi + 0.0051);
  EXPECT_NEAR(b.q_end, 1.5, 1e-9);
  EXPECT_NEAR(b.phi_start, phi_t(kPhiS, b.q_start, kN), 1e-15);
  EXPECT_FALSE(b.range_rule.empty());
  // Moving Phi_T,i by its uncertainty changes beta (it is not a free parameter of the fit):
  // with a lower Phi_T,i the data, CN_i + C (x' - d)^beta in the longer distance x' = x + d,
  // fall to CN_i before x' = 0 and look steeper in log-log (larger beta); a higher one, flatter.
  EXPECT_GT(b.beta_minus, kBeta + 0.005);
  EXPECT_LT(b.beta_plus, kBeta - 0.005);
}

// Noise of seed-to-seed size (sigma 0.1, AR(1) rho 0.9, five seeds): beta within 0.02 of 0.37
// (bias), its bootstrap interval covering 0.37 in >= 90 % of 100 realisations, R^2 high.
TEST(Beta, NoisyPowerLawIntervalCovers) {
  const InflectionPoint ip{kQi, kCNi, phi_i(), 0.0};
  BetaOptions o;
  o.bootstrap.resamples = 200;
  int cover = 0;
  double bias = 0;
  const int R = 100;
  for (int r = 0; r < R; ++r) {
    o.bootstrap.seed = 500 + static_cast<std::uint64_t>(r);
    const BetaResult b = fit_beta(seeds(5, 0.1, 0.9, 900 + r), kPhiS, kN, ip, o);
    ASSERT_TRUE(b.ok) << b.message;
    cover += b.beta.covers(kBeta);
    bias += (b.beta.value - kBeta) / R;
    EXPECT_GT(b.r2, 0.95);
  }
  std::printf("beta 0.37, 5 seeds, sigma 0.1, rho 0.9, step 0.005: bias %+.4f, coverage %d/%d\n",
              bias, cover, R);
  EXPECT_GE(cover, 90);
  EXPECT_LT(std::fabs(bias), 0.02);
}

TEST(Beta, StatedRangeIsUsed) {
  const InflectionPoint ip{kQi, kCNi, phi_i(), 0.0};
  BetaOptions o;
  o.q_start = 1.1;
  o.q_end = 1.4;
  o.bootstrap.resamples = 0;
  const BetaResult b = fit_beta(seeds(2, 0.0, 0.0, 2), kPhiS, kN, ip, o);
  ASSERT_TRUE(b.ok);
  EXPECT_GE(b.q_start, 1.1 - 1e-12);
  EXPECT_LE(b.q_end, 1.4 + 1e-12);
  EXPECT_NEAR(b.beta.value, kBeta, 1e-8);
  EXPECT_TRUE(std::isnan(b.beta.se));
}

TEST(Beta, NothingAboveTheInflectionFails) {
  const InflectionPoint ip{1.6, kCNi, phi_t(kPhiS, 1.6, kN), 0.0};
  const BetaResult b = fit_beta(seeds(2, 0.0, 0.0, 3), kPhiS, kN, ip);
  EXPECT_FALSE(b.ok);
  EXPECT_NE(b.message.find("fewer than 4 points"), std::string::npos);
  EXPECT_THROW(fit_beta(seeds(2, 0.0, 0.0, 3), kPhiS, kN, InflectionPoint{}), AnalysisError);
}

}  // namespace
}  // namespace vem::analysis
