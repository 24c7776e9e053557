// `vem error-vs-runtime [--preset full|ci] [--only SWEEP]`: runs the sweeps of
// studies/error_vs_runtime.json (cached, across the cores; a rerun computes only what is missing
// and an interrupted run resumes), and writes results/error-vs-runtime/ (REPORT.md, table.csv,
// values.json, a plot per base).
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "build_info.hpp"
#include "case_runner.hpp"
#include "error_report.hpp"
#include "json_reader.hpp"
#include "machine_info.hpp"
#include "cli_support.hpp"
#include "validation_commands.hpp"

namespace vem::cli {

namespace fs = std::filesystem;

namespace {

struct ErrorArgs {
  std::string study = "studies/error_vs_runtime.json";
  std::string preset = "full";
  std::string only;
  std::string cache = "runs/cases";
  std::string out;  // default results/error-vs-runtime (full) or results/error-vs-runtime-<preset>
  int jobs = 0;
  std::size_t resamples = 400;
  bool cached_only = false;
};

int run(const ErrorArgs& a, const std::string& command_line) {
  return guarded([&] {
    namespace cv = vem::convergence;
    const auto study = cv::load_sweep_study(a.study);
    const auto settings = cv::expand(study, a.preset, a.only);
    std::vector<vem::studies::Case> cases;
    for (const auto& s : settings) cases.insert(cases.end(), s.cases.begin(), s.cases.end());
    const std::string out = !a.out.empty() ? a.out
                            : a.preset == "full" ? std::string("results/error-vs-runtime")
                                                 : "results/error-vs-runtime-" + a.preset;
    fs::create_directories(out);  // fails now, before any run, when the folder cannot be made
    // A setting that cannot run is itself a result (reported, not fatal).
    const auto o = runner_options(a.cache, a.jobs, true);
    std::vector<vem::studies::CaseResult> results;
    if (a.cached_only) {
      for (const auto& c : cases) results.push_back(vem::studies::cached_result(c, o));
    } else {
      results = vem::studies::run_cases(cases, o);
    }
    const auto bases = cv::analyse(study, a.preset, settings, results, a.resamples);

    cv::ReportProvenance p;
    p.command = command_line;
    p.commit = build_commit();
    p.engine_id = build_engine_id();
    p.compiler = build_compiler();
    p.machine = vem::protocol::machine_description();
    p.date = utc_minute();
    p.preset = a.preset;
    p.study_file = a.study;
    p.note = study.presets.at(a.preset).note;
    std::set<std::string> dirs;
    for (const auto& r : results)
      if (dirs.insert(r.dir).second) {
        p.wall_time += r.wall_time;
        ++p.runs;
        p.cached += r.cached;
      }
    const auto notes = cv::write_plots(out, bases);
    std::ofstream(out + "/REPORT.md") << cv::report_markdown(p, bases);
    std::ofstream(out + "/table.csv") << cv::table_csv(bases);
    std::ofstream(out + "/values.json") << cv::values_json(p, bases).dump(1) << "\n";
    for (const auto& b : bases)
      for (const auto& sw : b.sweeps)
        std::printf("%-14s %-22s knee %-22s default %s\n", b.base.c_str(), sw.sweep.c_str(),
                    sw.knee.empty() ? "(none)" : sw.knee.c_str(),
                    sw.default_label.empty() ? "-" : sw.default_inside_band ? "inside the band" : "OUTSIDE the band");
    for (const auto& n : notes) std::printf("note: %s\n", n.c_str());
    std::printf("written %s/REPORT.md, table.csv, values.json and the plots\n", out.c_str());
    return 0;
  });
}

}  // namespace

Command register_error_vs_runtime(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<ErrorArgs>();
  CLI::App* sub = app.add_subcommand("error-vs-runtime", "Error of q_i, CN_i, slope and Phi_T,i against run time, one numerical knob at a time");
  sub->add_option("--study", args->study, "The sweep study")->capture_default_str();
  sub->add_option("--preset", args->preset, "full or ci")->capture_default_str();
  sub->add_option("--only", args->only, "Run and report only this sweep");
  sub->add_option("--cache", args->cache, "Folder of cached case runs")->capture_default_str();
  sub->add_option("-o,--out", args->out, "Output folder (default results/error-vs-runtime for full, results/error-vs-runtime-<preset> otherwise)");
  sub->add_option("-J,--jobs", args->jobs, "Cases at once (default: the number of cores)");
  sub->add_option("--resamples", args->resamples, "Bootstrap resamples over seeds")->capture_default_str();
  sub->add_flag("--cached-only", args->cached_only, "Run nothing: report what the cache holds (the rest as not run yet)");
  return {sub, [args, command_line] { return run(*args, command_line); }};
}

}  // namespace vem::cli
