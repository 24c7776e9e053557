#pragma once
// Bootstrap over seeds: a resample draws S whole curves with replacement from the S seeds
// (points of one run are correlated, so a run is the unit of resampling), the estimator is
// applied to the resample, and the spread of the replicates gives the uncertainty.
//
// Reported interval (see Estimate in curve.hpp): value -+ t_{S-1,(1+level)/2} sqrt(S/(S-1)) se.
// The factor sqrt(S/(S-1)) undoes the bootstrap's variance shrinkage ((S-1)/S for a mean) and the
// Student quantile accounts for estimating the variance from S seeds; for the mean of S values
// the interval is exactly Student's t interval. The plain percentile interval is kept beside it.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "curve.hpp"

namespace vem::analysis {

struct BootstrapOptions {
  std::size_t resamples = 1000;
  std::uint64_t seed = 0x5eed2009ULL;
  double level = 0.95;
};

// m[s] = how often seed s was drawn in one resample (sum m = S).
using Multiplicities = std::vector<int>;

// `resamples` draws of S seeds with replacement (deterministic for a given seed).
std::vector<Multiplicities> draw_resamples(std::size_t seeds, const BootstrapOptions& opt);

// Estimate from a point value and its replicates (non-finite replicates are ignored).
// With fewer than two seeds or two finite replicates only `value` is set.
Estimate summarise(double value, const std::vector<double>& replicates, std::size_t seeds,
                   double level);

// Percentile of a sample (linear interpolation between order statistics, Hyndman-Fan type 7).
double percentile(std::vector<double> v, double p);

struct BootstrapRun {
  std::vector<std::vector<double>> replicates;  // [statistic][resample]; NaN where it failed
  std::size_t failed = 0;                       // resamples on which `stat` returned false
};

// Applies `stat` to every resample. stat(m, out) fills out[0 .. n_stats) and returns false
// when the estimator fails on that resample.
BootstrapRun run_bootstrap(
    std::size_t seeds, std::size_t n_stats, const BootstrapOptions& opt,
    const std::function<bool(const Multiplicities&, std::vector<double>&)>& stat);

}  // namespace vem::analysis
