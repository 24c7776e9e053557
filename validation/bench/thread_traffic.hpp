#pragma once
// The cache lines one step hands from one thread to another, counted on a model of the step.
//
// Each threaded pass of a frictionless step gives every block of particles to one thread (the
// engine's own split: the list's ForceShares for the forces and for the update of a step that
// sums no kinetic energy; parallel_for_blocks for the update of the others):
//   update (as the force shares on the steps without the kinetic energy, 63 in 64; blocks of
//   1024 on the others): reads F_i; writes x_i, v_i;
//   forces (rows, blocks of 64):   first each thread copies its particles that others read into
//                                  their halos (ForceShares::exports: reads its x, writes the
//                                  reader's halo); then reads x_i and x_j of each interior entry
//                                  of its rows (its own particles) and of each boundary entry
//                                  that names one of its particles, its own particles' from the
//                                  positions and the others' from its halo; writes F of its own
//                                  particles only.
// A line moves between cores when a thread reads a line another thread wrote since this
// thread last held it, or writes a line another thread holds. The model replays the passes in
// this order (thread by thread within a pass) over two steps and counts the second step's moves;
// lines are 64 bytes of arrays taken as 64-byte aligned. It tells how much of the two-thread
// step is waiting for the other core: `vem bench` measures what one round trip costs
// (core_round_trip.hpp).
#include <cstddef>

#include "dem/system.hpp"

namespace vem::bench {

struct ThreadTraffic {
  int threads = 1;
  std::size_t particles = 0;
  std::size_t entries = 0;
  // Entries whose row (pass 1) and partner (the update of x_j) are on different threads.
  std::size_t entries_across = 0;
  // Entries that two threads evaluate (boundary entries across two threads' particles).
  std::size_t entries_twice = 0;
  // Lines moved in one step, by array.
  std::size_t position_lines = 0, force_lines = 0, halo_lines = 0;
  std::size_t lines() const { return position_lines + force_lines + halo_lines; }
};

// The model above for the system's current list and particle order, on `threads` threads
// (1 gives zero moves). Requires a frictionless system (half list).
ThreadTraffic thread_traffic(const vem::dem::System& sys, int threads);

}  // namespace vem::bench
