#include "laws.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vem::reproduce {

namespace {
std::string g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}
}  // namespace

std::vector<LawCheck> three_stage_laws(const std::vector<vem::analysis::Curve>& seeds, double n, double q_i,
                                       double max_slope) {
  std::vector<LawCheck> out;
  double worst_I = 0, rise_sum = 0;
  bool rises_after = true;
  for (const auto& c : seeds) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
    for (std::size_t k = 0; k < c.q.size(); ++k)
      if (c.q[k] <= q_i / 2) {
        sx += c.q[k]; sy += c.cn[k]; sxx += c.q[k] * c.q[k]; sxy += c.q[k] * c.cn[k]; m += 1;
      }
    const double slope_I = m >= 3 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
    worst_I = std::max(worst_I, std::isfinite(slope_I) ? std::abs(slope_I) : INFINITY);
    const double scale = std::cbrt(n);
    double best = 0;
    for (std::size_t a = 0; a < c.q.size(); ++a)
      for (std::size_t b = a; b < c.q.size() && (c.q[b] - c.q[a]) * scale <= kRiseWindow + 1e-12; ++b)
        best = std::max(best, c.cn[b] - c.cn[a]);
    rise_sum += best;
    // CN at the inflection: the sample nearest q_i.
    std::size_t at = 0;
    for (std::size_t k = 0; k < c.q.size(); ++k)
      if (std::abs(c.q[k] - q_i) < std::abs(c.q[at] - q_i)) at = k;
    rises_after = rises_after && !c.cn.empty() && c.cn.back() > c.cn[at];
  }
  const double rise = seeds.empty() ? 0 : rise_sum / static_cast<double>(seeds.size());
  out.push_back({"stage I flat: |slope over q <= q_i/2| < max slope / 5", worst_I < kStageISlopeFraction * max_slope,
                 "largest stage-I slope " + g(worst_I) + ", max slope " + g(max_slope)});
  out.push_back({"stage II steep: CN rises >= 2 within 0.15 in q n^(1/3)", rise >= kMinRise,
                 "mean over seeds of the largest rise: " + g(rise)});
  out.push_back({"stage III: CN keeps rising past the inflection", rises_after, rises_after ? "every seed" : "not every seed"});
  return out;
}

std::vector<LawCheck> n_sweep_laws(const std::vector<double>& n, const std::vector<double>& q_i,
                                   const std::vector<double>& phi_t_i) {
  std::vector<LawCheck> out;
  if (n.size() >= 3) {
    const auto fit = vem::analysis::fit_power(n, q_i);
    const double bound = kExponentSigma * fit.b_se + kExponentFloor;
    out.push_back({"Eq. 7: q_i ~ n^(-1/3)", fit.ok && std::abs(fit.b + 1.0 / 3.0) <= bound,
                   "fitted exponent " + g(fit.b) + " +- " + g(fit.b_se) + ", allowed -1/3 +- " + g(bound)});
  } else {
    out.push_back({"Eq. 7: q_i ~ n^(-1/3)", false, "fewer than 3 values of n"});
  }
  double lo = INFINITY, hi = -INFINITY;
  for (double p : phi_t_i) {
    lo = std::min(lo, p);
    hi = std::max(hi, p);
  }
  out.push_back({"Phi_T,i within [0.55, 0.66] for every n", !phi_t_i.empty() && lo >= kPhiTiLow && hi <= kPhiTiHigh,
                 "range " + g(lo) + " - " + g(hi)});
  return out;
}

}  // namespace vem::reproduce
