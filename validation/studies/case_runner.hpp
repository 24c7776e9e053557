#pragma once
// Runs a list of cases across the cores, each as its own `vem run` process (one thread each by
// default), caching every finished case in a folder named by the hash of its resolved scene AND
// the engine's build identity: a rerun recomputes only what changed, an engine change
// invalidates, and a case interrupted half-way resumes from its checkpoint.
#include <functional>
#include <string>
#include <vector>

#include "cycle_record.hpp"
#include "study.hpp"

namespace vem::studies {

struct RunnerOptions {
  std::string cache_dir = "runs/cases";
  int jobs = 2;              // cases at once
  int threads_per_case = 1;
  std::string vem_binary;    // the `vem` executable to start
  std::string engine_id;     // build identity (vem::build_engine_id())
  std::function<void(const std::string&)> log;
  // Go on when a case fails and return it marked (its reason from its log) instead of throwing.
  bool keep_going = false;
};

struct CaseResult {
  Case c;
  std::string dir;
  bool cached = false;
  double wall_time = 0.0;  // s, of the run itself (cumulative over resumes)
  std::vector<vem::protocol::CycleRecord> curve;
  bool failed = false;
  std::string failure;  // the run's last message (its vem.log)
};

// Throws std::runtime_error naming the failed cases (their folders keep log and checkpoint),
// unless options.keep_going.
std::vector<CaseResult> run_cases(const std::vector<Case>& cases, const RunnerOptions& options);

std::string case_dir(const Case& c, const RunnerOptions& options);
// True when a run folder holds a finished run: run.json says so and curve.json is there.
bool folder_holds_finished_run(const std::string& dir);
// True when the case's folder holds a finished run (its result can be read without running).
bool case_finished(const Case& c, const RunnerOptions& options);
// How far an unfinished run folder got, for a report of runs that are not there yet.
struct RunProgress {
  bool started = false;         // the folder exists
  bool checkpoint = false;      // it holds a checkpoint to resume from
  std::size_t cycles = 0;       // rows of its curve.csv
  std::size_t last_cycle = 0;   // the cycle of its last row (row 0 is cycle 0, after growth)
  double q = 0.0;               // of the last row
};
RunProgress run_progress(const std::string& dir);
// Rough cost still to run of a case in `dir` (particles x steps): all of it for a fresh run or
// one still growing (growth has no checkpoint), the expansion from its last cycle's q to q_max
// for one that resumes from a checkpoint.
double remaining_cost(const Case& c, const std::string& dir);
// The cases run_cases starts, in its order: one per distinct folder, finished ones left out,
// the largest remaining cost first.
std::vector<std::size_t> schedule(const std::vector<Case>& cases, const RunnerOptions& options);
// The finished run of a case (curve, wall time) without running anything; failed = true with
// failure "not run yet" when the case has no finished run.
CaseResult cached_result(const Case& c, const RunnerOptions& options);
std::vector<vem::protocol::CycleRecord> read_curve_json(const std::string& path);

}  // namespace vem::studies
