#include "inertia.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "errors.hpp"

namespace vem::dem {

std::string to_string(InertiaKind kind) {
  switch (kind) {
    case InertiaKind::physical: return "physical";
    case InertiaKind::floor: return "floor";
    case InertiaKind::uniform_dt: return "uniform_dt";
  }
  return "?";
}

namespace {
double sphere_mass(double density, double r) { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }
}  // namespace

void assign_masses(ParticleState& state, const std::vector<Species>& species,
                   const InertiaRule& rule) {
  double m_ref = 0.0;
  if (rule.kind == InertiaKind::uniform_dt) {
    if (rule.reference_species >= species.size())
      throw EngineError("uniform_dt: reference species out of range");
    double r_ref = 0.0;
    for (std::size_t i = 0; i < state.size(); ++i)
      if (state.species[i] == rule.reference_species) r_ref = std::max(r_ref, state.radius[i]);
    m_ref = sphere_mass(species[rule.reference_species].density, r_ref);
  }
  for (std::size_t i = 0; i < state.size(); ++i) {
    const std::size_t s = state.species[i];
    if (s >= species.size()) throw EngineError("particle species id out of range");
    const double r = state.radius[i];
    double m = 0.0;
    switch (rule.kind) {
      case InertiaKind::physical: m = sphere_mass(species[s].density, r); break;
      case InertiaKind::floor: m = sphere_mass(species[s].density, std::max(r, rule.floor_radius)); break;
      case InertiaKind::uniform_dt:
        m = s == rule.reference_species
                ? sphere_mass(species[s].density, r)
                : m_ref * species[s].k_n / species[rule.reference_species].k_n;
        break;
    }
    if (!(m > 0.0) || !std::isfinite(m))
      throw EngineError("particle mass must be finite and > 0 (check density, radius and stiffness)");
    state.inv_mass[i] = 1.0 / m;
    if (state.has_rotation()) state.inv_inertia[i] = 1.0 / (0.4 * m * r * r);
  }
}

double critical_time_step(const ParticleState& state, const PairTable& pairs,
                          const TimeStepRule& rule) {
  const std::size_t ns = pairs.species_count();
  std::vector<double> lightest(ns, 0.0);  // kg; 0 = species absent
  for (std::size_t i = 0; i < state.size(); ++i) {
    const double m = 1.0 / state.inv_mass[i];
    double& l = lightest[state.species[i]];
    l = (l == 0.0) ? m : std::min(l, m);
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < ns; ++a)
    for (std::size_t b = a; b < ns; ++b) {
      if (lightest[a] == 0.0 || lightest[b] == 0.0) continue;
      const double k = std::max(pairs.k_n(a, b), pairs.mu(a, b) > 0.0 ? pairs.k_s(a, b) : 0.0);
      if (!(k > 0.0)) continue;
      const double m_eff = lightest[a] * lightest[b] / (lightest[a] + lightest[b]);
      dt = std::min(dt, std::sqrt(m_eff / (rule.coordination_bound * k)));
    }
  if (!std::isfinite(dt)) throw EngineError("no species pair with positive stiffness: no time step");
  return rule.safety * dt;
}

}  // namespace vem::dem
