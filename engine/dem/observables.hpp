#pragma once
// Observables of a system's current state (positions x(n+1) after the last step).
// Contacts are found with a list of their own (skin 0), so observing never changes the
// neighbour-list schedule, and so never the trajectory.
#include <cstddef>
#include <vector>

#include "system.hpp"

namespace vem::dem {

struct ContactSummary {
  std::size_t contacts = 0;                    // pairs with overlap > 0
  std::vector<std::size_t> contacts_per_pair;  // [a * species + b], a <= b filled
  double strain_energy = 0.0;                  // J, sum k_n U_n^2 / 2 over contacts
  double max_overlap = 0.0;                    // m
  std::vector<double> max_overlap_per_pair;    // m, [a * species + b], a <= b filled (summarize_contacts)
  // Sum of the lens volumes of all overlapping pairs (m^3): the union volume of the spheres is
  // sum V_i minus this, up to triple overlaps.
  double overlap_volume = 0.0;
  // mean |net contact force| over particles with contacts / mean |contact force| over contacts;
  // 0 when there is no contact (see particles_with_contacts).
  double unbalanced_force_ratio = 0.0;
  std::size_t particles_with_contacts = 0;
  // Contact (static) part of the virial pressure, sum_contacts f_ij . d_ij / (3 V), Pa.
  double virial_pressure = 0.0;
  // Mean contact number of the rigid backbone: particles with fewer than 4 contacts are removed
  // recursively (rattlers); 6 is the isostatic value of frictionless spheres.
  double mechanical_coordination = 0.0;
  std::size_t non_rattlers = 0;
  // Particles whose contact stiffness exceeds what dt allows: dt^2 sum_j k_ij (1/m_i +
  // 1/sqrt(m_i m_j)) > 4 (a Gershgorin bound of leapfrog's stability limit).
  std::size_t stiffness_flags = 0;
};

ContactSummary summarize_contacts(const System& system);

// The few numbers a relaxation's stop rule needs, computed without building a new list when the
// system's Verlet list is current, full or half (cheap enough to call every few steps).
struct RelaxationMetrics {
  std::size_t contacts = 0;
  double max_overlap = 0.0;             // m
  double strain_energy = 0.0;           // J
  double unbalanced_force_ratio = 0.0;  // as in ContactSummary
};
RelaxationMetrics relaxation_metrics(const System& system);

// Mean number of species-`a` neighbours of species-`a` particles with centre distance below
// `distance` (m): the paper's CN with distance = (1 + eps) 2 r_S. Brute-force-free (cell list),
// periodic; also used on positions read from other codes.
double coordination_number(const std::vector<Vec3>& position, const std::vector<std::uint8_t>& species,
                           const PeriodicBox& box, std::uint8_t a, double distance);

// Per-particle counts behind coordination_number (0 for particles of other species).
std::vector<std::size_t> neighbor_counts(const std::vector<Vec3>& position,
                                         const std::vector<std::uint8_t>& species,
                                         const PeriodicBox& box, std::uint8_t a, double distance);

}  // namespace vem::dem
