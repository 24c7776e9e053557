#pragma once
// Masses and the time step.
//
// Inertia rules (a modelling choice, always stated in a run's output):
//   physical:   m = rho 4/3 pi r^3
//   floor:      m = rho 4/3 pi max(r, r_floor)^3   (a particle never lighter than at r_floor)
//   uniform_dt: PFC-style density scaling: the reference species keeps its physical mass, every
//               other species a gets m_a = m_ref k_n,a / k_n,ref, so that all pair time scales
//               sqrt(m_eff,ab / k_ab) are equal.
// Density scaling changes the path of the dynamics; its effect on CN(q) is measured, not assumed.
//
// Time step: dt = safety * min over present species pairs (a, b) of sqrt(m_eff,ab / (z k_ab)),
// m_eff,ab = m_a m_b / (m_a + m_b) with each species' lightest particle, k_ab the larger of the
// pair's normal and shear series stiffness, z a bound on the number of contacts of a particle.
#include <cstddef>
#include <string>
#include <vector>

#include "particles.hpp"
#include "species.hpp"

namespace vem::dem {

enum class InertiaKind { physical, floor, uniform_dt };

std::string to_string(InertiaKind kind);

struct InertiaRule {
  InertiaKind kind = InertiaKind::physical;
  double floor_radius = 0.0;        // m, used by `floor`
  std::size_t reference_species = 0;  // used by `uniform_dt`
};

struct TimeStepRule {
  double safety = 1.0;              // dimensionless
  double coordination_bound = 12.0;  // z, dimensionless
};

// Sets inv_mass (and inv_inertia when rotation is present) of every particle from its radius.
void assign_masses(ParticleState& state, const std::vector<Species>& species,
                   const InertiaRule& rule);

double critical_time_step(const ParticleState& state, const PairTable& pairs,
                          const TimeStepRule& rule);

}  // namespace vem::dem
