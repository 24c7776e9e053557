#pragma once
// Relaxation after an increase: damped dynamics until the structure is in equilibrium.
//
// Adaptive mode checks every `check_every` t0 (t0 = sqrt(m_S / k_nS)) and stops when
//   - the unbalanced-force ratio is below tol_F (and there are contacts): "balanced", or
//   - no contact carries an overlap above tol_delta r_S: "unstressed" (nothing pushes: under
//     local damping free particles never come to rest, so kinetic energy cannot be the test), or
//   - the mean strain plus kinetic energy per particle is below the elastic energy of one contact
//     at tol_delta, E + KE <= N k_nS (tol_delta r_S)^2 / 2: "quiet" (a cooling granular gas of N
//     particles always has a few collisions in progress somewhere, so "unstressed" gets ever
//     harder with N; this rule is its N-independent form: collision overlaps ~ tol_delta r_S), or
//   - the cap is reached: "cap", flagged in the curve.
// Fixed mode runs `length` t0 and stops: "fixed".
#include <cstdint>
#include <string>

#include "dem/observables.hpp"
#include "dem/system.hpp"
#include "scene.hpp"

namespace vem::protocol {

struct RelaxationOutcome {
  std::uint64_t steps = 0;
  double t0_spent = 0.0;
  bool cap_hit = false;
  std::string stop;
  vem::dem::ContactSummary summary;  // of the final state
};

RelaxationOutcome relax(vem::dem::System& system, const RelaxationSpec& spec, double t0,
                        double r_s, double k_ns);

// The "quiet" rule's energy, J: N k_nS (tol_delta r_S)^2 / 2 for the system's N particles.
double quiet_energy(const vem::dem::System& system, const RelaxationSpec& spec, double r_s, double k_ns);

}  // namespace vem::protocol
