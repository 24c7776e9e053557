#include "sigmoid_fit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "local_slope.hpp"
#include "nlls.hpp"

namespace vem::analysis {

namespace {

double logistic(double z) {
  if (z >= 0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

// Parameters x = (c0, c1, A, q0, ln w).
struct Model {
  const WeightedCurve* c;
  std::size_t lo, hi;  // window [lo, hi] of grid indices
  void residual(const double* x, double* r) const {
    const double w = std::exp(x[4]);
    for (std::size_t j = lo; j <= hi; ++j) {
      const double t = c->q[j] - x[3];
      const double f = x[0] + x[1] * t + x[2] * logistic(t / w);
      r[j - lo] = std::sqrt(c->w[j]) * (f - c->y[j]);
    }
  }
  void jacobian(const double* x, double* J) const {
    const double w = std::exp(x[4]);
    for (std::size_t j = lo; j <= hi; ++j) {
      const double t = c->q[j] - x[3];
      const double z = t / w;
      const double L = logistic(z);
      const double dL = L * (1.0 - L);
      const double sw = std::sqrt(c->w[j]);
      double* row = J + (j - lo) * 5;
      row[0] = sw;
      row[1] = sw * t;
      row[2] = sw * L;
      row[3] = sw * (-x[1] - x[2] * dL / w);
      row[4] = sw * (-x[2] * dL * z);
    }
  }
};

// Grid indices [lo, hi] of q0 -+ k w, widened to at least min_points.
void window(const WeightedCurve& c, double q0, double half, std::size_t min_points,
            std::size_t& lo, std::size_t& hi) {
  const std::size_t n = c.q.size();
  lo = static_cast<std::size_t>(std::lower_bound(c.q.begin(), c.q.end(), q0 - half) - c.q.begin());
  hi = static_cast<std::size_t>(std::upper_bound(c.q.begin(), c.q.end(), q0 + half) - c.q.begin());
  if (hi > 0) --hi;
  if (lo >= n) lo = n - 1;
  if (hi < lo) hi = lo;
  while (hi - lo + 1 < min_points && (lo > 0 || hi + 1 < n)) {
    const bool left = lo > 0 && (hi + 1 >= n || q0 - c.q[lo - 1] <= c.q[hi + 1] - q0);
    if (left) --lo;
    else ++hi;
  }
}

}  // namespace

double SigmoidFit::eval(double q) const {
  return c0 + c1 * (q - q0) + amplitude * logistic((q - q0) / width);
}

double SigmoidFit::derivative(double q) const {
  const double L = logistic((q - q0) / width);
  return c1 + amplitude * L * (1.0 - L) / width;
}

SigmoidFit fit_sigmoid(const WeightedCurve& c, const SigmoidOptions& opt,
                       const SigmoidFit* start) {
  SigmoidFit out;
  const std::size_t n = c.q.size();
  if (n < std::max<std::size_t>(opt.min_points, 6)) {
    out.message = "sigmoid: too few points";
    return out;
  }
  std::vector<double> x(5);
  if (start && start->ok) {
    x = {start->c0, start->c1, start->amplitude, start->q0, std::log(start->width)};
  } else {
    // Start: steepest local line over -+ 3 grid points; end levels from the outer tenths.
    const double dq = (c.q.back() - c.q.front()) / static_cast<double>(n - 1);
    const SlopePoint s = max_local_slope(c, 3.0 * dq);
    const std::size_t m = std::max<std::size_t>(n / 10, 1);
    double ylo = 0, yhi = 0;
    for (std::size_t j = 0; j < m; ++j) {
      ylo += c.y[j] / static_cast<double>(m);
      yhi += c.y[n - 1 - j] / static_cast<double>(m);
    }
    const double a = yhi - ylo;
    if (!s.found || !(s.slope > 0) || !(a > 0)) {
      out.message = "no inflection: the curve does not rise";
      return out;
    }
    const double w = std::max(a / (4.0 * s.slope), dq);
    x = {s.cn_i - 0.5 * a, 0.0, a, s.q_i, std::log(w)};
  }
  std::size_t lo = 0, hi = 0, plo = n, phi = n;
  window(c, x[3], opt.window * std::exp(x[4]), opt.min_points, lo, hi);
  NllsResult res;
  for (std::size_t it = 0; it < opt.max_window_iterations; ++it) {
    Model model{&c, lo, hi};
    NllsProblem pr;
    pr.n = hi - lo + 1;
    pr.p = 5;
    pr.residual = [&model](const double* p, double* r) { model.residual(p, r); };
    pr.jacobian = [&model](const double* p, double* J) { model.jacobian(p, J); };
    res = solve_nlls(pr, x, 200);
    out.window_iterations = it + 1;
    if (!res.ok) {
      out.message = "sigmoid: " + res.message;
      return out;
    }
    x = res.x;
    if (!(x[2] > 0) || !(std::exp(x[4]) < c.q.back() - c.q.front()) ||
        x[3] < c.q.front() || x[3] > c.q.back()) {
      out.message = "no inflection: the sigmoid fit found no rising step inside the curve";
      return out;
    }
    plo = lo;
    phi = hi;
    window(c, x[3], opt.window * std::exp(x[4]), opt.min_points, lo, hi);
    if (lo == plo && hi == phi) break;
  }
  out.c0 = x[0];
  out.c1 = x[1];
  out.amplitude = x[2];
  out.q0 = x[3];
  out.width = std::exp(x[4]);
  out.window_lo = c.q[plo];
  out.window_hi = c.q[phi];
  out.points = phi - plo + 1;
  // A step narrower than a quarter of the local spacing is not resolved by the samples.
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::lower_bound(c.q.begin(), c.q.end(), out.q0) - c.q.begin()),
      n - 1);
  const double spacing = k > 0 ? c.q[k] - c.q[k - 1] : c.q[1] - c.q[0];
  if (out.width < 0.25 * spacing) {
    out.message = "no inflection: the step is narrower than the sampling";
    return out;
  }
  if (out.q0 < c.q[plo] || out.q0 > c.q[phi]) {
    out.message = "no inflection: the sigmoid's centre lies outside its window";
    return out;
  }
  out.q_i = out.q0;
  out.cn_i = out.c0 + 0.5 * out.amplitude;
  out.slope = out.c1 + 0.25 * out.amplitude / out.width;
  out.ok = true;
  return out;
}

}  // namespace vem::analysis
