#pragma once
// A VEM scene: everything one run needs, as plain structs (SI units, as the paper's Table 1).
// Only scene_json.cpp reads or writes JSON; every default lives in these initialisers and is
// documented in docs/scene-format.md (paper = given by Schenker et al. 2009, ours = our choice).
#include <cstdint>
#include <string>
#include <vector>

#include "dem/inertia.hpp"
#include "dem/stepper.hpp"
#include "dem/system.hpp"

namespace vem::protocol {

struct Material {
  double density = 0.0;  // kg/m^3
  double k_n = 0.0;      // N/m
  double k_s = 0.0;      // N/m
  double mu = 0.0;       // dimensionless
};

struct StructuralSpec {
  std::int64_t count = 8000;     // N_S (paper, Fig. 1)
  double radius = 2.5e-7;        // r_S, m (paper)
  double volume_fraction = 0.4;  // Phi_S (paper, Fig. 1)
  Material material{3690.0, 1e3, 1e-2, 0.0};  // rho_S, k_nS, k_sS, mu (paper, Sects. 3.1-3.3)
};

enum class VoidInsertion { start, after_growth };

struct VoidSpec {
  std::int64_t count = 2000;   // N_V (paper, Fig. 1)
  double start_q = 0.005;      // r_V0 / r_S (paper)
  Material material{369.0, 1e2, 1e-2, 0.0};  // rho_V, k_nV, k_sV, mu (paper)
  VoidInsertion insert = VoidInsertion::start;  // ours: the paper places both sets together
};

// How a relaxation ends. Lengths are in t0 = sqrt(m_S / k_nS) (m_S at r_S), not in steps.
struct RelaxationSpec {
  enum class Mode { adaptive, fixed } mode = Mode::adaptive;
  double length = 100.0;      // t0; the whole relaxation in `fixed` mode
  double tol_F = 1e-3;        // stop when the unbalanced-force ratio is below this (ours)
  double tol_delta = 1e-4;    // ... or when no overlap exceeds tol_delta r_S (ours)
  double min_length = 0.0;    // t0, never stop before this
  double cap = 500.0;         // t0, give up here and flag the cycle (ours)
  double check_every = 5.0;   // t0 between convergence checks (ours)
};

struct GrowthSpec {
  int steps = 10;  // m (paper)
  // Growth relaxes a cooling granular gas (collisions under local damping decay slowly):
  // the cap is long, most steps stop well before it.
  RelaxationSpec relaxation{RelaxationSpec::Mode::adaptive, 100.0, 1e-3, 1e-4, 0.0, 5000.0, 5.0};
};

struct ExpansionSpec {
  double increment_q = 0.0;   // r_S per cycle; 0 = start_q (paper: r_V0 per cycle)
  double q_max = 3.0;         // stop when q reaches this (ours)
  // Stop once q is `energy_q_past` beyond the cycle where E / (N k_nS r_S^2) first exceeded
  // `energy_threshold` (N = N_S + N_V): the curve then reaches the same distance past the
  // inflection at every increment. threshold <= 0 disables the rule. (ours)
  double energy_threshold = 1e-4;
  double energy_q_past = 0.1;
  // A fixed 1e4 t0 per cycle: where q_i and Phi_T,i of Fig. 1's case stop moving (unchanged at
  // 3e4 t0; the adaptive rule stops within ~100 t0 and places Phi_T,i 0.07 low), the knee of
  // the error-against-run-time study (results/error-vs-runtime/, docs/error-vs-runtime.md).
  RelaxationSpec relaxation{RelaxationSpec::Mode::fixed, 1e4, 1e-3, 1e-4, 0.0, 500.0, 5.0};
};

struct SnapshotSpec {
  std::vector<double> q;      // write full snapshots when q first reaches each value
  bool at_inflection = true;  // write the structure at the estimated inflection after the run
};

struct RecordSpec {
  double cn_epsilon = 0.01;   // eps of the CN cut-off (1 + eps) 2 r_S (paper)
  bool positions = true;      // structural positions before each increase, positions.bin
  SnapshotSpec snapshots;
};

struct Scene {
  std::string description;
  StructuralSpec structural;
  VoidSpec voids;
  vem::dem::DampingKind damping = vem::dem::DampingKind::local;  // paper
  double damping_coefficient = 0.7;  // local: d (paper); viscous: zeta (ours: 0.5 when omitted)
  vem::dem::FireParams fire;         // kind "fire": Bitzek et al. 2006 (dem/stepper.hpp)
  vem::dem::InertiaKind inertia = vem::dem::InertiaKind::floor;  // ours
  double inertia_floor_q = 1.0;      // floor radius / r_S (ours)
  double dt_safety = 1.0;            // ours
  double coordination_bound = 12.0;  // z of the time-step rule (ours)
  double skin = 0.1;                 // Verlet skin / r_S (ours)
  GrowthSpec growth;
  ExpansionSpec expansion;
  std::uint64_t seed = 1;
  RecordSpec record;
  int checkpoint_every = 10;         // cycles
  double blowup_energy = 1.0;        // kinetic energy bound, in N k_nS r_S^2 (ours)
  int placement_tries = 10000;       // per particle

  // Derived.
  double box_edge() const;               // Eq. 6, m
  double increment() const { return expansion.increment_q > 0 ? expansion.increment_q : voids.start_q; }
  double t0() const;                     // s, sqrt(m_S / k_nS) with m_S at r_S
};

// The engine configuration of a scene: species 0 structural, 1 voids; every length in SI.
vem::dem::EngineConfig engine_config(const Scene& scene);

}  // namespace vem::protocol
