#pragma once
// Numbers in reports: printf's %g at a given number of significant digits, "-" for NaN and Inf.
#include <cmath>
#include <cstdio>
#include <string>

namespace vem::studies {

inline std::string format_g(double x, int digits = 4) {
  if (!std::isfinite(x)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

}  // namespace vem::studies
