#pragma once
// Where one step's time goes in a given state: each part of a frictionless step timed on its
// own, on a copy of the system's state and with the threads the caller set, through the very
// kernels the stepper calls (subnormals flushed, as the stepper has them):
//   build    NeighborList::build (one rebuild of the half list and its force shares);
//   forces   compute_forces (the pair pass);
//   update   integrate with the system's damping (leapfrog, largest speed; without the kinetic
//            energy, which the stepper sums at one step in kEnergyEvery);
//   measure  NeighborList::displacement (one measurement of the rebuild rule);
//   shares   compute_forces_shares_in_turn: on a team of several, the force pass's shares run
//            one after another by one thread (what the split costs in work, without the
//            parallelism); 0 where the list does not split.
// Each is run `repeats` times and its fastest run kept: on a shared machine the fastest is the
// one least disturbed. A step costs forces + update, plus a build and a measurement as often as a
// run does them; `vem bench` prints that sum beside the step it timed, so the parts can be read
// as shares of the bench's own state without the state preparation a profile also samples.
#include "dem/system.hpp"

namespace vem::bench {

struct PhaseTimes {
  // ns per particle for one call of each part.
  double build_ns = 0.0, forces_ns = 0.0, update_ns = 0.0, measure_ns = 0.0, shares_in_turn_ns = 0.0;
  // ns per particle-step at `builds` and `measurements` per step.
  double step_ns(double builds, double measurements) const {
    return forces_ns + update_ns + builds * build_ns + measurements * measure_ns;
  }
};

// Requires a frictionless system with local, viscous or no damping (throws otherwise).
PhaseTimes time_phases(const vem::dem::System& sys, int repeats);

}  // namespace vem::bench
