#include "pooled.hpp"

#include <algorithm>
#include <string>

namespace vem::analysis {

PooledGrid make_grid(const std::vector<Curve>& seeds, double tol) {
  if (seeds.empty()) throw AnalysisError("no curves given");
  std::vector<double> all;
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    validate(seeds[s], ("curve " + std::to_string(s)).c_str());
    all.insert(all.end(), seeds[s].q.begin(), seeds[s].q.end());
  }
  std::sort(all.begin(), all.end());
  PooledGrid g;
  for (double x : all)
    if (g.q.empty() || x - g.q.back() > tol) g.q.push_back(x);
  g.index.resize(seeds.size());
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    g.index[s].reserve(seeds[s].q.size());
    for (double x : seeds[s].q) {
      auto it = std::lower_bound(g.q.begin(), g.q.end(), x - tol);
      g.index[s].push_back(static_cast<std::size_t>(it - g.q.begin()));
    }
  }
  return g;
}

WeightedCurve pool(const std::vector<Curve>& seeds, const PooledGrid& grid,
                   const Multiplicities& m) {
  const std::size_t n = grid.q.size();
  std::vector<double> sum(n, 0.0), w(n, 0.0);
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    if (m[s] == 0) continue;
    const double ms = m[s];
    for (std::size_t r = 0; r < seeds[s].cn.size(); ++r) {
      sum[grid.index[s][r]] += ms * seeds[s].cn[r];
      w[grid.index[s][r]] += ms;
    }
  }
  WeightedCurve out;
  for (std::size_t g = 0; g < n; ++g) {
    if (w[g] <= 0) continue;
    out.q.push_back(grid.q[g]);
    out.y.push_back(sum[g] / w[g]);
    out.w.push_back(w[g]);
  }
  return out;
}

Multiplicities all_once(std::size_t seeds) { return Multiplicities(seeds, 1); }

}  // namespace vem::analysis
