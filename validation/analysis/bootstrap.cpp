#include "bootstrap.hpp"

#include <algorithm>
#include <cmath>

#include <gsl/gsl_cdf.h>

#include "gsl_guard.hpp"
#include "dem/rng.hpp"

namespace vem::analysis {

std::vector<Multiplicities> draw_resamples(std::size_t seeds, const BootstrapOptions& opt) {
  vem::dem::Random rng(opt.seed);
  std::vector<Multiplicities> out(opt.resamples, Multiplicities(seeds, 0));
  for (auto& m : out)
    for (std::size_t k = 0; k < seeds; ++k) ++m[rng.below(seeds)];
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return nan;
  std::sort(v.begin(), v.end());
  const double h = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

Estimate summarise(double value, const std::vector<double>& replicates, std::size_t seeds,
                   double level) {
  ensure_gsl_handler_off();
  Estimate e;
  e.value = value;
  std::vector<double> r;
  for (double x : replicates)
    if (std::isfinite(x)) r.push_back(x);
  if (seeds < 2 || r.size() < 2 || !std::isfinite(value)) return e;
  double mean = 0;
  for (double x : r) mean += x;
  mean /= static_cast<double>(r.size());
  double ss = 0;
  for (double x : r) ss += (x - mean) * (x - mean);
  e.boot_mean = mean;
  e.se = std::sqrt(ss / static_cast<double>(r.size() - 1));
  const double s = static_cast<double>(seeds);
  const double t = gsl_cdf_tdist_Pinv(0.5 * (1.0 + level), s - 1.0);
  const double half = t * std::sqrt(s / (s - 1.0)) * e.se;
  e.lo = value - half;
  e.hi = value + half;
  e.pct_lo = percentile(r, 0.5 * (1.0 - level));
  e.pct_hi = percentile(r, 0.5 * (1.0 + level));
  return e;
}

BootstrapRun run_bootstrap(
    std::size_t seeds, std::size_t n_stats, const BootstrapOptions& opt,
    const std::function<bool(const Multiplicities&, std::vector<double>&)>& stat) {
  BootstrapRun run;
  run.replicates.assign(n_stats, std::vector<double>(opt.resamples, nan));
  const auto draws = draw_resamples(seeds, opt);
  std::vector<double> out(n_stats);
  for (std::size_t b = 0; b < draws.size(); ++b) {
    std::fill(out.begin(), out.end(), nan);
    if (!stat(draws[b], out)) {
      ++run.failed;
      continue;
    }
    for (std::size_t k = 0; k < n_stats; ++k) run.replicates[k][b] = out[k];
  }
  return run;
}

}  // namespace vem::analysis
