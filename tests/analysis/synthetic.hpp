#pragma once
// Synthetic CN(q) curves with a known inflection, for the oracles of the analysis tests.
//
// Truth: an asymmetric Richards step on a quadratic baseline (a different family from the
// logistic-on-a-line model and from any spline):
//   f(q) = b0 + b1 q + b2 q^2 + A R(q),   R(q) = (1 + nu e)^(-1/nu),   e = exp(-k (q - qm))
//   f'(q)  = b1 + 2 b2 q + A k e (1 + nu e)^(-1/nu - 1)
//   f''(q) = 2 b2 + A k^2 e (e - 1) (1 + nu e)^(-1/nu - 2)
// R alone inflects at qm; with b2 > 0 the steepest point of f (f'' = 0) lies just above qm and
// is found by bisection of f''. Noise: per seed an AR(1) sequence along the rows, stationary
// standard deviation sigma, lag-one correlation rho.
#include <cmath>
#include <cstdint>
#include <vector>

#include "curve.hpp"
#include "dem/rng.hpp"

namespace vem::analysis::testing {

struct Richards {
  double b0 = 0.4, b1 = 0.2, b2 = 0.8;  // baseline
  double amplitude = 3.5, nu = 0.4, k = 9.0, qm = 1.0;

  double e(double q) const { return std::exp(-k * (q - qm)); }
  double f(double q) const {
    return b0 + b1 * q + b2 * q * q + amplitude * std::pow(1.0 + nu * e(q), -1.0 / nu);
  }
  double df(double q) const {
    const double x = e(q);
    return b1 + 2.0 * b2 * q + amplitude * k * x * std::pow(1.0 + nu * x, -1.0 / nu - 1.0);
  }
  double d2f(double q) const {
    const double x = e(q);
    return 2.0 * b2 + amplitude * k * k * x * (x - 1.0) * std::pow(1.0 + nu * x, -1.0 / nu - 2.0);
  }
  // Steepest point: f''(qm) = 2 b2 >= 0, f'' < 0 a few widths above; bisection to 1e-13.
  double q_i() const {
    double lo = qm, hi = qm + 10.0 / k;
    for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
      const double mid = 0.5 * (lo + hi);
      (d2f(mid) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {  // Box-Muller, one value per call
    if (have_) {
      have_ = false;
      return spare_;
    }
    double u1;
    do u1 = rng_.uniform();
    while (u1 <= 0.0);
    const double u2 = rng_.uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    have_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  vem::dem::Random rng_;
  double spare_ = 0.0;
  bool have_ = false;
};

inline std::vector<double> grid(double q0, double step, double q_end) {
  std::vector<double> q;
  for (int j = 0;; ++j) {
    const double x = q0 + step * j;
    if (x > q_end + 1e-12) break;
    q.push_back(x);
  }
  return q;
}

// AR(1) noise of stationary sd sigma and lag-one correlation rho added to f on the grid.
template <class F>
Curve noisy_curve(const F& f, const std::vector<double>& q, double sigma, double rho,
                  Normal& normal) {
  Curve c;
  c.q = q;
  double e = sigma * normal();
  const double s = sigma * std::sqrt(1.0 - rho * rho);
  for (std::size_t j = 0; j < q.size(); ++j) {
    if (j > 0) e = rho * e + s * normal();
    c.cn.push_back(f(q[j]) + e);
  }
  return c;
}

}  // namespace vem::analysis::testing
