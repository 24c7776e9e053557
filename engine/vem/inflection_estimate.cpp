#include "inflection_estimate.hpp"

namespace vem::protocol {

InflectionEstimate estimate_inflection(const std::vector<double>& q, const std::vector<double>& cn,
                                       std::size_t h) {
  InflectionEstimate best;
  const std::size_t n = q.size();
  if (n < 2 * h + 1 || cn.size() != n) return best;
  for (std::size_t c = h; c + h < n; ++c) {
    double sq = 0, sc = 0;
    for (std::size_t k = c - h; k <= c + h; ++k) { sq += q[k]; sc += cn[k]; }
    const double m = static_cast<double>(2 * h + 1);
    const double mq = sq / m, mc = sc / m;
    double sxx = 0, sxy = 0;
    for (std::size_t k = c - h; k <= c + h; ++k) {
      sxx += (q[k] - mq) * (q[k] - mq);
      sxy += (q[k] - mq) * (cn[k] - mc);
    }
    if (sxx <= 0) continue;
    const double slope = sxy / sxx;
    if (!best.found || slope > best.slope) {
      best.found = true;
      best.slope = slope;
      best.q_i = q[c];
      best.cn_i = mc + slope * (q[c] - mq);
      best.index = c;
    }
  }
  return best;
}

}  // namespace vem::protocol
