// The oracle of the chosen inflection estimator: 200 realisations of five seeds each, synthetic
// Richards-on-quadratic curves (a family the P-spline does not contain) with AR(1) noise of
// seed-to-seed size, at the two sampling steps of the issue. Asserted per quantity:
//   coverage of the reported 95 % interval >= 0.90
//   |bias| <= 0.5 x mean bootstrap se, and |bias| <= 0.01 (q_i), 0.1 (CN_i), 3 % (slope)
// The numbers are printed; docs/curve-analysis.md quotes them.
#include <gtest/gtest.h>

#include <cmath>

#include "coverage.hpp"

namespace vem::analysis {
namespace {

void check(const testing::CoverageCase& c) {
  const auto s = testing::run_coverage(c);
  std::printf("%s", testing::describe(c, s).c_str());
  ASSERT_GE(s.found, s.realisations - 2);
  const double abs_bound[3] = {0.01, 0.1, 0.03 * s.slope};
  const char* name[3] = {"q_i", "CN_i", "slope"};
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(s.s[k].coverage, 0.90) << name[k];
    EXPECT_LE(std::fabs(s.s[k].bias), 0.5 * s.s[k].mean_se) << name[k];
    EXPECT_LE(std::fabs(s.s[k].bias), abs_bound[k]) << name[k];
  }
}

TEST(InflectionCoverage, FineSamplingStrongCorrelation) {
  testing::CoverageCase c;
  c.step = 0.005;
  c.rho = 0.9;
  c.sigma = 0.1;
  check(c);
}

TEST(InflectionCoverage, CoarseSampling) {
  testing::CoverageCase c;
  c.step = 0.05;
  c.rho = 0.5;
  c.sigma = 0.1;
  c.seed = 777;
  check(c);
}

}  // namespace
}  // namespace vem::analysis
