#include "pspline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gsl/gsl_bspline.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>

#include "gsl_guard.hpp"

namespace vem::analysis {

namespace {
constexpr std::size_t kOrder = 4;  // cubic
constexpr std::size_t kBand = 3;   // half bandwidth of B^T B and of D^T D (d <= 3)
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

std::vector<double> difference_coefficients(int d) {
  switch (d) {
    case 1: return {-1.0, 1.0};
    case 2: return {1.0, -2.0, 1.0};
    case 3: return {-1.0, 3.0, -3.0, 1.0};
    default: throw AnalysisError("pspline: penalty order must be 1, 2 or 3");
  }
}
}  // namespace

struct PsplineSmoother::Gsl {
  gsl_bspline_workspace* bw = nullptr;
  gsl_matrix* db = nullptr;  // k x 3: basis and its first two derivatives at one point
  ~Gsl() {
    if (bw) gsl_bspline_free(bw);
    if (db) gsl_matrix_free(db);
  }
};

PsplineSmoother::PsplineSmoother(const std::vector<Curve>& seeds, const PooledGrid& grid,
                                 const PsplineOptions& opt)
    : opt_(opt), gsl_(std::make_unique<Gsl>()) {
  ensure_gsl_handler_off();
  const auto coef = difference_coefficients(opt.penalty_order);
  if (grid.q.size() < 6) throw AnalysisError("pspline: needs at least 6 distinct q values");
  qmin_ = grid.q.front();
  qmax_ = grid.q.back();
  nseg_ = std::min(grid.q.size() - 1, std::max<std::size_t>(opt.max_segments, 4));
  gsl_->bw = gsl_bspline_alloc(kOrder, nseg_ + 1);
  gsl_->db = gsl_matrix_alloc(kOrder, 3);
  gsl_bspline_workspace* bw = gsl_->bw;
  gsl_matrix* db = gsl_->db;
  if (!bw || !db) throw AnalysisError("pspline: allocation failed");
  check_gsl(gsl_bspline_knots_uniform(qmin_, qmax_, bw), "gsl_bspline_knots_uniform");
  ncoef_ = gsl_bspline_ncoeffs(bw);

  std::unique_ptr<gsl_vector, void (*)(gsl_vector*)> bk_owner(gsl_vector_alloc(kOrder),
                                                             gsl_vector_free);
  gsl_vector* bk = bk_owner.get();
  if (!bk) throw AnalysisError("pspline: allocation failed");
  rows_.resize(seeds.size());
  gram_.assign(seeds.size(), BandMatrix(ncoef_, kBand));
  rhs_.assign(seeds.size(), std::vector<double>(ncoef_, 0.0));
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    for (std::size_t r = 0; r < seeds[s].q.size(); ++r) {
      std::size_t i0 = 0, i1 = 0;
      check_gsl(gsl_bspline_eval_nonzero(std::clamp(seeds[s].q[r], qmin_, qmax_), bk, &i0, &i1,
                                         bw),
                "gsl_bspline_eval_nonzero");
      Row row{i0, {}, seeds[s].cn[r]};
      for (std::size_t a = 0; a < kOrder; ++a) row.b[a] = gsl_vector_get(bk, a);
      for (std::size_t a = 0; a < kOrder; ++a) {
        for (std::size_t c = 0; c <= a; ++c) gram_[s].at(i0 + a, a - c) += row.b[a] * row.b[c];
        rhs_[s][i0 + a] += row.b[a] * row.y;
      }
      rows_[s].push_back(row);
    }
  }

  penalty_ = BandMatrix(ncoef_, kBand);
  const std::size_t d = coef.size() - 1;
  for (std::size_t r = 0; r + d < ncoef_; ++r)
    for (std::size_t a = 0; a <= d; ++a)
      for (std::size_t c = 0; c <= a; ++c) penalty_.at(r + a, a - c) += coef[a] * coef[c];
  double tr_g = 0, tr_p = 0;
  for (std::size_t i = 0; i < ncoef_; ++i) {
    for (const auto& g : gram_) tr_g += g.at(i, 0);
    tr_p += penalty_.at(i, 0);
  }
  scale_ = tr_g / tr_p;

  for (std::size_t j = 0; j <= nseg_; ++j) {
    const double x = gsl_bspline_breakpoint(j, bw);
    knots_.push_back(x);
    std::size_t i0 = 0, i1 = 0;
    check_gsl(gsl_bspline_deriv_eval_nonzero(x, 2, db, &i0, &i1, bw),
              "gsl_bspline_deriv_eval_nonzero");
    Row row{i0, {}, 0.0};
    for (std::size_t a = 0; a < kOrder; ++a) row.b[a] = gsl_matrix_get(db, a, 2);
    knot_d2_.push_back(row);
  }
}

