#pragma once
// A quick estimate of CN(q)'s inflection for a run's summary line: the slope of a local linear
// least-squares fit over a window of +-h points, q_i where that slope is largest, CN_i the local
// fit's value there. The full analysis (smoother choice, bootstrap over seeds, the other
// estimators) belongs to the curve-analysis library; this one only summarises a single run.
#include <cstddef>
#include <vector>

namespace vem::protocol {

struct InflectionEstimate {
  bool found = false;
  double q_i = 0.0, cn_i = 0.0, slope = 0.0;  // slope dCN/dq at q_i
  std::size_t index = 0;                       // row of the curve closest to q_i
};

InflectionEstimate estimate_inflection(const std::vector<double>& q, const std::vector<double>& cn,
                                       std::size_t half_window = 5);

}  // namespace vem::protocol
