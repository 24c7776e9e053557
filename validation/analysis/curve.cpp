#include "curve.hpp"

#include <string>

namespace vem::analysis {

void validate(const Curve& c, const char* what) {
  if (c.q.size() != c.cn.size())
    throw AnalysisError(std::string(what) + ": q and cn differ in length");
  for (std::size_t i = 0; i < c.q.size(); ++i) {
    if (!std::isfinite(c.q[i]) || !std::isfinite(c.cn[i]))
      throw AnalysisError(std::string(what) + ": non-finite value at row " + std::to_string(i));
    if (i > 0 && !(c.q[i] > c.q[i - 1]))
      throw AnalysisError(std::string(what) + ": q not strictly increasing at row " +
                          std::to_string(i));
  }
}

void validate_xy(const std::vector<double>& x, const std::vector<double>& y, std::size_t min_n,
                 const char* what) {
  if (x.size() != y.size()) throw AnalysisError(std::string(what) + ": x and y differ in length");
  if (x.size() < min_n)
    throw AnalysisError(std::string(what) + ": needs at least " + std::to_string(min_n) +
                        " points, got " + std::to_string(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw AnalysisError(std::string(what) + ": non-finite value at point " + std::to_string(i));
}

}  // namespace vem::analysis