PsplineSmoother::~PsplineSmoother() = default;

BandMatrix PsplineSmoother::normal_matrix(const Multiplicities& m, std::size_t skip) const {
  BandMatrix a(ncoef_, kBand);
  for (std::size_t s = 0; s < gram_.size(); ++s)
    if (m[s] > 0 && s != skip) a.add(gram_[s], m[s]);
  return a;
}

std::vector<double> PsplineSmoother::normal_rhs(const Multiplicities& m, std::size_t skip) const {
  std::vector<double> r(ncoef_, 0.0);
  for (std::size_t s = 0; s < rhs_.size(); ++s)
    if (m[s] > 0 && s != skip)
      for (std::size_t i = 0; i < ncoef_; ++i) r[i] += m[s] * rhs_[s][i];
  return r;
}

double PsplineSmoother::predict(const std::vector<double>& a, const Row& r) const {
  double f = 0;
  for (std::size_t k = 0; k < kOrder; ++k) f += a[r.start + k] * r.b[k];
  return f;
}

double PsplineSmoother::seed_sse(const std::vector<double>& a, std::size_t s) const {
  double e = 0;
  for (const auto& r : rows_[s]) {
    const double d = r.y - predict(a, r);
    e += d * d;
  }
  return e;
}

bool PsplineSmoother::solve(BandMatrix& a, std::vector<double>& x, double lambda_abs) const {
  a.add(penalty_, lambda_abs);
  if (!band_cholesky(a)) return false;
  band_solve(a, x);
  return true;
}

std::vector<double> PsplineSmoother::fit(const Multiplicities& m, double lambda_rel) const {
  BandMatrix a = normal_matrix(m, kNone);
  std::vector<double> x = normal_rhs(m, kNone);
  if (!solve(a, x, lambda_rel * scale_)) return {};
  return x;
}

double PsplineSmoother::cv_score(const Multiplicities& m, double lambda_abs) const {
  const BandMatrix full = normal_matrix(m, kNone);
  const std::vector<double> full_rhs = normal_rhs(m, kNone);
  double score = 0;
  for (std::size_t s = 0; s < gram_.size(); ++s) {
    if (m[s] == 0) continue;
    BandMatrix a = full;
    a.add(gram_[s], -m[s]);
    std::vector<double> x = full_rhs;
    for (std::size_t i = 0; i < ncoef_; ++i) x[i] -= m[s] * rhs_[s][i];
    if (!solve(a, x, lambda_abs)) return std::numeric_limits<double>::infinity();
    score += m[s] * seed_sse(x, s);
  }
  return score;
}

double PsplineSmoother::gcv_score(const Multiplicities& m, double lambda_abs) const {
  const BandMatrix g = normal_matrix(m, kNone);
  BandMatrix a = g;
  a.add(penalty_, lambda_abs);
  std::vector<double> x = normal_rhs(m, kNone);
  if (!band_cholesky(a)) return std::numeric_limits<double>::infinity();
  band_solve(a, x);
  double rss = 0, n = 0;
  for (std::size_t s = 0; s < rows_.size(); ++s) {
    if (m[s] == 0) continue;
    rss += m[s] * seed_sse(x, s);
    n += m[s] * static_cast<double>(rows_[s].size());
  }
  // tr(H) = tr(A^{-1} G), one banded solve per column of G.
  double tr = 0;
  std::vector<double> col(ncoef_);
  for (std::size_t j = 0; j < ncoef_; ++j) {
    std::fill(col.begin(), col.end(), 0.0);
    for (std::size_t i = (j >= kBand ? j - kBand : 0); i < ncoef_ && i <= j + kBand; ++i)
      col[i] = i >= j ? g.at(i, i - j) : g.at(j, j - i);
    band_solve(a, col);
    tr += col[j];
  }
  const double dof = n - tr;
  if (!(dof > 0)) return std::numeric_limits<double>::infinity();
  return n * rss / (dof * dof);
}

