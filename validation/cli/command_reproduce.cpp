// `vem reproduce-paper [--preset ci|paper] [--only figN,...]`: runs the studies' cases (cached,
// across the cores), derives every figure, and writes results/<preset>/: per figure the data,
// the plot, and REPORT.md with every published number against its reproduction.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "build_info.hpp"
#include "case_runner.hpp"
#include "crossengine.hpp"
#include "figure.hpp"
#include "json_reader.hpp"
#include "machine_info.hpp"
#include "report.hpp"
#include "cli_support.hpp"
#include "validation_commands.hpp"

namespace vem::cli {

namespace fs = std::filesystem;

namespace {

struct ReproduceArgs {
  std::string preset = "ci";
  std::vector<std::string> only;
  std::string cache = "runs/cases";
  std::string out;        // default results/<preset>
  std::string reference;  // default <out>/values.json as committed
  std::string studies = "studies";
  std::string published = "validation/published/paper_values.json";
  int jobs = 0;
  std::size_t resamples = 400;
  bool check = false;
  std::string crossengine_work = "runs/crossengine";
  std::string runs_engine;  // derive from the cached runs of this engine id instead of running
};


int run(const ReproduceArgs& a, const std::string& command_line) {
  return guarded([&] {
    const auto started = std::chrono::steady_clock::now();
    const std::string out = a.out.empty() ? "results/" + a.preset : a.out;
    const std::string reference_path = a.reference.empty() ? out + "/values.json" : a.reference;
    nlohmann::json reference;
    if (a.check) {
      std::ifstream in(reference_path);
      if (!in) throw vem::protocol::InputError(reference_path + ": no reference values to check against");
      reference = nlohmann::json::parse(in);
    }
    // Studies, in figure order; the selection plus what it uses.
    std::map<std::string, vem::studies::StudySpec> studies;
    for (const auto& e : fs::directory_iterator(a.studies))
      if (e.path().extension() == ".json" && (e.path().filename().string().rfind("fig", 0) == 0 ||
                                               e.path().filename() == "crossengine.json")) {
        auto s = vem::studies::load_study(e.path().string());
        studies[s.figure] = s;
      }
    std::vector<std::string> selected = a.only;
    if (selected.empty())
      for (const auto& [fig, s] : studies) selected.push_back(fig);
    std::set<std::string> needed;
    for (const auto& fig : selected) {
      if (!studies.count(fig)) throw vem::protocol::InputError("--only: no study " + fig + " in " + a.studies);
      needed.insert(fig);
      for (const auto& u : studies[fig].uses) needed.insert(u);
    }
    std::vector<vem::studies::Case> cases;
    for (const auto& fig : needed) {
      if (!studies.count(fig)) throw vem::protocol::InputError(fig + " is used but has no study file");
      if (studies[fig].derive == "crossengine") continue;  // runs both engines itself, below
      for (auto& c : vem::studies::expand_cases(studies[fig], a.preset)) cases.push_back(c);
    }
    // A failed case is a result: reported, and the figures use the rest.
    auto o = runner_options(a.cache, a.jobs, true);
    std::vector<vem::studies::CaseResult> results;
    if (a.runs_engine.empty()) {
      results = vem::studies::run_cases(cases, o);
    } else {
      // Another engine's runs, read as they are: this binary cannot add to them (it is not that
      // engine), so a case that engine has not finished is reported as missing.
      if (a.runs_engine.size() != 16 || a.runs_engine.find_first_not_of("0123456789abcdef") != std::string::npos)
        throw vem::protocol::InputError("--runs-engine: expected an engine id of 16 hex digits (a run folder's "
                                        "suffix, or `engine` in a run.json), got '" + a.runs_engine + "'");
      for (const auto& fig : needed)
        if (studies[fig].derive == "crossengine")
          throw vem::protocol::InputError("--runs-engine: " + fig + " runs both engines itself; leave it out with --only");
      o.engine_id = a.runs_engine;
      for (const auto& c : cases) {
        auto r = vem::studies::cached_result(c, o);
        if (r.failed) {
          const auto p = vem::studies::run_progress(r.dir);
          char at[96];
          std::snprintf(at, sizeof at, "at cycle %zu (q %.4f), resumable from its checkpoint", p.last_cycle, p.q);
          const std::string how = p.checkpoint ? std::string(at)
                                  : p.started  ? std::string("started, still in its growth steps (no checkpoint)")
                                               : std::string("not run");
          r.failure = "not finished by engine " + a.runs_engine + " in " + a.cache + ": " + how +
                      " (go on with that engine's binary: vem study studies/" + c.figure + ".json --preset " + a.preset +
                      ")";
        }
        results.push_back(std::move(r));
      }
    }
    vem::reproduce::ResultsByFigure by_figure;
    std::size_t cached = 0;
    std::set<std::string> dirs;
    double wall = 0;
    std::vector<std::string> failed_runs;
    for (const auto& r : results) {
      if (r.failed) {
        failed_runs.push_back(r.c.figure + " " + r.c.label + ": " + r.failure);
        continue;
      }
      by_figure[r.c.figure].push_back(r);
      if (dirs.insert(r.dir).second) {
        wall += r.wall_time;
        cached += r.cached;
      }
    }
    const auto published = vem::reproduce::load_published(a.published);
    vem::reproduce::DeriveOptions dopt;
    dopt.resamples = a.resamples;
    std::vector<vem::reproduce::FigureResult> figures;
    for (const auto& fig : selected) {
      std::cerr << "deriving " << fig << " ...\n";
      if (studies[fig].derive == "crossengine") {
        vem::reproduce::CrossengineOptions co;
        co.work_dir = a.crossengine_work;
        figures.push_back(vem::reproduce::derive_crossengine(studies[fig], a.preset, published, co));
        wall += figures.back().run_time;
      } else {
        figures.push_back(vem::reproduce::derive_figure(studies[fig], by_figure, published, dopt));
      }
      const std::string note = vem::reproduce::write_figure(out, figures.back());
      if (!note.empty()) std::cerr << fig << ": " << note << "\n";
    }
    vem::reproduce::Provenance p;
    p.command = command_line;
    p.commit = build_commit();
    p.engine_id = build_engine_id();
    p.runs_engine_id = a.runs_engine;
    if (!a.runs_engine.empty()) {  // the commits that made them, from each run's run.json
      std::set<std::string> commits;
      for (const auto& r : results) {
        if (r.failed) continue;
        std::ifstream in(r.dir + "/run.json");
        if (in) commits.insert(nlohmann::json::parse(in).value("git_commit", std::string("?")));
      }
      for (const auto& c : commits) p.runs_commits += (p.runs_commits.empty() ? "" : ", ") + c;
    }
    p.compiler = build_compiler();
    p.machine = vem::protocol::machine_description();
    p.date = utc_minute();
    p.preset = a.preset;
    p.wall_time = wall;
    p.command_wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    p.jobs = o.jobs;
    p.threads_per_case = o.threads_per_case;
    p.runs_total = dirs.size();
    for (const auto& f : figures)
      if (f.derive == "crossengine") p.runs_total += f.runs;
    p.runs_cached = cached;
    p.failed_runs = failed_runs;
    {  // this report's runs: steps per run and one run's speed, for the estimate of what is missing
      double steps = 0, particle_steps = 0, run_time = 0;
      std::size_t n_runs = 0;
      std::set<std::string> seen;
      for (const auto& r : results) {
        if (r.failed || !seen.insert(r.dir).second) continue;
        double s = 0;
        for (const auto& row : r.curve) s += static_cast<double>(row.steps);
        steps += s;
        particle_steps += s * static_cast<double>(r.c.scene.structural.count + r.c.scene.voids.count);
        run_time += r.wall_time;
        ++n_runs;
      }
      if (n_runs && run_time > 0) {
        p.steps_per_run = steps / static_cast<double>(n_runs);
        p.particle_steps_per_s = particle_steps / run_time;
      }
    }
    for (const auto& [fig, s] : studies) {
      if (needed.count(fig) || s.derive == "crossengine") continue;
      vem::reproduce::MissingFigure m;
      m.figure = fig;
      m.uses = s.uses;
      if (m.uses.empty())
        for (const auto& c : vem::studies::expand_cases(s, a.preset)) {
          ++m.runs;
          if (vem::studies::case_finished(c, o)) ++m.finished;
          else m.particle_runs += static_cast<double>(c.scene.structural.count + c.scene.voids.count);
        }
      p.missing.push_back(m);
    }
    vem::reproduce::write_report(out + "/REPORT.md", p, published, figures);
    const auto values = vem::reproduce::values_json(p, figures);
    std::ofstream(out + "/values.json") << values.dump(2) << "\n";

    // Summary on stdout.
    int failed_laws = 0;
    for (const auto& f : figures) {
      for (const auto& c : f.comparisons)
        std::printf("%-5s %-22s published %-10.4g reproduced %-10.4g +- %-8.2g (%+.2f sigma) %s\n", f.figure.c_str(),
                    c.id.c_str(), c.published, c.value, c.uncertainty, c.deviation_sigma, c.pass ? "" : "  outside tolerance");
      for (const auto& l : f.laws) {
        std::printf("%-5s law: %s: %s (%s)\n", f.figure.c_str(), l.name.c_str(), l.pass ? "holds" : "BROKEN", l.detail.c_str());
        failed_laws += !l.pass;
      }
    }
    for (const auto& f : failed_runs) std::printf("failed run: %s\n", f.c_str());
    std::printf("written %s/REPORT.md and %s/values.json\n", out.c_str(), out.c_str());
    if (a.check) {
      const auto drifts = vem::reproduce::drift(reference, values, 3.0);
      for (const auto& d : drifts) std::printf("drift: %s\n", d.c_str());
      if (failed_laws || !drifts.empty() || !failed_runs.empty()) {
        std::printf("check FAILED: %d broken law(s), %zu drifted value(s), %zu failed run(s)\n", failed_laws,
                    drifts.size(), failed_runs.size());
        return 4;
      }
      std::printf("check passed: every law holds, no value drifted beyond 3 combined sigma from %s\n", reference_path.c_str());
    }
    return 0;
  });
}

}  // namespace

Command register_reproduce(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* sub = app.add_subcommand("reproduce-paper", "Regenerate results/<preset>/: every figure, the comparison with the paper, REPORT.md");
  sub->add_option("--preset", args->preset, "ci or paper")->capture_default_str();
  sub->add_option("--runs-engine", args->runs_engine,
                  "Derive from the cached runs of this engine id (16 hex digits) instead of running: a "
                  "campaign of long runs made by one engine, analysed by this build");
  sub->add_option("--only", args->only, "Figures to derive, e.g. fig1,fig2 (their dependencies run too)")->delimiter(',');
  sub->add_option("--cache", args->cache, "Folder of cached case runs")->capture_default_str();
  sub->add_option("-o,--out", args->out, "Output folder (default results/<preset>)");
  sub->add_option("--reference", args->reference, "values.json to check against (default: the output folder's, read before it is rewritten)");
  sub->add_option("--studies", args->studies, "Folder of the study files")->capture_default_str();
  sub->add_option("--published", args->published, "The published values")->capture_default_str();
  sub->add_option("-J,--jobs", args->jobs, "Cases at once (default: the number of cores)");
  sub->add_option("--resamples", args->resamples, "Bootstrap resamples over seeds")->capture_default_str();
  sub->add_option("--crossengine-work", args->crossengine_work, "Folder for the cross-engine runs (LIGGGHTS decks, logs)")->capture_default_str();
  sub->add_flag("--check", args->check, "Exit 4 when a published law breaks or a value drifts from the reference");
  return {sub, [args, command_line] { return run(*args, command_line); }};
}

}  // namespace vem::cli
