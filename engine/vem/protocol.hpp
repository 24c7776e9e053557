#pragma once
// The Void Expansion Method (Schenker et al. 2009, Sect. 2.2), driving the DEM system between
// steps:
//   1. box edge from Eq. 6; N_S structural particles placed at random without overlap at radius
//      r_S/(m+1) (and the N_V voids at r_V0, when they are inserted at the start);
//   2. m growth steps: each adds r_S/(m+1) to the structural radius, then relaxes;
//   3. (voids inserted now when `after_growth`);
//   4. expansion cycles: record the state at q (CN, energies, ...), store the structural
//      positions, add the increment to the void radius, relax; until a stop rule fires.
// A run lives in a folder: curve.csv/.json, run.json (provenance), positions.bin, snapshots/,
// and checkpoint.bin every few cycles (atomic), from which `resume` continues bit-identically.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cycle_record.hpp"
#include "inflection_estimate.hpp"
#include "scene.hpp"

namespace vem::protocol {

struct BuildInfo {
  std::string commit;
  std::string version;
  std::string compiler;
};

struct Progress {
  std::string phase;  // "growth" or "expansion"
  int step = 0;       // growth step or expansion cycle
  double q = 0.0, cn = 0.0;
  double steps_per_second = 0.0;
  double eta_seconds = -1.0;  // < 0 when unknown
  bool cap_hit = false;
};

struct RunOptions {
  std::string dir;
  bool resume = false;  // continue from the folder's checkpoint
  bool force = false;   // overwrite a finished or unfinished run in the folder
  int threads = 1;
  std::string scene_file;
  std::string command_line;
  BuildInfo build;
  std::vector<std::string> warnings;  // from parsing, copied into run.json
  std::function<void(const Progress&)> progress;
  std::function<void(const std::string&)> log;  // plain messages (resume, snapshots, ...)
};

struct RunResult {
  std::vector<CycleRecord> curve;
  InflectionEstimate inflection;
  std::string stop_reason;
  double wall_time = 0.0;  // s, cumulative over resumes
  std::uint64_t total_steps = 0;
  // This invocation's steps and neighbour-list builds (a resume counts from its checkpoint):
  // how often a real run rebuilds.
  std::uint64_t invocation_steps = 0, list_builds = 0;
  bool resumed = false;
};

// Throws InputError for a folder that cannot be used, and RunFailure (a checkpoint saved) when
// the engine refuses to go on (minimum image, blow-up, stressed structure after growth).
struct RunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

RunResult run_scene(const Scene& scene, const RunOptions& options);

}  // namespace vem::protocol
