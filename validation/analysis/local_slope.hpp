#pragma once
// Model-free slope estimators of the pooled mean curve, reported beside the chosen one.
//   max_local_slope:      largest slope of a weighted straight-line fit over q_c -+ h, centred on
//                         each grid point q_c (at least 2 grid points each side); q_i = q_c,
//                         CN_i = the local line's value at q_c.
//   max_difference_slope: largest (ybar_{g+1} - ybar_g) / (q_{g+1} - q_g) of adjacent grid points
//                         (the paper's Delta CN / Delta q taken literally); q_i, CN_i midpoints.
#include <cstddef>
#include <string>

#include "curve.hpp"
#include "pooled.hpp"

namespace vem::analysis {

struct SlopePoint {
  bool found = false;
  std::string message;
  double q_i = nan, cn_i = nan, slope = nan;
  std::size_t half_points = 0;  // half window actually used at q_i, in grid points
};

SlopePoint max_local_slope(const WeightedCurve& c, double half_width);
SlopePoint max_difference_slope(const WeightedCurve& c);

}  // namespace vem::analysis
