#pragma once
// The unchecked frictionless step on a team, part by part, in a run: each thread's moments inside
// forces_and_update_in_shares (dem/shares_step.hpp's StepMark) over consecutive steps, the list
// rebuilt by the stepper's rule between them, against the one-thread step (compute_forces, then
// the update) over the same steps from the same state. Where phase_times.hpp times each part
// alone and at its fastest, this times them where they run: after the update that wrote the
// positions, with the other thread beside them. So it shows what the team's step loses against
// half the one-thread step: the region's start and end, the halo copies, the wait for them, the
// boundary entries (those across two threads evaluated by both), and the imbalance between the
// threads (the wait at the end).
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "dem/system.hpp"

namespace vem::bench {

struct StepParts {
  // One thread of the team, ns per particle-step (the system's particles), summed over the steps.
  struct Share {
    double start_ns = 0.0;     // from the call to the thread's entry into the region
    double export_ns = 0.0;    // its halo copies
    double interior_ns = 0.0;  // its interior entries (and the zeroing of its forces)
    double wait_ns = 0.0;      // at the barrier, for the other threads' copies
    double boundary_ns = 0.0;  // its boundary entries
    double update_ns = 0.0;    // its particles' update
    double end_ns = 0.0;       // from its last mark to the call's return: the others' lag, the join
    std::size_t interior_entries = 0, boundary_entries = 0;  // at the last build
  };
  std::vector<Share> shares;        // by thread
  double team_step_ns = 0.0;        // the whole call on the team
  double one_forces_ns = 0.0;       // one thread: compute_forces
  double one_update_ns = 0.0;       // one thread: integrate<false>
  std::uint64_t steps = 0, builds = 0;  // each run's (the same in both: the same trajectory)
  bool same_end = false;            // both runs ended in the same positions, bit for bit
  // ns, the core round trip (core_round_trip.hpp) just before the runs: where the host had put
  // the two hardware threads, which sets what the halo's lines cost.
  double round_trip_ns = 0.0;
  double one_step_ns() const { return one_forces_ns + one_update_ns; }
};

// `steps` steps from the system's state, on the caller's team and on one thread, `repeats` times
// each (alternating); the faster team run and the faster one-thread run are kept. Requires a
// frictionless system with local, viscous or no damping whose half list splits on the caller's
// team (at least two threads, enough particles for several domains): throws otherwise. The
// caller's thread count is left as it was.
StepParts time_step_parts(const vem::dem::System& sys, std::uint64_t steps, int repeats);

// vem bench's table of the parts, one row per state and thread ("state" names each entry).
std::string step_parts_table(const std::vector<std::pair<std::string, StepParts>>& runs);

}  // namespace vem::bench
