#include "segmented_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <gsl/gsl_cdf.h>

#include "gsl_guard.hpp"
#include "linear_lsq.hpp"

namespace vem::analysis {

namespace {

double to_axis(Axis a, double v) { return a == Axis::log ? std::log(v) : v; }
double from_axis(Axis a, double v) { return a == Axis::log ? std::exp(v) : v; }

FitModel model_of(const SegmentedOptions& o) {
  if (o.x_axis == Axis::log) return o.y_axis == Axis::log ? FitModel::power : FitModel::logarithmic;
  return o.y_axis == Axis::log ? FitModel::exponential : FitModel::linear;
}

struct Profile {
  const std::vector<double>& u;
  const std::vector<double>& v;
  bool line_above;
  std::size_t p() const { return line_above ? 3 : 2; }
  LinearLsq at(double uc) const {
    std::vector<double> X;
    for (double x : u) {
      X.push_back(1.0);
      X.push_back(std::min(x - uc, 0.0));
      if (line_above) X.push_back(std::max(x - uc, 0.0));
    }
    return linear_lsq(X, p(), v);
  }
  double rss(double uc) const {
    const LinearLsq l = at(uc);
    return l.ok ? l.rss : std::numeric_limits<double>::infinity();
  }
};

}  // namespace

double SegmentedFit::eval(double x) const {
  const double u = to_axis(options.x_axis, x), uc = to_axis(options.x_axis, crossover);
  const double b_above = options.upper == UpperRegime::line ? b2 : 0.0;
  return from_axis(options.y_axis, c + b1 * std::min(u - uc, 0.0) + b_above * std::max(u - uc, 0.0));
}

SegmentedFit fit_two_regime(const std::vector<double>& x, const std::vector<double>& y,
                            const SegmentedOptions& opt) {
  ensure_gsl_handler_off();
  const std::size_t p_with_uc = opt.upper == UpperRegime::line ? 4 : 3;
  validate_xy(x, y, std::max(p_with_uc + 1, 2 * opt.min_points), "fit_two_regime");
  SegmentedFit r;
  r.options = opt;
  r.n = x.size();
  r.parameters = p_with_uc;
  r.lower_model = model_of(opt);
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> u, v;
  for (std::size_t i : order) {
    if ((opt.x_axis == Axis::log && !(x[i] > 0)) || (opt.y_axis == Axis::log && !(y[i] > 0)))
      throw AnalysisError("fit_two_regime: log axis needs positive values");
    u.push_back(to_axis(opt.x_axis, x[i]));
    v.push_back(to_axis(opt.y_axis, y[i]));
  }
  // A sloped regime needs `min_points` distinct x values: repeated points at one x (seeds, or
  // two k_nS at one K_n) fix a level, not a slope, and a crossover just past them would give
  // that regime a slope from a vanishing lever arm.
  std::vector<double> distinct;
  for (double ui : u)
    if (distinct.empty() || ui > distinct.back()) distinct.push_back(ui);
  const std::size_t k = std::max<std::size_t>(opt.min_points, 1);
  if (distinct.size() < (opt.upper == UpperRegime::line ? 2 * k : k + 1)) {
    r.message = "fit_two_regime: too few distinct x values (" + std::to_string(distinct.size()) + ")";
    return r;
  }
  const double ulo = distinct[k - 1];
  const double uhi = opt.upper == UpperRegime::line ? distinct[distinct.size() - k] : distinct.back();
  if (!(uhi > ulo)) {
    r.message = "fit_two_regime: too few distinct x values";
    return r;
  }
  Profile prof{u, v, opt.upper == UpperRegime::line};

  // Scan, then golden-section refinement around the best scan point.
  const std::size_t ns = std::max<std::size_t>(opt.scan, 20);
  std::vector<double> grid(ns + 1), rss(ns + 1);
  std::size_t best = 0;
  for (std::size_t j = 0; j <= ns; ++j) {
    grid[j] = ulo + (uhi - ulo) * static_cast<double>(j) / static_cast<double>(ns);
    rss[j] = prof.rss(grid[j]);
    if (rss[j] < rss[best]) best = j;
  }
  double a = grid[best > 0 ? best - 1 : 0], b = grid[std::min(best + 1, ns)];
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  double c1 = b - gr * (b - a), d1 = a + gr * (b - a);
  double fc = prof.rss(c1), fd = prof.rss(d1);
  for (int it = 0; it < 60 && b - a > 1e-12 * (1.0 + std::fabs(a)); ++it) {
    if (fc < fd) {
      b = d1; d1 = c1; fd = fc; c1 = b - gr * (b - a); fc = prof.rss(c1);
    } else {
      a = c1; c1 = d1; fc = fd; d1 = a + gr * (b - a); fd = prof.rss(d1);
    }
  }
  double uc = grid[best], rss_min = rss[best];
  if (std::min(fc, fd) < rss_min) {
    uc = fc < fd ? c1 : d1;
    rss_min = std::min(fc, fd);
  }
  const LinearLsq fit = prof.at(uc);
  if (!fit.ok) {
    r.message = "fit_two_regime: degenerate fit";
    return r;
  }

  // Profile interval.
  const std::size_t dof = u.size() - p_with_uc;
  const double F = gsl_cdf_fdist_Pinv(opt.level, 1.0, static_cast<double>(dof));
  const double thr = rss_min * (1.0 + F / static_cast<double>(dof));
  auto inside = [&](double t) { return prof.rss(t) <= thr; };
  auto edge = [&](double in, double out) {  // bisection between a point inside and one outside
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (in + out);
      (inside(mid) ? in : out) = mid;
    }
    return in;
  };
  std::size_t jlo = ns + 1, jhi = 0;
  for (std::size_t j = 0; j <= ns; ++j)
    if (rss[j] <= thr) {
      jlo = std::min(jlo, j);
      jhi = std::max(jhi, j);
    }
  double lo = uc, hi = uc;
  if (jlo <= ns) {
    lo = std::min(uc, grid[jlo]);
    hi = std::max(uc, grid[jhi]);
  }
  r.lo_bounded = lo > ulo || !inside(ulo);
  r.hi_bounded = hi < uhi || !inside(uhi);
  if (r.lo_bounded) {
    const std::size_t j = jlo <= ns ? jlo : 0;
    if (j > 0) lo = edge(lo, grid[j - 1]);
  }
  if (r.hi_bounded) {
    const std::size_t j = jlo <= ns ? jhi : ns;
    if (j < ns) hi = edge(hi, grid[j + 1]);
  }

