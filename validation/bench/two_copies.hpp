#pragma once
// What this machine gives two threads when they share nothing: two independent copies of one
// system step the same steps at once, each on its own thread (a team of one inside, every kernel
// on it alone, every array its own), against each copy alone. The ratio bounds what any split of
// one system among two threads could give here: `vem bench` prints it beside the engine's own
// two-thread figure, so a shortfall can be told apart from the machine's (two hardware threads
// that share a core, a memory bus, or a host that runs something else beside them).
#include <cstdint>

#include "dem/system.hpp"

namespace vem::bench {

struct TwoCopies {
  double alone_ns = 0.0;     // ns per particle-step, one copy with the other thread idle (mean of the two)
  double together_ns = 0.0;  // ns per particle-step, the slower of the two copies running at once
  bool same_end = false;     // every run of the copies ended in the same kinetic energy, bit for bit
  double end_kinetic_energy = 0.0;  // J, the first run's at its last step
  // The most two threads could give over one: two particle-steps in the time of the slower copy,
  // against one copy alone.
  double ceiling() const { return 2.0 * alone_ns / together_ns; }
};

// Each timing starts from `state` on a fresh system (so every run steps the same trajectory),
// advances `warmup` steps untimed, then `steps` timed; the fastest of `repeats` is kept. Throws
// std::runtime_error where two threads cannot run at once (a team of one came).
TwoCopies time_two_copies(const vem::dem::EngineConfig& config, const vem::dem::ParticleState& state,
                          std::uint64_t warmup, std::uint64_t steps, int repeats);

}  // namespace vem::bench
