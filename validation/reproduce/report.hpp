#pragma once
// Writing a figure's folder (tables, gnuplot script, SVG and PNG) and the preset's REPORT.md and
// values.json (the machine-readable comparisons and law checks, the reference for drift checks).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "figure.hpp"

namespace vem::reproduce {

// A figure of the preset that this report leaves out (`--only`), and what running it would take.
struct MissingFigure {
  std::string figure;
  std::vector<std::string> uses;  // derived from these figures' runs (no runs of its own)
  std::size_t runs = 0, finished = 0;  // its cases, and those already in the cache
  double particle_runs = 0.0;          // sum of N_S + N_V over the cases not yet finished
};

struct Provenance {
  std::string command, commit, engine_id, compiler, machine, date, preset;
  std::string runs_engine_id;  // set when the runs were made by another engine (--runs-engine)
  std::string runs_commits;    // the commits that made those runs (their run.json)
  double wall_time = 0.0;          // s, the runs' own run times summed (cached runs: their first run)
  double command_wall_time = 0.0;  // s, this command from start to report, cached runs included
  int jobs = 1, threads_per_case = 1;
  std::size_t runs_total = 0, runs_cached = 0;
  std::vector<std::string> failed_runs;  // figure, case, and why the run stopped
  std::vector<MissingFigure> missing;
  // From this report's own runs, for the estimate of what is missing: mean steps per run and
  // particle-steps per second of one run (0 when there are none).
  double steps_per_run = 0.0, particle_steps_per_s = 0.0;
};

// Writes DIR/<figure>/ (tables, plot.gp, plot.svg, plot.png); returns a note when gnuplot failed.
std::string write_figure(const std::string& dir, const FigureResult& f);

void write_report(const std::string& path, const Provenance& p, const PublishedValues& published,
                  const std::vector<FigureResult>& figures);

nlohmann::json values_json(const Provenance& p, const std::vector<FigureResult>& figures);

// Drift of `now` against `reference` (both values_json): a list of human-readable failures, empty
// when every comparison present in both moved by at most `sigma` combined uncertainties.
std::vector<std::string> drift(const nlohmann::json& reference, const nlohmann::json& now, double sigma);

}  // namespace vem::reproduce
