#pragma once
// Monte Carlo of the inflection analysis on synthetic Richards-on-quadratic curves: bias, RMSE,
// mean bootstrap SE and coverage of the reported and percentile intervals of q_i, CN_i and the
// slope, plus the mean deviation of every other estimator. Used by the coverage tests and by the
// study tool behind docs/curve-analysis.md.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "inflection.hpp"
#include "synthetic.hpp"

namespace vem::analysis::testing {

struct CoverageCase {
  double step = 0.005, rho = 0.9, sigma = 0.1;  // sampling step, AR(1) noise
  double k = 9.0;                               // Richards rate (transition sharpness)
  int seeds = 5, realisations = 200;
  std::size_t resamples = 200;
  std::uint64_t seed = 12345;
  InflectionOptions options;
};

struct Stat {
  double bias = 0, rmse = 0, mean_se = 0, coverage = 0, pct_coverage = 0;
};

struct CoverageSummary {
  double q_i = 0, cn_i = 0, slope = 0;  // truth
  int found = 0, realisations = 0;
  Stat s[3];                            // q_i, CN_i, slope of the chosen estimator
  double other_bias[5][3] = {};         // pspline, pspline_cv, sigmoid, local_linear, difference
  int other_found[5] = {};
};

inline CoverageSummary run_coverage(const CoverageCase& c) {
  Richards t;
  t.k = c.k;
  CoverageSummary out;
  out.q_i = t.q_i();
  out.cn_i = t.f(out.q_i);
  out.slope = t.df(out.q_i);
  out.realisations = c.realisations;
  const double truth[3] = {out.q_i, out.cn_i, out.slope};
  const auto q = grid(0.005, c.step, 1.45);
  Normal normal(c.seed);
  InflectionOptions o = c.options;
  o.bootstrap.resamples = c.resamples;
  for (int r = 0; r < c.realisations; ++r) {
    std::vector<Curve> seeds;
    for (int s = 0; s < c.seeds; ++s)
      seeds.push_back(noisy_curve([&](double x) { return t.f(x); }, q, c.sigma, c.rho, normal));
    o.bootstrap.seed = c.seed + 1000 + static_cast<std::uint64_t>(r);
    const InflectionResult res = analyze_inflection(seeds, o);
    const PointEstimate* others[5] = {&res.pspline, &res.pspline_cv, &res.sigmoid,
                                      &res.local_linear, &res.difference};
    for (int j = 0; j < 5; ++j) {
      if (!others[j]->found) continue;
      ++out.other_found[j];
      out.other_bias[j][0] += others[j]->q_i - truth[0];
      out.other_bias[j][1] += others[j]->cn_i - truth[1];
      out.other_bias[j][2] += others[j]->slope - truth[2];
    }
    if (!res.found) continue;
    ++out.found;
    const Estimate* e[3] = {&res.q_i, &res.cn_i, &res.slope};
    for (int k = 0; k < 3; ++k) {
      const double d = e[k]->value - truth[k];
      out.s[k].bias += d;
      out.s[k].rmse += d * d;
      out.s[k].mean_se += e[k]->se;
      out.s[k].coverage += e[k]->covers(truth[k]);
      out.s[k].pct_coverage += e[k]->pct_lo <= truth[k] && truth[k] <= e[k]->pct_hi;
    }
  }
  const double n = out.found > 0 ? out.found : 1;
  for (auto& s : out.s) {
    s.bias /= n;
    s.rmse = std::sqrt(s.rmse / n);
    s.mean_se /= n;
    s.coverage /= n;
    s.pct_coverage /= n;
  }
  for (int j = 0; j < 5; ++j)
    for (int k = 0; k < 3; ++k)
      out.other_bias[j][k] /= out.other_found[j] > 0 ? out.other_found[j] : 1;
  return out;
}

inline std::string describe(const CoverageCase& c, const CoverageSummary& s) {
  char buf[2048];
  std::string out;
  std::snprintf(buf, sizeof buf,
                "step %.3f rho %.2f sigma %.2f k %.0f seeds %d resamples %zu: found %d/%d; "
                "truth q_i %.5f CN_i %.4f slope %.3f\n",
                c.step, c.rho, c.sigma, c.k, c.seeds, c.resamples, s.found, s.realisations, s.q_i,
                s.cn_i, s.slope);
  out += buf;
  const char* name[3] = {"q_i", "CN_i", "slope"};
  for (int k = 0; k < 3; ++k) {
    std::snprintf(buf, sizeof buf,
                  "  %-5s bias %+.5f  rmse %.5f  mean se %.5f  bias/se %+.2f  coverage %.3f  "
                  "(percentile %.3f)\n",
                  name[k], s.s[k].bias, s.s[k].rmse, s.s[k].mean_se, s.s[k].bias / s.s[k].mean_se,
                  s.s[k].coverage, s.s[k].pct_coverage);
    out += buf;
  }
  const char* other[5] = {"pspline", "pspline_cv", "sigmoid", "local_linear", "difference"};
  for (int j = 0; j < 5; ++j) {
    std::snprintf(buf, sizeof buf, "  other %-12s found %3d  bias q_i %+.5f  CN_i %+.4f  slope %+.3f\n",
                  other[j], s.other_found[j], s.other_bias[j][0], s.other_bias[j][1],
                  s.other_bias[j][2]);
    out += buf;
  }
  return out;
}

}  // namespace vem::analysis::testing
