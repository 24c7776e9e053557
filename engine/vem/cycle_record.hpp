#pragma once
// One row of a run's curve: the state after the relaxation that followed an increase
// (row 0: after the structural growth, at q = r_V0 / r_S).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vem::protocol {

struct CycleRecord {
  int cycle = 0;
  double q = 0.0;                     // r_V / r_S
  double cn = 0.0;                    // paper's CN: structural neighbours within (1 + eps) 2 r_S
  double phi_t_nominal = 0.0;         // Eq. 1, Phi_S (1 + q^3 n)
  double phi_t_actual = 0.0;          // union volume of all spheres / box volume (overlaps removed)
  double strain_energy = 0.0;         // J
  double strain_energy_dimless = 0.0; // E / (N k_nS r_S^2), N = N_S + N_V
  double kinetic_energy = 0.0;        // J
  double unbalanced_force_ratio = 0.0;
  double max_overlap_ratio = 0.0;     // largest overlap / r_S
  std::uint64_t contacts_ss = 0, contacts_sv = 0, contacts_vv = 0;
  double mechanical_cn = 0.0;         // contacts per non-rattler
  std::uint64_t non_rattlers = 0;
  double virial_pressure = 0.0;       // Pa, contact part
  std::uint64_t steps = 0;            // in this cycle's relaxation
  double t0_spent = 0.0;              // same, in t0
  bool cap_hit = false;
  std::string stop = "";              // balanced | unstressed | cap | fixed
  double dt = 0.0;                    // s
  std::uint64_t stiffness_flags = 0;
  double wall_time = 0.0;             // s since the run started (cumulative over resumes)
};

// Column names in CSV order, and the matching row.
const std::vector<std::string>& csv_columns();
std::string csv_row(const CycleRecord& r);
nlohmann::json to_json(const CycleRecord& r);
CycleRecord record_from_json(const nlohmann::json& j);

}  // namespace vem::protocol