  r.crossover = from_axis(opt.x_axis, uc);
  r.crossover_lo = from_axis(opt.x_axis, lo);
  r.crossover_hi = from_axis(opt.x_axis, hi);
  const std::size_t p = prof.p();
  r.c = fit.c[0];
  r.b1 = fit.c[1];
  r.b2 = opt.upper == UpperRegime::line ? fit.c[2] : 0.0;
  r.c_se = std::sqrt(fit.cov[0]);
  r.b1_se = std::sqrt(fit.cov[p + 1]);
  if (opt.upper == UpperRegime::line) r.b2_se = std::sqrt(fit.cov[2 * p + 2]);
  r.rss = rss_min;
  // Lower regime in the paper's form: v = (c - b1 u_c) + b1 u.
  const double icpt = r.c - r.b1 * uc;
  r.lower_a = opt.y_axis == Axis::log ? std::exp(icpt) : icpt;
  r.lower_b = r.b1;
  if (opt.upper == UpperRegime::plateau) r.plateau = from_axis(opt.y_axis, r.c);
  std::vector<double> vhat, yhat, ys;
  for (double uu : u) vhat.push_back(r.c + r.b1 * std::min(uu - uc, 0.0) + r.b2 * std::max(uu - uc, 0.0));
  for (std::size_t i = 0; i < u.size(); ++i) {
    yhat.push_back(from_axis(opt.y_axis, vhat[i]));
    ys.push_back(from_axis(opt.y_axis, v[i]));
  }
  r.r2 = r_squared(v, vhat);
  r.r2_linear = r_squared(ys, yhat);
  r.ok = true;
  return r;
}

SeparateFits crossover_of_separate_fits(const std::vector<double>& x, const std::vector<double>& y,
                                        double split, const SegmentedOptions& opt) {
  validate_xy(x, y, 4, "crossover_of_separate_fits");
  std::vector<double> xl, yl;
  double sum = 0;
  std::size_t na = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] <= split) {
      xl.push_back(x[i]);
      yl.push_back(y[i]);
    } else {
      sum += to_axis(opt.y_axis, y[i]);
      ++na;
    }
  }
  SeparateFits s;
  if (xl.size() < 3 || na == 0) throw AnalysisError("crossover_of_separate_fits: too few points");
  const FitScale scale = opt.y_axis == Axis::log ? FitScale::log : FitScale::linear;
  switch (model_of(opt)) {
    case FitModel::linear: s.lower = fit_linear(xl, yl); break;
    case FitModel::logarithmic: s.lower = fit_log(xl, yl); break;
    case FitModel::power: s.lower = fit_power(xl, yl, scale); break;
    case FitModel::exponential: s.lower = fit_exponential(xl, yl, scale); break;
  }
  const double vp = sum / static_cast<double>(na);
  s.plateau = from_axis(opt.y_axis, vp);
  if (!s.lower.ok || s.lower.b == 0) return s;
  // Lower regime on the axes: v = A + b u (A = a or ln a); meets v = vp at u = (vp - A) / b.
  const double A = opt.y_axis == Axis::log ? std::log(s.lower.a) : s.lower.a;
  s.crossover = from_axis(opt.x_axis, (vp - A) / s.lower.b);
  return s;
}

}  // namespace vem::analysis
