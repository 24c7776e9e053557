#include "fits.hpp"

#include <cmath>

#include "linear_lsq.hpp"
#include "nlls.hpp"

namespace vem::analysis {

const char* to_string(FitModel m) {
  switch (m) {
    case FitModel::linear: return "linear";
    case FitModel::power: return "power";
    case FitModel::logarithmic: return "logarithmic";
    case FitModel::exponential: return "exponential";
  }
  return "?";
}

double FitResult::eval(double x) const {
  switch (model) {
    case FitModel::linear: return a + b * x;
    case FitModel::power: return a * std::pow(x, b);
    case FitModel::logarithmic: return a + b * std::log(x);
    case FitModel::exponential: return a * std::exp(b * x);
  }
  return nan;
}

namespace {

void check_sigma(const std::vector<double>& sigma, std::size_t n, const char* what) {
  if (sigma.empty()) return;
  if (sigma.size() != n) throw AnalysisError(std::string(what) + ": sigma has the wrong length");
  for (double s : sigma)
    if (!(s > 0) || !std::isfinite(s))
      throw AnalysisError(std::string(what) + ": sigma must be positive and finite");
}

std::vector<double> weights(const std::vector<double>& sigma) {
  std::vector<double> w;
  for (double s : sigma) w.push_back(1.0 / (s * s));
  return w;
}

// y = c0 + c1 u by weighted linear least squares.
bool line(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& w,
          FitResult& r) {
  std::vector<double> X;
  for (double x : u) {
    X.push_back(1.0);
    X.push_back(x);
  }
  const LinearLsq l = linear_lsq(X, 2, v, w);
  if (!l.ok) {
    r.message = "fit: degenerate x values";
    return false;
  }
  r.a = l.c[0];
  r.b = l.c[1];
  r.a_se = std::sqrt(l.cov[0]);
  r.b_se = std::sqrt(l.cov[3]);
  r.cov_ab = l.cov[1];
  return true;
}

void fill_r2(FitResult& r, const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> yhat;
  for (double v : x) yhat.push_back(r.eval(v));
  r.r2_linear = r_squared(y, yhat);
  bool pos = true;
  for (std::size_t i = 0; i < y.size(); ++i) pos = pos && y[i] > 0 && yhat[i] > 0;
  if (pos && (r.model == FitModel::power || r.model == FitModel::exponential)) {
    std::vector<double> ly, lyh;
    for (std::size_t i = 0; i < y.size(); ++i) {
      ly.push_back(std::log(y[i]));
      lyh.push_back(std::log(yhat[i]));
    }
    r.r2_log = r_squared(ly, lyh);
  }
  r.r2 = r.scale == FitScale::log ? r.r2_log : r.r2_linear;
}

// Power (u = ln x) or exponential (u = x): ln y = ln a + b u, then optionally NLS on y.
FitResult multiplicative(FitModel model, const std::vector<double>& x, const std::vector<double>& y,
                         FitScale scale, const std::vector<double>& sigma, const char* what) {
  validate_xy(x, y, 3, what);
  check_sigma(sigma, x.size(), what);
  FitResult r;
  r.model = model;
  r.scale = scale;
  r.n = x.size();
  if (model == FitModel::power)
    for (double v : x)
      if (!(v > 0)) throw AnalysisError(std::string(what) + ": x must be positive");
  // Log-linearised fit on the positive points (all of them on the log scale).
  std::vector<double> u, v, s;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(y[i] > 0)) {
      if (scale == FitScale::log)
        throw AnalysisError(std::string(what) + ": log scale needs y > 0");
      continue;
    }
    u.push_back(model == FitModel::power ? std::log(x[i]) : x[i]);
    v.push_back(std::log(y[i]));
    if (!sigma.empty()) s.push_back(sigma[i] / y[i]);
  }
  FitResult lin;
  if (u.size() < 2 || !line(u, v, weights(s), lin)) {
    r.message = std::string(what) + ": too few positive points for a starting value";
    return r;
  }
  r.a = std::exp(lin.a);
  r.b = lin.b;
  if (scale == FitScale::log) {
    r.a_se = r.a * lin.a_se;  // delta method
    r.b_se = lin.b_se;
    r.cov_ab = r.a * lin.cov_ab;
    r.ok = true;
    fill_r2(r, x, y);
    return r;
  }
  const std::vector<double> w = sigma.empty() ? std::vector<double>{} : weights(sigma);
  NllsProblem pr;
  pr.n = x.size();
  pr.p = 2;
  pr.residual = [&](const double* p, double* res) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double g = model == FitModel::power ? std::pow(x[i], p[1]) : std::exp(p[1] * x[i]);
      res[i] = (w.empty() ? 1.0 : std::sqrt(w[i])) * (p[0] * g - y[i]);
    }
  };
  pr.jacobian = [&](const double* p, double* J) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double g = model == FitModel::power ? std::pow(x[i], p[1]) : std::exp(p[1] * x[i]);
      const double du = model == FitModel::power ? std::log(x[i]) : x[i];
      const double sw = w.empty() ? 1.0 : std::sqrt(w[i]);
      J[2 * i] = sw * g;
      J[2 * i + 1] = sw * p[0] * g * du;
    }
  };
  const NllsResult res = solve_nlls(pr, {r.a, r.b});
  if (!res.ok) {
    r.message = std::string(what) + ": " + res.message;
    return r;
  }
  r.a = res.x[0];
  r.b = res.x[1];
  r.a_se = res.se(0, pr.n);
  r.b_se = res.se(1, pr.n);
  r.cov_ab = pr.n > 2 ? res.cov[1] * res.chisq / static_cast<double>(pr.n - 2) : nan;
  r.ok = true;
  fill_r2(r, x, y);
  return r;
}

}  // namespace

FitResult fit_linear(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& sigma) {
  validate_xy(x, y, 3, "fit_linear");
  check_sigma(sigma, x.size(), "fit_linear");
  FitResult r;
  r.model = FitModel::linear;
  r.n = x.size();
  r.ok = line(x, y, weights(sigma), r);
  if (r.ok) fill_r2(r, x, y);
  return r;
}

FitResult fit_log(const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& sigma) {
  validate_xy(x, y, 3, "fit_log");
  check_sigma(sigma, x.size(), "fit_log");
  std::vector<double> u;
  for (double v : x) {
    if (!(v > 0)) throw AnalysisError("fit_log: x must be positive");
    u.push_back(std::log(v));
  }
  FitResult r;
  r.model = FitModel::logarithmic;
  r.n = x.size();
  r.ok = line(u, y, weights(sigma), r);
  if (r.ok) fill_r2(r, x, y);
  return r;
}

FitResult fit_power(const std::vector<double>& x, const std::vector<double>& y, FitScale scale,
                    const std::vector<double>& sigma) {
  return multiplicative(FitModel::power, x, y, scale, sigma, "fit_power");
}

FitResult fit_exponential(const std::vector<double>& x, const std::vector<double>& y,
                          FitScale scale, const std::vector<double>& sigma) {
  return multiplicative(FitModel::exponential, x, y, scale, sigma, "fit_exponential");
}

}  // namespace vem::analysis
