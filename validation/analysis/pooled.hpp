#pragma once
// Seeds on one grid. Least squares on all points of all seeds (each seed counted m_s times in a
// bootstrap resample) equals weighted least squares on the pooled mean curve
//   ybar_g = sum_s m_s y_{s,g} / w_g,   w_g = sum over seeds sampled at q_g of m_s,
// up to a constant in the residual sum; every estimator works on that weighted mean curve.
#include <cstddef>
#include <vector>

#include "bootstrap.hpp"
#include "curve.hpp"

namespace vem::analysis {

// Union of the seeds' q values; values closer than `tol` are one grid point.
struct PooledGrid {
  std::vector<double> q;
  std::vector<std::vector<std::size_t>> index;  // index[s][row] = grid point of seed s's row
};

struct WeightedCurve {
  std::vector<double> q, y, w;  // grid points with w > 0 only
};

// Validates every seed (throws AnalysisError) and builds the grid.
PooledGrid make_grid(const std::vector<Curve>& seeds, double tol = 1e-9);

// Mean curve of the seeds drawn with multiplicities m (m.size() == seeds.size()).
WeightedCurve pool(const std::vector<Curve>& seeds, const PooledGrid& grid,
                   const Multiplicities& m);

// All seeds once.
Multiplicities all_once(std::size_t seeds);

}  // namespace vem::analysis
