#include "error_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "format.hpp"

namespace vem::convergence {

namespace fs = std::filesystem;

namespace {

std::string g(double x, int digits = 4) { return vem::studies::format_g(x, digits); }

std::string pm(const Value& v, int digits = 4) {
  if (!std::isfinite(v.value)) return "-";
  return std::isfinite(v.u) ? g(v.value, digits) + " +- " + g(v.u, 2) : g(v.value, digits);
}

nlohmann::json value_json(const Value& v) {
  return {{"value", std::isfinite(v.value) ? nlohmann::json(v.value) : nlohmann::json()},
          {"u", std::isfinite(v.u) ? nlohmann::json(v.u) : nlohmann::json()}};
}

nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

// True when some setting of some sweep of the base has an error (a found inflection and a
// reference that has one).
bool has_errors(const BaseResult& b) {
  for (const auto& sw : b.sweeps)
    for (const auto& s : sw.settings)
      if (s.found && !s.reference && std::isfinite(s.error[0].value)) return true;
  return false;
}

}  // namespace

std::string table_csv(const std::vector<BaseResult>& bases) {
  std::ostringstream o;
  o << "base,sweep,setting,x,reference,default,runs,failed,wall_per_run_s,t0_per_cycle,capped_fraction";
  for (const char* k : kQuantityKeys) o << "," << k << "," << k << "_u," << k << "_seed_sd," << k << "_error," << k << "_error_u";
  o << "\n";
  for (const auto& b : bases)
    for (const auto& sw : b.sweeps)
      for (const auto& s : sw.settings) {
        o << b.base << "," << sw.sweep << ",\"" << s.label << "\"," << (s.x ? g(*s.x, 10) : "") << "," << s.reference
          << "," << s.is_default << "," << s.runs << "," << s.failures.size() << "," << g(s.wall_per_run, 6) << ","
          << g(s.t0_per_cycle, 6) << "," << g(s.cycles_capped_fraction, 4);
        for (std::size_t k = 0; k < kQuantities; ++k)
          o << "," << g(s.q[k].value, 8) << "," << g(s.q[k].u, 4) << "," << g(s.seed_sd[k], 4) << ","
            << g(s.error[k].value, 6) << "," << g(s.error[k].u, 4);
        o << "\n";
      }
  return o.str();
}

nlohmann::json values_json(const ReportProvenance& p, const std::vector<BaseResult>& bases) {
  nlohmann::json j;
  j["provenance"] = {{"command", p.command}, {"commit", p.commit},   {"engine", p.engine_id},
                     {"compiler", p.compiler}, {"machine", p.machine}, {"date", p.date},
                     {"preset", p.preset},   {"study", p.study_file}, {"run_time_s", p.wall_time},
                     {"runs", p.runs},       {"cached", p.cached}};
  for (const auto& b : bases) {
    nlohmann::json jb;
    jb["caption"] = b.caption;
    jb["band_from"] = b.band_from;
    for (std::size_t k = 0; k < kQuantities; ++k) jb["band"][kQuantityKeys[k]] = num(b.band[k]);
    for (const auto& sw : b.sweeps) {
      nlohmann::json js;
      js["knob"] = sw.knob;
      js["reference"] = sw.reference;
      js["default"] = sw.default_label;
      js["knee"] = sw.knee;
      js["default_inside_band"] = sw.default_inside_band;
      for (const auto& s : sw.settings) {
        nlohmann::json e;
        e["label"] = s.label;
        if (s.x) e["x"] = *s.x;
        e["found"] = s.found;
        if (!s.message.empty()) e["message"] = s.message;
        e["failures"] = s.failures;
        e["wall_per_run_s"] = s.wall_per_run;
        e["t0_per_cycle"] = s.t0_per_cycle;
        e["capped_fraction"] = s.cycles_capped_fraction;
        for (std::size_t k = 0; k < kQuantities; ++k) {
          e[kQuantityKeys[k]] = value_json(s.q[k]);
          e[kQuantityKeys[k]]["seed_sd"] = num(s.seed_sd[k]);
          e[kQuantityKeys[k]]["error"] = value_json(s.error[k]);
        }
        js["settings"].push_back(e);
      }
      if (sw.extrapolation.attempted) {
        auto& x = js["extrapolation"];
        x["model"] = sw.extrapolation.model;
        for (std::size_t k = 0; k < kQuantities; ++k) {
          x[kQuantityKeys[k]]["inverse"] = value_json(sw.extrapolation.limit_inverse[k]);
          x[kQuantityKeys[k]]["inverse_sqrt"] = value_json(sw.extrapolation.limit_inverse_sqrt[k]);
          x[kQuantityKeys[k]]["chi2_dof_inverse"] = num(sw.extrapolation.chi2_dof_inverse[k]);
          x[kQuantityKeys[k]]["chi2_dof_inverse_sqrt"] = num(sw.extrapolation.chi2_dof_inverse_sqrt[k]);
          x[kQuantityKeys[k]]["models_agree"] = sw.extrapolation.models_agree[k];
        }
      }
      jb["sweeps"][sw.sweep] = js;
    }
    j["bases"][b.base] = jb;
  }
  return j;
}

std::string report_markdown(const ReportProvenance& p, const std::vector<BaseResult>& bases) {
  std::ostringstream o;
  o << "# Error against run time (`" << p.preset << "` preset)\n\n";
  o << "- command: `" << p.command << "`\n- commit: " << p.commit << " (engine " << p.engine_id << ", " << p.compiler
    << ")\n- machine: " << p.machine << "\n- date: " << p.date << "\n- study: `" << p.study_file << "`\n- runs: " << p.runs
    << " (" << p.cached << " from the cache); total run time of the runs " << g(p.wall_time / 60.0, 3) << " min\n";
  if (!p.note.empty()) o << "- preset: " << p.note << "\n";
  o << "\nEvery number below was produced by the command above. How to read it:\n\n"
       "- Each sweep varies one knob around the study's base scene (the study's `scene`, then the base's); every other setting stays at that scene's value.\n"
       "- value: the inflection of CN(q) on all seeds of a setting (P-spline estimator, "
       "docs/curve-analysis.md), +- its bootstrap standard uncertainty over seeds.\n"
       "- error: value minus the value at the sweep's reference (its tightest setting), +- both "
       "uncertainties combined.\n"
       "- band: the seed-to-seed standard deviation of one run's value at the sweep's default setting. An "
       "error inside the band is below what one more seed changes: extra accuracy buys nothing there.\n"
       "- knee: the cheapest setting whose error is inside the band for all four quantities.\n"
       "- run time: wall seconds per run (one thread), mean over the seeds. Two runs share the 2-core "
       "machine at a time, so it is a cost measure, not a benchmark.\n"
       "- capped: the fraction of cycles up to q_i whose relaxation ended at its cap, not by a "
       "convergence rule (these points are not converged).\n\n";
  o << "Plots (per base): `<base>/plot.png`: |error| against run time on log-log axes, the band in grey; "
       "the reference has no error and is not drawn.\n\n";
  for (const auto& b : bases) {
    o << "## " << b.base << "\n\n" << b.caption << "\n\n";
    o << "Band (seed-to-seed sd at the sweep's default setting, from " << (b.band_from.empty() ? "no default setting" : b.band_from)
      << "): ";
    for (std::size_t k = 0; k < kQuantities; ++k) o << (k ? ", " : "") << kQuantityNames[k] << " " << g(b.band[k], 3);
    if (has_errors(b)) o << ".\n\n![" << b.base << "](" << b.base << "/plot.png)\n\n";
    else o << ".\n\nNo plot: no setting has an error to draw (no reference with an inflection).\n\n";
    for (const auto& sw : b.sweeps) {
      o << "### " << sw.knob << " (`" << sw.sweep << "`)\n\n";
      o << "| setting | run time (s/run) | t0/cycle | capped | q_i | CN_i | dCN/dq|_i | Phi_T,i | error q_i | error CN_i | error slope | error Phi_T,i |\n";
      o << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& s : sw.settings) {
        std::string label = s.label;
        if (s.reference) label += " (reference)";
        if (s.is_default && label.find("default") == std::string::npos) label += " (default)";
        if (sw.knee == s.label) label = "**" + label + "** knee";
        o << "| " << label << " | " << g(s.wall_per_run, 3) << " | " << g(s.t0_per_cycle, 3) << " | "
          << g(100.0 * s.cycles_capped_fraction, 2) << " % | ";
        if (!s.found) {
          o << "not found: " << (s.message.empty() ? "-" : s.message) << " | | | | | | | |\n";
          continue;
        }
        for (std::size_t k = 0; k < kQuantities; ++k) o << pm(s.q[k]) << " | ";
        for (std::size_t k = 0; k < kQuantities; ++k) {
          const bool inside = std::abs(s.error[k].value) <= b.band[k];
          o << (s.reference ? "0" : pm(s.error[k], 3) + (inside ? "" : " (!)")) << " | ";
        }
        o << "\n";
      }
      o << "\n(!) marks an error outside the band.\n\n";
      for (const auto& s : sw.settings)
        for (const auto& f : s.failures) o << "- failed run, " << s.label << ": " << f << "\n";
      o << "- knee: " << (sw.knee.empty() ? "none" : "`" + sw.knee + "`") << " (" << sw.knee_reason << ")\n";
      if (!sw.default_label.empty())
        o << "- default `" << sw.default_label << "`: "
          << (sw.default_inside_band ? "inside the band of the reference" : "**outside** the band of the reference") << "\n";
      if (sw.extrapolation.attempted) {
        const auto& e = sw.extrapolation;
        o << "- extrapolation to an infinite knob (" << e.model << "):";
        for (std::size_t k = 0; k < kQuantities; ++k)
          o << (k ? ";" : "") << " " << kQuantityNames[k] << " " << pm(e.limit_inverse[k]) << " (1/x, chi2/dof "
            << g(e.chi2_dof_inverse[k], 2) << ") vs " << pm(e.limit_inverse_sqrt[k]) << " (1/sqrt x, chi2/dof "
            << g(e.chi2_dof_inverse_sqrt[k], 2) << ")"
            << (e.models_agree[k] ? "" : " - **not extrapolable** (a model does not fit, or the two disagree)");
        o << "\n";
      }
      o << "\n";
    }
  }
  return o.str();
}

