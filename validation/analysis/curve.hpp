#pragma once
// Plain input and output types of the curve-analysis library (no I/O here: a separate layer
// reads run folders and fills these).
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace vem::analysis {

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// One run (one seed): CN sampled at q = r_V / r_S, q strictly increasing. Seeds may have
// different lengths and grids.
struct Curve {
  std::vector<double> q;
  std::vector<double> cn;
};

// Bad input (sizes, order, non-finite values, too few points). Numerical failure of a fit is
// not an exception: results carry `ok`/`found` and a message.
struct AnalysisError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A scalar with its uncertainty from the bootstrap over seeds.
//   value          the estimator applied to all seeds
//   se             standard deviation of the bootstrap replicates
//   lo, hi         the reported interval: value -+ t_{S-1,(1+level)/2} sqrt(S/(S-1)) se,
//                  S the number of seeds (a small-sample correction of the bootstrap SE:
//                  for a mean it is exactly Student's interval; see docs/curve-analysis.md)
//   pct_lo, pct_hi plain percentile interval of the replicates at the same level (too short
//                  for a handful of seeds; reported for comparison)
//   boot_mean      mean of the replicates (boot_mean - value estimates the estimator's bias
//                  under resampling)
struct Estimate {
  double value = nan;
  double se = nan;
  double lo = nan, hi = nan;
  double pct_lo = nan, pct_hi = nan;
  double boot_mean = nan;
  bool covers(double x) const { return lo <= x && x <= hi; }
};

// Throws AnalysisError unless q is strictly increasing, all values finite and sizes match.
void validate(const Curve& c, const char* what);
void validate_xy(const std::vector<double>& x, const std::vector<double>& y, std::size_t min_n,
                 const char* what);

}  // namespace vem::analysis
