#pragma once
// The benchmark's prepared states in a file, so that an A/B of two binaries times the very same
// states (`vem bench --save-states FILE`, then `--states FILE` in both): each binary preparing its
// own gives states whose bits differ with the engine, and the A/B then measures that too.
// Native byte order, doubles as they are: positions, velocities, radii and species come back bit
// for bit (masses and forces are the System's to derive, as for a freshly prepared state).
#include <map>
#include <string>

#include "bench_state.hpp"
#include "dem/particles.hpp"

namespace vem::bench {

struct BenchStates {
  BenchScene scene;         // the scene they were prepared in (N_S, N_V, Phi_S, seed, skin)
  std::string prepared_by;  // the version line of the binary that prepared them
  std::map<std::string, vem::dem::ParticleState> states;  // by name ("dense q 1.0", ...)
};

// Writes atomically; throws std::runtime_error naming the file on failure.
void save_bench_states(const std::string& path, const BenchStates& s);

// Throws std::runtime_error naming the file and what is wrong (not such a file, another version,
// truncated, arrays of unequal lengths, a species other than 0 or 1, a count other than the scene's).
BenchStates load_bench_states(const std::string& path);

}  // namespace vem::bench
