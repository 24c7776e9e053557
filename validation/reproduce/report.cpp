#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "format.hpp"

namespace vem::reproduce {

namespace fs = std::filesystem;

namespace {

std::string g(double x, int digits = 4) { return vem::studies::format_g(x, digits); }

std::string duration(double s) {
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.2f h", s / 3600);
  return b;
}

}  // namespace

std::string write_figure(const std::string& dir, const FigureResult& f) {
  const fs::path d = fs::path(dir) / f.figure;
  fs::create_directories(d);
  for (const auto& [name, text] : f.tables) std::ofstream(d / name) << text;
  fs::remove_all(d / "snapshots");  // a former run's structures must not stay beside this one's
  for (const auto& [name, from] : f.copies) {
    fs::create_directories((d / name).parent_path());
    fs::copy_file(from, d / name, fs::copy_options::overwrite_existing);
  }
  if (f.gnuplot.empty()) return "no plot";
  std::ofstream(d / "plot.gp") << "# " << f.figure << ": " << f.caption << "\n"
                               << "set terminal svg size 900,600 dynamic enhanced\nset output 'plot.svg'\n"
                               << f.gnuplot << "set terminal pngcairo size 900,600 enhanced\nset output 'plot.png'\nreplot\n";
  const std::string cmd = "cd '" + d.string() + "' && gnuplot plot.gp > gnuplot.log 2>&1";
  if (std::system(cmd.c_str()) != 0) return "gnuplot failed (see " + (d / "gnuplot.log").string() + ")";
  fs::remove(d / "gnuplot.log");
  return "";
}

void write_report(const std::string& path, const Provenance& p, const PublishedValues& published,
                  const std::vector<FigureResult>& figures) {
  std::ostringstream o;
  o << "# Reproduction of Schenker et al. 2009: `" << p.preset << "` preset\n\n"
    << "- command: `" << p.command << "`\n- commit: " << p.commit << " (engine " << p.engine_id << ", " << p.compiler
    << ")\n";
  if (!p.runs_engine_id.empty())
    o << "- engine of the runs: " << p.runs_engine_id << " (commit " << (p.runs_commits.empty() ? "?" : p.runs_commits)
      << "), read from the cache as they are; the analysis and this report are this commit's (engine " << p.engine_id
      << ")\n";
  o << "- machine: " << p.machine << "\n- date: " << p.date << "\n- runs: " << p.runs_total << " (" << p.runs_cached
    << " from the cache); total run time of the runs " << duration(p.wall_time) << "\n- wall time of the command: "
    << duration(p.command_wall_time) << " (" << p.jobs << " case(s) at once, " << p.threads_per_case
    << " thread(s) each; runs taken from the cache cost no time here)\n- published values: "
    << published.source << "\n- tolerance: " << published.tolerance_rule << "\n\n";
  o << "Every number below was produced by the command above; the per-figure folders hold the data (CSV) and the "
       "plots (plot.svg, plot.png) in the paper's axes with the published fit beside the reproduced points.\n\n";
  if (!p.missing.empty()) {
    o << "## Not in this report\n\nThe preset's other figures (run them with `vem reproduce-paper --preset " << p.preset
      << "`, or `--only` with their names). Estimates come from this report's own runs";
    if (p.steps_per_run > 0 && p.particle_steps_per_s > 0)
      o << ": " << g(p.steps_per_run, 3) << " steps per run and " << g(p.particle_steps_per_s, 3)
        << " particle-steps/s per run; the number of cycles differs from run to run, so they are rough";
    else
      o << " (none here: no estimate)";
    o << ".\n\n| figure | runs | already cached | particle-runs to go | estimated particle-steps | estimated run time (one run at a time) |\n"
         "|---|---|---|---|---|---|\n";
    for (const auto& m : p.missing) {
      if (!m.uses.empty()) {
        std::string u;
        for (const auto& x : m.uses) u += (u.empty() ? "" : ", ") + x;
        o << "| " << m.figure << " | derived from " << u << " | - | - | - | - |\n";
        continue;
      }
      const double ps = m.particle_runs * p.steps_per_run;
      o << "| " << m.figure << " | " << m.runs << " | " << m.finished << " | " << g(m.particle_runs, 6) << " | "
        << (ps > 0 ? g(ps, 2) : std::string("-")) << " | "
        << (ps > 0 && p.particle_steps_per_s > 0 ? duration(ps / p.particle_steps_per_s) : std::string("-")) << " |\n";
    }
    o << "\n";
  }
  if (!p.failed_runs.empty()) {
    o << "## Runs that stopped before the end\n\nThese runs did not finish (their figures use the others). Each line is "
         "the run's own diagnostic, or, for the runs of another engine (`--runs-engine`), how far that engine got.\n\n";
    for (const auto& f : p.failed_runs) o << "- " << f << "\n";
    o << "\n";
  }
  o << "## Published values against the reproduction\n\n"
    << "| figure | quantity | where | published | reproduced | deviation (combined sigma) | within tolerance | run time |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : figures)
    for (const auto& c : f.comparisons) {
      const auto& pub = published.at(c.id);
      o << "| " << f.figure << " | " << pub.quantity << " | " << pub.where << " | " << g(c.published)
        << (c.published_error > 0 ? " +- " + g(c.published_error, 2) : "") << " | " << g(c.value)
        << (std::isfinite(c.uncertainty) ? " +- " + g(c.uncertainty, 2) : "") << " | " << g(c.deviation_sigma, 3)
        << " | " << (c.pass ? "yes" : "**no**") << " | " << duration(f.run_time) << " |\n";
    }
  o << "\n## Published laws (CI guards these)\n\n| figure | law | holds | measured |\n|---|---|---|---|\n";
  for (const auto& f : figures)
    for (const auto& l : f.laws)
      o << "| " << f.figure << " | " << l.name << " | " << (l.pass ? "yes" : "**no**") << " | " << l.detail << " |\n";
  o << "\n## Where the paper contradicts itself\n\n";
  for (const auto& c : published.contradictions) o << "- " << c.text << "\n";
  bool said = false;
  for (const auto& f : figures)
    for (const auto& n : f.notes)
      if (n.rfind("Eq. 3 vs Eq. 8", 0) == 0) {
        o << "- Reproduced: " << n << "\n";
        said = true;
      }
  if (!said) o << "- (fig8 was not part of this report: the Eq. 3 / Eq. 8 question is answered there.)\n";
  for (const auto& f : figures) {
    o << "\n## " << f.figure << "\n\n" << f.caption << "\n\n";
    o << "Runs: " << f.runs << ", run time " << duration(f.run_time) << ". Data and plot: `" << f.figure << "/`.\n\n";
    if (!f.gnuplot.empty()) o << "![" << f.figure << "](" << f.figure << "/plot.png)\n\n";
    for (const auto& n : f.notes) o << "- " << n << "\n";
  }
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << o.str();
}

nlohmann::json values_json(const Provenance& p, const std::vector<FigureResult>& figures) {
  nlohmann::json j;
  j["preset"] = p.preset;
  j["commit"] = p.commit;
  j["engine_id"] = p.engine_id;
  if (!p.runs_engine_id.empty()) j["runs_engine_id"] = p.runs_engine_id;
  j["comparisons"] = nlohmann::json::array();
  j["laws"] = nlohmann::json::array();
  for (const auto& f : figures) {
    for (const auto& c : f.comparisons)
      j["comparisons"].push_back({{"figure", f.figure}, {"id", c.id}, {"value", c.value},
                                  {"uncertainty", std::isfinite(c.uncertainty) ? c.uncertainty : -1.0},
                                  {"deviation_sigma", std::isfinite(c.deviation_sigma) ? c.deviation_sigma : 1e300},
                                  {"pass", c.pass}, {"note", c.note}});
    for (const auto& l : f.laws) j["laws"].push_back({{"figure", f.figure}, {"law", l.name}, {"pass", l.pass}, {"detail", l.detail}});
  }
  return j;
}

std::vector<std::string> drift(const nlohmann::json& reference, const nlohmann::json& now, double sigma) {
  std::vector<std::string> out;
  std::map<std::string, nlohmann::json> ref;
  for (const auto& c : reference.at("comparisons")) ref[c.at("figure").get<std::string>() + "/" + c.at("id").get<std::string>()] = c;
  for (const auto& c : now.at("comparisons")) {
    const std::string key = c.at("figure").get<std::string>() + "/" + c.at("id").get<std::string>();
    const auto it = ref.find(key);
    if (it == ref.end()) continue;
    const double a = it->second.at("value"), b = c.at("value");
    const double ua = std::max(0.0, it->second.at("uncertainty").get<double>()), ub = std::max(0.0, c.at("uncertainty").get<double>());
    const double u = std::sqrt(ua * ua + ub * ub);
    if (!(std::abs(a - b) <= sigma * u) && a != b)
      out.push_back(key + ": " + g(b) + " now, " + g(a) + " in the reference (combined uncertainty " + g(u, 2) + ")");
  }
  return out;
}

}  // namespace vem::reproduce
