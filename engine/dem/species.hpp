#pragma once
// Species (material) table and the per-pair contact parameters derived from it.
//
// PFC's linear contact model puts the two particles' springs in series:
//   k_ab = k_a k_b / (k_a + k_b)      (normal and shear separately)
// LIGGGHTS equivalent: `hooke/stiffness` given these combined values per type pair.
// Friction of a pair is the smaller of the two coefficients (PFC's rule).
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "errors.hpp"

namespace vem::dem {

struct Species {
  std::string name;
  double density = 0.0;  // kg/m^3
  double k_n = 0.0;      // N/m, particle normal stiffness
  double k_s = 0.0;      // N/m, particle shear stiffness
  double mu = 0.0;       // Coulomb friction coefficient, dimensionless
};

inline double series_stiffness(double ka, double kb) {
  return (ka + kb) > 0.0 ? ka * kb / (ka + kb) : 0.0;
}

class PairTable {
 public:
  PairTable() = default;
  explicit PairTable(const std::vector<Species>& species) : n_(species.size()) {
    if (n_ == 0) throw EngineError("PairTable: no species");
    k_n_.resize(n_ * n_);
    k_s_.resize(n_ * n_);
    mu_.resize(n_ * n_);
    for (std::size_t a = 0; a < n_; ++a)
      for (std::size_t b = 0; b < n_; ++b) {
        k_n_[a * n_ + b] = series_stiffness(species[a].k_n, species[b].k_n);
        k_s_[a * n_ + b] = series_stiffness(species[a].k_s, species[b].k_s);
        mu_[a * n_ + b] = std::min(species[a].mu, species[b].mu);
      }
  }

  std::size_t species_count() const { return n_; }
  double k_n(std::size_t a, std::size_t b) const { return k_n_[a * n_ + b]; }
  const double* k_n_row(std::size_t a) const { return k_n_.data() + a * n_; }  // k_n(a, b) = row[b]
  double k_s(std::size_t a, std::size_t b) const { return k_s_[a * n_ + b]; }
  double mu(std::size_t a, std::size_t b) const { return mu_[a * n_ + b]; }

  // True when some pair needs the tangential spring (and so rotation).
  bool frictional() const {
    return std::any_of(mu_.begin(), mu_.end(), [](double m) { return m > 0.0; });
  }

 private:
  std::size_t n_ = 0;
  std::vector<double> k_n_, k_s_, mu_;
};

}  // namespace vem::dem
