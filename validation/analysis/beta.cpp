#include "beta.hpp"

#include <cmath>
#include <sstream>

#include "linear_lsq.hpp"
#include "nlls.hpp"
#include "phi_t.hpp"
#include "pooled.hpp"

namespace vem::analysis {

namespace {

struct PowerFit {
  bool ok = false;
  std::string message;
  double c = nan, beta = nan, c_se = nan, beta_se = nan, r2 = nan, r2_log = nan;
  std::size_t points = 0;
  double q_lo = nan, q_hi = nan;
};

// (C, beta) of y = C x^beta on the points of `mc` with q in [q0, q1] and x > 0.
PowerFit power_fit(const WeightedCurve& mc, double phi_s, double n, double cn_i, double phi_i,
                   double q0, double q1, const PowerFit* start) {
  PowerFit f;
  std::vector<double> x, y, w;
  for (std::size_t j = 0; j < mc.q.size(); ++j) {
    if (mc.q[j] < q0 || mc.q[j] > q1) continue;
    const double dx = phi_t(phi_s, mc.q[j], n) - phi_i;
    if (!(dx > 0)) continue;
    if (x.empty()) f.q_lo = mc.q[j];
    f.q_hi = mc.q[j];
    x.push_back(dx);
    y.push_back(mc.y[j] - cn_i);
    w.push_back(mc.w[j]);
  }
  f.points = x.size();
  if (x.size() < 4) {
    f.message = "beta: fewer than 4 points above the inflection in the fit range";
    return f;
  }
  double c0 = nan, b0 = nan;
  if (start && start->ok) {
    c0 = start->c;
    b0 = start->beta;
  } else {
    std::vector<double> X, ly, lw;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (y[i] > 0) {
        X.push_back(1.0);
        X.push_back(std::log(x[i]));
        ly.push_back(std::log(y[i]));
        lw.push_back(w[i]);
      }
    const LinearLsq l = linear_lsq(X, 2, ly, lw);
    if (!l.ok) {
      f.message = "beta: CN does not rise above CN_i in the fit range";
      return f;
    }
    c0 = std::exp(l.c[0]);
    b0 = l.c[1];
  }
  NllsProblem pr;
  pr.n = x.size();
  pr.p = 2;
  pr.residual = [&](const double* p, double* r) {
    for (std::size_t i = 0; i < x.size(); ++i)
      r[i] = std::sqrt(w[i]) * (p[0] * std::pow(x[i], p[1]) - y[i]);
  };
  pr.jacobian = [&](const double* p, double* J) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double g = std::pow(x[i], p[1]);
      J[2 * i] = std::sqrt(w[i]) * g;
      J[2 * i + 1] = std::sqrt(w[i]) * p[0] * g * std::log(x[i]);
    }
  };
  const NllsResult res = solve_nlls(pr, {c0, b0});
  if (!res.ok) {
    f.message = "beta: " + res.message;
    return f;
  }
  f.c = res.x[0];
  f.beta = res.x[1];
  f.c_se = res.se(0, pr.n);
  f.beta_se = res.se(1, pr.n);
  std::vector<double> yh, ly, lyh;
  for (std::size_t i = 0; i < x.size(); ++i) {
    yh.push_back(f.c * std::pow(x[i], f.beta));
    if (y[i] > 0 && yh.back() > 0) {
      ly.push_back(std::log(y[i]));
      lyh.push_back(std::log(yh.back()));
    }
  }
  f.r2 = r_squared(y, yh);
  if (ly.size() >= 3) f.r2_log = r_squared(ly, lyh);
  f.ok = true;
  return f;
}

}  // namespace

BetaResult fit_beta(const std::vector<Curve>& seeds, double phi_s, double n,
                    const InflectionPoint& ip, const BetaOptions& opt) {
  if (!std::isfinite(ip.q_i) || !std::isfinite(ip.cn_i) || !std::isfinite(ip.phi_t_i))
    throw AnalysisError("fit_beta: the inflection (q_i, CN_i, Phi_T,i) must be finite");
  if (!(phi_s > 0) || !(n > 0)) throw AnalysisError("fit_beta: Phi_S and n must be positive");
  const PooledGrid grid = make_grid(seeds);
  const double q0 = std::isfinite(opt.q_start) ? opt.q_start : ip.q_i;
  const double q1 = std::isfinite(opt.q_end) ? opt.q_end : grid.q.back();
  BetaResult r;
  std::ostringstream rule;
  rule << (std::isfinite(opt.q_start) ? "q >= " + std::to_string(opt.q_start)
                                      : std::string("every sample above q_i"))
       << (std::isfinite(opt.q_end) ? ", q <= " + std::to_string(opt.q_end)
                                    : std::string(", to the end of the curves"))
       << ", and Phi_T > Phi_T,i";
  r.range_rule = rule.str();
  const WeightedCurve mean = pool(seeds, grid, all_once(seeds.size()));
  const PowerFit f = power_fit(mean, phi_s, n, ip.cn_i, ip.phi_t_i, q0, q1, nullptr);
  if (!f.ok) {
    r.message = f.message;
    return r;
  }
  r.ok = true;
  r.prefactor = f.c;
  r.prefactor_se = f.c_se;
  r.beta_fit_se = f.beta_se;
  r.r2 = f.r2;
  r.r2_log = f.r2_log;
  r.points = f.points;
  r.q_start = f.q_lo;
  r.q_end = f.q_hi;
  r.phi_start = phi_t(phi_s, f.q_lo, n);
  r.phi_end = phi_t(phi_s, f.q_hi, n);
  const PowerFit lo = power_fit(mean, phi_s, n, ip.cn_i, ip.phi_t_i - ip.phi_t_i_err, q0, q1, &f);
  const PowerFit hi = power_fit(mean, phi_s, n, ip.cn_i, ip.phi_t_i + ip.phi_t_i_err, q0, q1, &f);
  r.beta_minus = lo.ok ? lo.beta : nan;
  r.beta_plus = hi.ok ? hi.beta : nan;
  std::vector<double> reps;
  if (seeds.size() >= 2 && opt.bootstrap.resamples > 0) {
    const BootstrapRun run = run_bootstrap(
        seeds.size(), 1, opt.bootstrap, [&](const Multiplicities& m, std::vector<double>& out) {
          const PowerFit b =
              power_fit(pool(seeds, grid, m), phi_s, n, ip.cn_i, ip.phi_t_i, q0, q1, &f);
          if (!b.ok) return false;
          out[0] = b.beta;
          return true;
        });
    reps = run.replicates[0];
    r.failed_resamples = run.failed;
  }
  r.beta = summarise(f.beta, reps, seeds.size(), opt.bootstrap.level);
  return r;
}

}  // namespace vem::analysis