std::vector<std::string> write_plots(const std::string& dir, const std::vector<BaseResult>& bases) {
  // A base without a single error to draw gets no plot (the report says so): gnuplot refuses an
  // empty log-scale range.
  std::vector<std::string> notes;
  for (const auto& b : bases) {
    if (!has_errors(b)) continue;
    const fs::path d = fs::path(dir) / b.base;
    fs::create_directories(d);
    std::ostringstream gp;
    gp << "set terminal svg size 1100,800 dynamic enhanced\nset output 'plot.svg'\n";
    gp << "set logscale xy\nset format y '10^{%L}'\nset key inside right top font ',8' noenhanced\nset grid\n";
    gp << "set multiplot layout 2,2 title '" << b.base << ": |error| against run time (grey: seed-to-seed band)' noenhanced\n";
    const char* ylabels[kQuantities] = {"|error of q_i|", "|error of CN_i|", "|error of dCN/dq|_i|", "|error of {/Symbol F}_{T,i}|"};
    for (std::size_t k = 0; k < kQuantities; ++k) {
      gp << "set xlabel 'run time per run (s)'\nset ylabel '" << ylabels[k] << "'\nunset object\n";
      if (std::isfinite(b.band[k]) && b.band[k] > 0)
        gp << "set object 1 rect from graph 0, graph 0 to graph 1, first " << g(b.band[k], 6)
           << " behind fillcolor rgb '#dddddd' fillstyle solid noborder\n";
      gp << "plot ";
      bool first = true;
      for (const auto& sw : b.sweeps) {
        const std::string file = sw.sweep + ".dat";
        std::ofstream dat(d / file);
        dat << "# wall_per_run_s |error| u for q_i, CN_i, slope, Phi_T,i; setting\n";
        std::size_t rows = 0;
        std::vector<const SettingResult*> by_cost;
        for (const auto& s : sw.settings) by_cost.push_back(&s);
        std::stable_sort(by_cost.begin(), by_cost.end(),
                         [](auto* a, auto* b) { return a->wall_per_run < b->wall_per_run; });
        for (const auto* sp : by_cost) {
          const SettingResult& s = *sp;
          if (!s.found || s.reference) continue;
          dat << g(s.wall_per_run, 8);
          for (std::size_t q = 0; q < kQuantities; ++q)
            dat << " " << g(std::abs(s.error[q].value), 8) << " " << (std::isfinite(s.error[q].u) ? g(s.error[q].u, 6) : "0");
          dat << " \"" << s.label << "\"\n";
          ++rows;
        }
        if (!rows) continue;
        const int c = 2 + 2 * static_cast<int>(k);
        gp << (first ? "" : ", \\\n     ") << "'" << file << "' using 1:" << c << ":(($" << c << "-$" << c + 1 << ")>0 ? $" << c
           << "-$" << c + 1 << " : $" << c << "/10):($" << c << "+$" << c + 1 << ") with yerrorlines title '" << sw.sweep << "'";
        first = false;
      }
      if (first) gp << "1/0 notitle";
      gp << "\n";
    }
    gp << "unset multiplot\n";
    const std::string body = gp.str();
    std::ofstream(d / "plot.gp") << body << "set terminal pngcairo size 1100,800 enhanced\nset output 'plot.png'\n"
                                 << body.substr(body.find("set logscale"));
    const std::string cmd = "cd '" + d.string() + "' && gnuplot plot.gp > gnuplot.log 2>&1";
    if (std::system(cmd.c_str()) != 0) notes.push_back(b.base + ": gnuplot failed (see " + (d / "gnuplot.log").string() + ")");
    else fs::remove(d / "gnuplot.log");
  }
  return notes;
}

}  // namespace vem::convergence
