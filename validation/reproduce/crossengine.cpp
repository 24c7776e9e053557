#include "crossengine.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "analysis.hpp"
#include "crosscheck.hpp"
#include "format.hpp"

namespace vem::reproduce {

namespace {

std::string g(double x, int digits = 4) { return vem::studies::format_g(x, digits); }

// The inflection of one curve by the library's default estimator (P-spline; one seed: no
// bootstrap), the same estimator the figures use.
vem::liggghts::CurveFeatures library_inflection(const vem::liggghts::Curve& curve) {
  vem::analysis::Curve c{curve.q, curve.cn};
  vem::analysis::InflectionOptions opt;
  opt.bootstrap.resamples = 0;
  vem::liggghts::CurveFeatures f;
  try {
    const auto r = vem::analysis::analyze_inflection({c}, opt);
    if (!r.found) return f;
    f.found = true;
    f.q_i = r.q_i.value;
    f.cn_i = r.cn_i.value;
    f.slope = r.slope.value;
  } catch (const vem::analysis::AnalysisError&) {
  }
  return f;
}

std::string mode_name(const vem::liggghts::ModeComparison& m) {
  return vem::dem::to_string(m.damping);
}

double wall_of(const std::vector<vem::liggghts::SeedRun>& runs) {
  double w = 0;
  for (const auto& r : runs) w += r.wall_time;
  return w;
}

double throughput(const std::vector<vem::liggghts::SeedRun>& runs) {
  double ps = 0, w = 0;
  for (const auto& r : runs) {
    ps += static_cast<double>(r.steps) * static_cast<double>(r.particles);
    w += r.wall_time;
  }
  return w > 0 ? ps / w : 0.0;
}

}  // namespace

FigureResult derive_crossengine(const vem::studies::StudySpec& study, const std::string& preset,
                                const PublishedValues& published, const CrossengineOptions& options) {
  FigureResult f;
  f.figure = study.figure;
  f.caption = study.caption;
  f.derive = study.derive;
  const auto cases = vem::studies::expand_cases(study, preset);
  const auto& spec = study.presets.at(preset);
  std::map<std::size_t, const vem::studies::Case*> first_of;
  for (const auto& c : cases)
    if (!first_of.count(c.case_index)) first_of[c.case_index] = &c;

  std::ostringstream table;
  table << "case,damping,engine_q_i,engine_q_i_sd,liggghts_q_i,liggghts_q_i_sd,delta_q_i,scatter_q_i,"
           "engine_cn_i,engine_cn_i_sd,liggghts_cn_i,liggghts_cn_i_sd,delta_cn_i,scatter_cn_i,"
           "engine_slope,liggghts_slope,max_delta_cn,engine_wall_s,liggghts_wall_s,engine_psteps_per_s,"
           "liggghts_psteps_per_s,agree\n";
  std::ostringstream gp;
  gp << "set title 'Cross-engine: CN(q), engine (solid) against LIGGGHTS (dashed), viscous damping in both'\n"
     << "set xlabel 'q = r_V / r_S'\nset ylabel 'CN'\nset key left top noenhanced font ',9'\nset grid\nplot ";
  bool first_plot = true;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& [index, c] : first_of) {
    const auto& scene = c->scene;
    const std::string label = vem::studies::describe_overrides(spec.cases.at(index));
    const std::string name = "case" + std::to_string(index);
    vem::liggghts::CrosscheckOptions co;
    co.seeds = spec.seeds;
    co.ranks = options.ranks;
    co.deterministic = false;  // the same-state level is vem crosscheck's (results/crosscheck)
    co.work_dir = options.work_dir + "/" + preset + "/" + name + "-" + c->scene_hash;
    co.analysis = library_inflection;
    co.analysis_name = "P-spline inflection (validation/analysis), one curve at a time";
    co.modes = {{vem::dem::DampingKind::viscous, 0.5}, {vem::dem::DampingKind::local, 0.7}};
    co.log = [](const std::string& m) { std::cerr << m << "\n"; };
    std::cerr << "cross-engine " << name << ": " << label << "\n";
    vem::liggghts::CrosscheckResult res;
    try {
      res = vem::liggghts::run_crosscheck(scene, co);
    } catch (const std::exception& e) {
      // One case that cannot be compared is a result of this section, not the end of the report.
      f.laws.push_back({label + ": engine and LIGGGHTS agree (viscous, same physics)", false,
                        std::string("not compared: ") + e.what() + " (runs kept in " + co.work_dir + ")"});
      continue;
    }
    const double n = static_cast<double>(scene.voids.count) / static_cast<double>(scene.structural.count);
    std::ostringstream curves;
    curves << "q,engine_mean,engine_sd,liggghts_mean,liggghts_sd\n";
    for (const auto& m : res.modes) {
      f.run_time += wall_of(m.a) + wall_of(m.b);
      f.runs += m.a.size() + m.b.size();
      table << "\"" << label << "\"," << mode_name(m) << "," << g(m.q_i.mean_a, 6) << "," << g(m.q_i.sd_a) << ","
            << g(m.q_i.mean_b, 6) << "," << g(m.q_i.sd_b) << "," << g(m.q_i.delta()) << "," << g(m.q_i.combined()) << ","
            << g(m.cn_i.mean_a, 6) << "," << g(m.cn_i.sd_a) << "," << g(m.cn_i.mean_b, 6) << "," << g(m.cn_i.sd_b) << ","
            << g(m.cn_i.delta()) << "," << g(m.cn_i.combined()) << "," << g(m.slope.mean_a) << "," << g(m.slope.mean_b)
            << "," << g(m.max_delta_cn) << "," << g(wall_of(m.a)) << "," << g(wall_of(m.b)) << ","
            << g(throughput(m.a)) << "," << g(throughput(m.b)) << "," << (m.agree() ? "yes" : "no") << "\n";
      std::ostringstream detail;
      detail << "delta q_i " << g(m.q_i.delta(), 3) << " (scatter " << g(m.q_i.combined(), 3) << "), delta CN_i "
             << g(m.cn_i.delta(), 3) << " (scatter " << g(m.cn_i.combined(), 3) << "), max |delta CN(q)| "
             << g(m.max_delta_cn, 3) << "; " << m.a.size() << " seeds; engine " << g(wall_of(m.a), 3) << " s, LIGGGHTS "
             << g(wall_of(m.b), 3) << " s";
      if (m.damping == vem::dem::DampingKind::viscous) {
        f.laws.push_back({label + ": engine and LIGGGHTS agree (viscous, same physics: |delta| <= combined seed scatter for q_i and CN_i)",
                          m.agree(), detail.str()});
        for (std::size_t k = 0; k < m.q.size(); ++k)
          curves << g(m.q[k], 8) << "," << g(m.mean_a[k], 6) << "," << g(m.sd_a[k], 4) << "," << g(m.mean_b[k], 6) << ","
                 << g(m.sd_b[k], 4) << "\n";
      } else {
        f.notes.push_back(label + ", the paper's local damping (engine) against its LIGGGHTS emulation (reported, not a criterion): " +
                          detail.str() + (m.agree() ? "; within the scatter" : "; outside the scatter"));
      }
      // Where the paper gives the value (Eq. 7 holds for every case with K_n above the
      // crossover): q_i n^(1/3) of both engines against it.
      if (scene.voids.material.k_n / scene.structural.material.k_n >= 1e-3) {
        const auto& pv = published.at("q_i_n13");
        f.notes.push_back(label + ", " + mode_name(m) + ": q_i n^(1/3) engine " + g(m.q_i.mean_a * std::cbrt(n), 3) +
                          ", LIGGGHTS " + g(m.q_i.mean_b * std::cbrt(n), 3) + " (paper, Eq. 7: " + g(pv.value, 3) +
                          " +- " + g(pv.error, 2) + ")");
      }
    }
    f.tables["curves_" + name + ".csv"] = curves.str();
    gp << (first_plot ? "" : ", \\\n     ") << "'curves_" << name << ".csv' every ::1 using 1:2 with lines lw 2 lc "
       << index + 1 << " title '" << label << "', '' every ::1 using 1:4 with lines lw 2 dt 2 lc " << index + 1
       << " notitle";
    first_plot = false;
  }
  gp << "\n";
  f.tables["features.csv"] = table.str();
  f.gnuplot = "set datafile separator ','\n" + gp.str();
  f.notes.push_back("cross-engine wall time (both engines, all cases) " +
                    g(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 3) +
                    " s; per-case throughput in features.csv (particle-steps per second, whole runs)");
  return f;
}

}  // namespace vem::reproduce