double PsplineSmoother::choose_lambda(const Multiplicities& m, std::string* rule_used,
                                     double centre_log10, double half_range) const {
  std::size_t distinct = 0;
  for (int k : m) distinct += k > 0;
  SmoothingRule rule = opt_.rule;
  if (rule == SmoothingRule::automatic)
    rule = distinct >= 3 ? SmoothingRule::leave_one_seed_out : SmoothingRule::gcv;
  if (rule == SmoothingRule::leave_one_seed_out && distinct < 2)
    throw AnalysisError("pspline: leave-one-seed-out CV needs at least two distinct seeds");
  if (rule == SmoothingRule::fixed) {
    if (rule_used) *rule_used = "fixed";
    return opt_.lambda_rel;  // as given, no undersmoothing
  }
  if (rule_used) *rule_used = rule == SmoothingRule::gcv ? "gcv" : "leave-one-seed-out cv";
  auto score = [&](double lg) {
    const double lam = std::pow(10.0, lg) * scale_;
    return rule == SmoothingRule::gcv ? gcv_score(m, lam) : cv_score(m, lam);
  };
  // Grid in log10(lambda_rel), then golden-section refinement around the best grid point.
  const double step = 0.5;
  double lo = opt_.log10_lambda_min, hi = opt_.log10_lambda_max;
  if (std::isfinite(centre_log10)) {
    lo = std::max(lo, centre_log10 - half_range);
    hi = std::min(hi, centre_log10 + half_range);
  }
  double best_lg = lo, best = std::numeric_limits<double>::infinity();
  for (double lg = lo; lg <= hi + 1e-12; lg += step) {
    const double v = score(lg);
    if (v < best) {
      best = v;
      best_lg = lg;
    }
  }
  double a = std::max(lo, best_lg - step), b = std::min(hi, best_lg + step);
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - gr * (b - a), d = a + gr * (b - a);
  double fc = score(c), fd = score(d);
  for (int it = 0; it < 8; ++it) {  // to 0.5 * 0.618^8 = 0.01 decades
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - gr * (b - a);
      fc = score(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + gr * (b - a);
      fd = score(d);
    }
  }
  const double lg = fc < fd ? c : d;
  return opt_.undersmooth * std::pow(10.0, std::min(fc, fd) < best ? lg : best_lg);
}

double PsplineSmoother::eval(const std::vector<double>& a, double q, int deriv) const {
  std::size_t i0 = 0, i1 = 0;
  check_gsl(gsl_bspline_deriv_eval_nonzero(std::clamp(q, qmin_, qmax_), 2, gsl_->db, &i0, &i1,
                                            gsl_->bw),
            "gsl_bspline_deriv_eval_nonzero");
  double f = 0;
  for (std::size_t k = 0; k < kOrder; ++k)
    f += a[i0 + k] * gsl_matrix_get(gsl_->db, k, static_cast<std::size_t>(deriv));
  return f;
}

double PsplineSmoother::residual_rms(const std::vector<double>& a, const Multiplicities& m) const {
  double sse = 0, n = 0;
  for (std::size_t s = 0; s < rows_.size(); ++s) {
    if (m[s] == 0) continue;
    sse += m[s] * seed_sse(a, s);
    n += m[s] * static_cast<double>(rows_[s].size());
  }
  return n > 0 ? std::sqrt(sse / n) : nan;
}

SteepestPoint PsplineSmoother::steepest(const std::vector<double>& a, double noise_rms,
                                        std::size_t seeds) const {
  SteepestPoint p;
  const std::size_t nk = knots_.size();
  std::vector<double> d1(nk), d2(nk);
  for (std::size_t j = 0; j < nk; ++j) {
    d1[j] = eval(a, knots_[j], 1);
    d2[j] = predict(a, knot_d2_[j]);
  }
  // Running minima of the slope from the left and from the right.
  std::vector<double> min_left(nk), min_right(nk);
  for (std::size_t j = 0; j < nk; ++j) min_left[j] = j ? std::min(min_left[j - 1], d1[j]) : d1[j];
  for (std::size_t j = nk; j-- > 0;)
    min_right[j] = j + 1 < nk ? std::min(min_right[j + 1], d1[j]) : d1[j];
  double best_slope = -std::numeric_limits<double>::infinity(), best_q = nan;
  bool any_max = false;
  for (std::size_t j = 0; j + 1 < nk; ++j) {
    if (!(d2[j] > 0 && d2[j + 1] <= 0)) continue;
    any_max = true;
    const double q = knots_[j] + (knots_[j + 1] - knots_[j]) * d2[j] / (d2[j] - d2[j + 1]);
    const double s = eval(a, q, 1);
    // A steep stage between flatter ones: the slope falls to half its peak on both sides.
    if (!(s > 0) || min_left[j] > 0.5 * s || min_right[j + 1] > 0.5 * s) continue;
    if (s > best_slope) {
      best_slope = s;
      best_q = q;
    }
  }
  const double rise = eval(a, qmax_) - eval(a, qmin_);
  if (!(rise > 10.0 * noise_rms / std::sqrt(static_cast<double>(seeds)))) {
    p.message = "no inflection: no significant rise of CN over the curve";
    return p;
  }
  if (!any_max) {
    p.message = "no inflection: the smoothed slope has no interior maximum";
    return p;
  }
  if (!std::isfinite(best_q)) {
    p.message =
        "no inflection: no slope maximum with the slope falling to half of it on both sides";
    return p;
  }
  p.found = true;
  p.q = best_q;
  p.slope = best_slope;
  p.value = eval(a, best_q);
  return p;
}

}  // namespace vem::analysis
