// The bootstrap over seeds: deterministic resamples, and intervals that are Student's for a mean.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "bootstrap.hpp"
#include "synthetic.hpp"

namespace vem::analysis {
namespace {

TEST(Bootstrap, ResamplesAreDeterministicAndWhole) {
  BootstrapOptions o;
  o.resamples = 50;
  o.seed = 7;
  const auto a = draw_resamples(5, o), b = draw_resamples(5, o);
  ASSERT_EQ(a.size(), 50u);
  EXPECT_EQ(a, b);
  o.seed = 8;
  EXPECT_NE(a, draw_resamples(5, o));
  for (const auto& m : a) EXPECT_EQ(std::accumulate(m.begin(), m.end(), 0), 5);
}

TEST(Bootstrap, XoshiroBelowIsUniform) {
  vem::dem::Random r(1);
  std::vector<int> count(5, 0);
  for (int i = 0; i < 50000; ++i) ++count[r.below(5)];
  for (int c : count) EXPECT_NEAR(c, 10000, 400);  // 4 sd
}

TEST(Bootstrap, PercentileInterpolates) {
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2, 4}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile({3, 1, 2, 4}, 1.0), 4.0);
}

TEST(Bootstrap, FewSeedsGiveNoInterval) {
  const Estimate e = summarise(1.0, {1.0, 1.0}, 1, 0.95);
  EXPECT_EQ(e.value, 1.0);
  EXPECT_TRUE(std::isnan(e.se));
  EXPECT_FALSE(e.covers(1.0));
}

// For the mean of S normal values the reported interval is Student's t interval: its coverage
// over 2000 samples of S = 5 is 0.95 within sampling error (sd 0.005), while the plain percentile
// interval is known to be too short (about 0.85 for S = 5).
TEST(Bootstrap, IntervalOfAMeanHasNominalCoverage) {
  testing::Normal normal(99);
  const std::size_t S = 5;
  int cover = 0, cover_pct = 0;
  const int R = 2000;
  BootstrapOptions o;
  o.resamples = 400;
  for (int r = 0; r < R; ++r) {
    std::vector<double> x(S);
    for (auto& v : x) v = normal();
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / S;
    o.seed = 1000 + static_cast<std::uint64_t>(r);
    const BootstrapRun run = run_bootstrap(S, 1, o, [&](const Multiplicities& m,
                                                        std::vector<double>& out) {
      double s = 0;
      for (std::size_t k = 0; k < S; ++k) s += m[k] * x[k];
      out[0] = s / S;
      return true;
    });
    const Estimate e = summarise(mean, run.replicates[0], S, 0.95);
    cover += e.covers(0.0);
    cover_pct += e.pct_lo <= 0.0 && 0.0 <= e.pct_hi;
  }
  std::printf("mean of 5 normals, 2000 samples: reported interval covers %.3f, percentile %.3f\n",
              static_cast<double>(cover) / R, static_cast<double>(cover_pct) / R);
  EXPECT_NEAR(static_cast<double>(cover) / R, 0.95, 0.02);
  EXPECT_LT(static_cast<double>(cover_pct) / R, 0.90);
}

TEST(Bootstrap, FailedResamplesAreCounted) {
  BootstrapOptions o;
  o.resamples = 100;
  const BootstrapRun run = run_bootstrap(3, 1, o, [](const Multiplicities& m, std::vector<double>& out) {
    if (m[0] == 0) return false;
    out[0] = m[0];
    return true;
  });
  EXPECT_GT(run.failed, 10u);  // P(m_0 = 0) = (2/3)^3 = 0.30
  EXPECT_LT(run.failed, 50u);
  std::size_t nan_count = 0;
  for (double v : run.replicates[0]) nan_count += std::isnan(v);
  EXPECT_EQ(nan_count, run.failed);
}

}  // namespace
}  // namespace vem::analysis
