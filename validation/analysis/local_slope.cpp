#include "local_slope.hpp"

#include <algorithm>
#include <cmath>

namespace vem::analysis {

SlopePoint max_local_slope(const WeightedCurve& c, double h) {
  SlopePoint best;
  const std::size_t n = c.q.size();
  if (n < 5 || !(h > 0)) {
    best.message = "local slope: too few points or no window";
    return best;
  }
  for (std::size_t k = 2; k + 2 < n; ++k) {
    std::size_t lo = k, hi = k;
    while (lo > 0 && c.q[k] - c.q[lo - 1] <= h) --lo;
    while (hi + 1 < n && c.q[hi + 1] - c.q[k] <= h) ++hi;
    lo = std::min(lo, k - 2);
    hi = std::max(hi, k + 2);
    double sw = 0, sq = 0, sy = 0;
    for (std::size_t j = lo; j <= hi; ++j) {
      sw += c.w[j];
      sq += c.w[j] * c.q[j];
      sy += c.w[j] * c.y[j];
    }
    const double mq = sq / sw, my = sy / sw;
    double sxx = 0, sxy = 0;
    for (std::size_t j = lo; j <= hi; ++j) {
      sxx += c.w[j] * (c.q[j] - mq) * (c.q[j] - mq);
      sxy += c.w[j] * (c.q[j] - mq) * (c.y[j] - my);
    }
    if (!(sxx > 0)) continue;
    const double s = sxy / sxx;
    if (!best.found || s > best.slope) {
      best.found = true;
      best.slope = s;
      best.q_i = c.q[k];
      best.cn_i = my + s * (c.q[k] - mq);
      best.half_points = std::min(k - lo, hi - k);
    }
  }
  if (!best.found) best.message = "local slope: no window could be fitted";
  return best;
}

SlopePoint max_difference_slope(const WeightedCurve& c) {
  SlopePoint best;
  for (std::size_t k = 0; k + 1 < c.q.size(); ++k) {
    const double s = (c.y[k + 1] - c.y[k]) / (c.q[k + 1] - c.q[k]);
    if (!best.found || s > best.slope) {
      best.found = true;
      best.slope = s;
      best.q_i = 0.5 * (c.q[k] + c.q[k + 1]);
      best.cn_i = 0.5 * (c.y[k] + c.y[k + 1]);
    }
  }
  if (!best.found) best.message = "difference slope: fewer than two points";
  return best;
}

}  // namespace vem::analysis
