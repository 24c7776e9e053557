#pragma once
// Writing results/error-vs-runtime/: REPORT.md (provenance, per base and sweep the table of
// values, errors and run time, the knee, the extrapolations), table.csv, values.json, and per
// base a log-log plot of |error| against run time with the seed-to-seed band.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "error_table.hpp"

namespace vem::convergence {

struct ReportProvenance {
  std::string command, commit, engine_id, compiler, machine, date, preset, study_file, note;
  double wall_time = 0.0;   // s, of all runs (cumulative over resumes)
  std::size_t runs = 0, cached = 0;
};

std::string table_csv(const std::vector<BaseResult>& bases);
nlohmann::json values_json(const ReportProvenance& p, const std::vector<BaseResult>& bases);
std::string report_markdown(const ReportProvenance& p, const std::vector<BaseResult>& bases);
// Writes DIR/<base>/<sweep>.dat and plot.gp and renders plot.svg/plot.png; returns notes on
// failures (gnuplot missing or failing), empty when all plots were written.
std::vector<std::string> write_plots(const std::string& dir, const std::vector<BaseResult>& bases);

}  // namespace vem::convergence
