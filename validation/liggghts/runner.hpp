#pragma once
// Running LIGGGHTS on a deck folder, on 1 rank or K MPI ranks, and reading what it wrote.
//
// The command, run in the deck folder:
//   stdbuf -o0 -e0 [mpirun --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1 -np K]
//          liggghts -in in.vem
//          -log log.liggghts -echo none > stdout.txt 2> stderr.txt
// (unbuffered: under MPI an error message is otherwise lost when stdout goes to a file).
// A failure (non-zero exit, an ERROR line, lost atoms, a missing completion marker) throws
// LiggghtsError naming the deck, the log and the first ERROR line; nothing is deleted.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/box.hpp"
#include "dem/vec3.hpp"

namespace vem::liggghts {

struct LiggghtsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Path of `liggghts` on PATH (empty when absent); the same for `mpirun`.
std::string find_liggghts();
std::string find_mpirun();

struct RunRequest {
  std::string dir;                 // the deck folder (the working directory of the run)
  std::string input = "in.vem";    // relative to dir
  int ranks = 1;                   // > 1: through mpirun
  std::string completion_marker;   // a line the deck prints at its end ("" = not checked)
  bool yield_when_idle = true;     // MPI: --mca mpi_yield_when_idle 1 (shared machines; off on dedicated nodes)
};

// One `run` command's end-of-run statistics, from the log.
struct RunStats {
  double loop_time = 0.0;              // s, its "Loop time of" (time stepping only)
  std::uint64_t steps = 0;             // the steps of that line
  std::uint64_t neighbor_builds = 0;   // "Neighbor list builds =" (the set-up's build not counted)
  std::uint64_t dangerous_builds = 0;  // "Dangerous builds ="
  double neighbors_per_atom = 0.0;     // "Ave neighs/atom =" (pairs held once: a half list)
  double memory_mbytes_per_rank = 0.0; // "Memory usage per processor =" (MiB, its estimate of its arrays)
};

struct RunOutcome {
  double wall_time = 0.0;      // s, the whole process (start-up included)
  std::vector<RunStats> runs;  // each `run` of the deck, in order
  std::string log;             // path of log.liggghts
  double loop_time() const;    // s, the sum of the runs' loop times
  std::uint64_t steps() const; // the sum of their steps
};

RunOutcome run_liggghts(const RunRequest& request);

// The timing and statistics lines of a LIGGGHTS log (RunOutcome's runs). A run's block opens at its "Memory usage per processor" line (printed at its set-up) or
// at a second "Loop time of" line; lines it does not know are skipped.
RunOutcome summarize_log(const std::vector<std::string>& lines);

// A LIGGGHTS custom dump (one snapshot): the columns named in its ITEM: ATOMS line.
struct Dump {
  std::uint64_t timestep = 0;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // sorted by id when an id column exists
  int column(const std::string& name) const;  // -1 when absent
  std::vector<double> values(const std::string& name) const;  // throws when absent
};

// Reads the first snapshot of a dump file (all of them when `all` is set: see read_dumps).
Dump read_dump(const std::string& path);
std::vector<Dump> read_dumps(const std::string& path);

// Positions (x y z columns) of a dump, by ascending id, wrapped into `box`.
std::vector<vem::dem::Vec3> dump_positions(const Dump& dump, const vem::dem::PeriodicBox& box);

}  // namespace vem::liggghts
