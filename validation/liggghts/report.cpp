// The cross-check report: REPORT.md, summary.json, CSV tables and the CN(q) plots.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "crosscheck.hpp"

namespace vem::liggghts {

namespace fs = std::filesystem;

namespace {

std::string f(double x, int digits = 4) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

std::string fixed(double x, int decimals) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, x);
  return b;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream o(p);
  o << text;
  o.close();
  if (!o) throw std::runtime_error(p.string() + ": cannot write");
}

std::string verdict(bool ok) { return ok ? "**agree**" : "**DISAGREE**"; }

std::string mode_name(const ModeComparison& m) {
  if (m.damping == vem::dem::DampingKind::viscous) return "viscous, zeta " + f(m.coefficient);
  if (m.damping == vem::dem::DampingKind::local) return "local, d " + f(m.coefficient);
  return "no damping";
}

std::string stat_row(const std::string& name, const Comparison& c) {
  std::ostringstream o;
  const double ratio = c.combined() > 0 ? std::abs(c.delta()) / c.combined() : INFINITY;
  o << "| " << name << " | " << f(c.mean_a) << " +- " << f(c.sd_a, 2) << " | " << f(c.mean_b) << " +- "
    << f(c.sd_b, 2) << " | " << f(c.delta(), 3) << " | " << f(c.combined(), 3) << " | " << f(ratio, 2) << " |";
  return o.str();
}

nlohmann::json stat_json(const Comparison& c) {
  return {{"mean_a", c.mean_a}, {"sd_a", c.sd_a},         {"mean_b", c.mean_b}, {"sd_b", c.sd_b},
          {"delta", c.delta()}, {"combined_scatter", c.combined()}, {"within", c.within()}, {"seeds", c.n}};
}

double throughput(const std::vector<SeedRun>& runs, bool loop) {
  double ps = 0, t = 0;
  for (const auto& r : runs) {
    ps += static_cast<double>(r.steps) * static_cast<double>(r.particles);
    t += loop ? r.loop_time : r.wall_time;
  }
  return t > 0 ? ps / t : 0.0;
}

double total(const std::vector<SeedRun>& runs, bool loop) {
  double t = 0;
  for (const auto& r : runs) t += loop ? r.loop_time : r.wall_time;
  return t;
}

// curves_<tag>.csv: q, both means and sds, then every seed's curve.
std::string curves_csv(const ModeComparison& m) {
  std::ostringstream o;
  o << "q,cn_mean_a,cn_sd_a,cn_mean_b,cn_sd_b";
  for (const auto& r : m.a) o << ",cn_a_seed" << r.seed;
  for (const auto& r : m.b) o << ",cn_b_seed" << r.seed;
  o << "\n";
  o.precision(10);
  for (std::size_t k = 0; k < m.q.size(); ++k) {
    o << m.q[k] << "," << m.mean_a[k] << "," << m.sd_a[k] << "," << m.mean_b[k] << "," << m.sd_b[k];
    for (const auto& r : m.a) o << "," << r.curve.cn[k];
    for (const auto& r : m.b) o << "," << r.curve.cn[k];
    o << "\n";
  }
  return o.str();
}

std::string plot_script(const std::string& tag, const ModeComparison& m, const std::string& title) {
  std::ostringstream o;
  o << "# CN(q) of both engines (mean over seeds, band: +- one seed-to-seed standard deviation).\n"
       "# gnuplot cn_q_" << tag << ".gp  (writes cn_q_" << tag << ".png and cn_q_" << tag << ".svg)\n"
    << "set datafile separator ','\n"
       "set datafile columnheaders\n"
       "set key top left\n"
       "set grid\n"
       "set xlabel 'q = r_V / r_S'\n"
       "set ylabel 'CN (structural neighbours within 1.01 x 2 r_S)'\n"
       "set title \"" << title << "\" noenhanced\n"
    << "set style fill transparent solid 0.25 noborder\n"
       "p = \"plot 'curves_" << tag << ".csv' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#1f77b4' notitle, "
       "'' using 1:($4-$5):($4+$5) with filledcurves lc rgb '#d62728' notitle, "
       "'' using 1:2 with lines lw 2 lc rgb '#1f77b4' title '" << m.label_a << " (" << m.a.size() << " seeds)', "
       "'' using 1:4 with lines lw 2 dt 2 lc rgb '#d62728' title '" << m.label_b << " (" << m.b.size() << " seeds)'\"\n"
       "set terminal pngcairo size 900,600 noenhanced\n"
       "set output 'cn_q_" << tag << ".png'\n"
       "eval p\n"
       "set terminal svg size 900,600 noenhanced\n"
       "set output 'cn_q_" << tag << ".svg'\n"
       "eval p\n";
  return o.str();
}

std::string damping_tag(vem::dem::DampingKind k) { return vem::dem::to_string(k); }

}  // namespace

std::string write_report(const CrosscheckResult& r, const ReportContext& ctx, const std::string& dir_name) {
  const fs::path dir(dir_name);
  fs::create_directories(dir);
  const auto& s = r.scene;
  const auto& o = r.options;
  const double n_ratio = static_cast<double>(s.voids.count) / static_cast<double>(s.structural.count);

  // Deterministic summary.
  double worst_force = 0, worst_traj = 0;
  for (const auto& c : r.same_state) {
    worst_force = std::max(worst_force, c.force_rel);
    worst_traj = std::max(worst_traj, c.trajectory_rel);
  }
  const bool det_ok = !r.same_state.empty() && worst_force <= kForceTolerance && worst_traj <= kTrajectoryTolerance;

  const Deck deck = make_deck(s);
  double dt_min = INFINITY, dt_max = 0;
  for (const auto* stages : {&deck.growth, &deck.expansion})
    for (const auto& st : *stages) {
      dt_min = std::min(dt_min, st.dt);
      dt_max = std::max(dt_max, st.dt);
    }

  std::ostringstream md;
  md << "# LIGGGHTS cross-check: " << (s.description.empty() ? ctx.scene_file : s.description) << "\n\n"
     << "Generated by `vem crosscheck` (validation/liggghts, docs/liggghts.md). Do not edit: rerun the command.\n\n"
     << "| provenance | |\n|---|---|\n"
     << "| command | `" << ctx.command << "` |\n"
     << "| git commit | " << ctx.commit << " |\n"
     << "| machine | " << ctx.machine << " |\n"
     << "| date (UTC) | " << ctx.date << " |\n"
     << "| LIGGGHTS | " << (r.liggghts_version.empty() ? "?" : r.liggghts_version) << " |\n"
     << "| scene | `" << ctx.scene_file << "` (hash " << ctx.scene_hash << ") |\n"
     << "| seeds | ";
  for (std::size_t k = 0; k < o.seeds.size(); ++k) md << (k ? ", " : "") << o.seeds[k];
  md << " |\n| LIGGGHTS ranks | " << o.ranks << " |\n| engine threads | " << o.threads << " |\n"
     << "| curve analysis | " << o.analysis_name << " |\n\n";

  md << "## Verdict\n\n";
  if (!r.same_state.empty())
    md << "- **Deterministic** (one identical state read by both codes, " << o.deterministic_steps
       << " steps, " << r.same_state.size() << " cases: SS, SV, VV contacts alone and all together, damping none / "
       << "viscous / local-emulated): largest per-particle force error " << f(worst_force, 3) << " (criterion "
       << f(kForceTolerance) << "), largest trajectory error " << f(worst_traj, 3) << " r_S (criterion "
       << f(kTrajectoryTolerance) << "): " << verdict(det_ok) << ".\n";
  for (const auto& m : r.modes) {
    const bool same_physics = m.damping == vem::dem::DampingKind::viscous;
    md << "- **" << (same_physics ? "Statistical, same physics" : "Paper's local damping vs its LIGGGHTS emulation")
       << "** (" << mode_name(m) << ", " << m.a.size() << " seeds): delta q_i = " << f(m.q_i.delta(), 3)
       << " (combined scatter " << f(m.q_i.combined(), 3) << "), delta CN_i = " << f(m.cn_i.delta(), 3)
       << " (scatter " << f(m.cn_i.combined(), 3) << "), delta slope = " << f(m.slope.delta(), 3) << " (scatter "
       << f(m.slope.combined(), 3) << "), max |delta CN(q)| = " << f(m.max_delta_cn, 3) << ": " << verdict(m.agree())
       << (same_physics ? " (the criterion)" : " (reported; not the criterion)") << ".\n";
  }
  if (r.has_ranks)
    md << "- **MPI ranks**: " << r.ranks.label_a << " vs " << r.ranks.label_b << ": delta q_i = "
       << f(r.ranks.q_i.delta(), 3) << ", delta CN_i = " << f(r.ranks.cn_i.delta(), 3) << ", max |delta CN(q)| = "
       << f(r.ranks.max_delta_cn, 3) << " (largest scatter " << f(r.ranks.max_scatter, 3)
       << "): " << verdict(r.ranks.agree()) << ".\n";
  md << "\nCriterion (docs/liggghts.md): per-particle forces to " << f(kForceTolerance) << " relative and "
     << o.deterministic_steps << "-step trajectories to " << f(kTrajectoryTolerance)
     << " r_S from one identical state; with the same physics, |mean_LIGGGHTS - mean_engine| <= "
        "sqrt(s_engine^2 + s_LIGGGHTS^2) for q_i and CN_i (s: sample standard deviation over seeds).\n\n";

  md << "## Scene and mapping\n\n"
     << "| | |\n|---|---|\n"
     << "| N_S, N_V (n) | " << s.structural.count << ", " << s.voids.count << " (" << f(n_ratio) << ") |\n"
     << "| Phi_S, r_S | " << f(s.structural.volume_fraction) << ", " << f(s.structural.radius) << " m |\n"
     << "| k_nS, k_nV (series: SS " << f(s.structural.material.k_n / 2) << ", SV "
     << f(vem::dem::series_stiffness(s.structural.material.k_n, s.voids.material.k_n)) << ", VV "
     << f(s.voids.material.k_n / 2) << ") | " << f(s.structural.material.k_n) << ", " << f(s.voids.material.k_n)
     << " N/m |\n"
     << "| rho_S, rho_V | " << f(s.structural.material.density) << ", " << f(s.voids.material.density) << " kg/m^3 |\n"
     << "| inertia rule | " << vem::dem::to_string(s.inertia)
     << (s.inertia == vem::dem::InertiaKind::floor
             ? " (m = rho 4/3 pi max(r, " + f(s.inertia_floor_q) + " r_S)^3: a void is never lighter than at q = " +
                   f(s.inertia_floor_q) + ")"
             : std::string(s.inertia == vem::dem::InertiaKind::uniform_dt ? " (m_V = m_S k_nV / k_nS)" : ""))
     << "; LIGGGHTS gets the same masses each stage (`set type T diameter`, then `set type T density m_T/(4/3 pi r_T^3)`) |\n"
     << "| time step | engine rule, safety " << f(s.dt_safety) << ", z " << f(s.coordination_bound)
     << " (dt from " << f(dt_min, 5) << " to " << f(dt_max, 5) << " s = " << f(dt_min / s.t0(), 4) << " to "
     << f(dt_max / s.t0(), 4) << " t0 over the stages); the same value in both codes |\n"
     << "| relaxation | fixed: growth " << f(s.growth.relaxation.length) << " t0 per step (" << s.growth.steps
     << " steps), expansion " << f(s.expansion.relaxation.length) << " t0 per cycle; t0 = sqrt(m_S/k_nS) = "
     << f(s.t0()) << " s |\n"
     << "| expansion | q from " << f(s.voids.start_q) << " by " << f(s.increment()) << " to " << f(s.expansion.q_max)
     << " |\n"
     << "| contact model in LIGGGHTS | `pair_style gran model hooke/stiffness tangential no_history`, series k_n/k_t "
        "per type pair, gamma 0, friction 0 |\n"
     << "| damping in LIGGGHTS | viscous: `fix viscous` with gamma_T = 2 zeta m_T / t0 per stage; local: `fix addforce` "
        "with -d abs(f) v/(abs(v)+1e-30) per component |\n\n";

  if (!r.same_state.empty()) {
    md << "## Deterministic level: one identical state\n\n"
       << "The packing is the final state of the first engine run (" << vem::dem::to_string(r.modes[0].damping)
       << " damping, seed " << o.seeds[0] << "), split into cases whose contacts are of one species pair only; "
          "velocities random, |v| <= 1e-3 r_S / t0 per component. Force error: max_i |F_engine - F_LIGGGHTS| / "
          "sum_j |f_ij| (+ |F_damping|); net: the same over |F_i| where |F_i| >= 1e-3 of that sum. Trajectory: max "
          "over steps and particles of |x_engine - x_LIGGGHTS| / r_S.\n\n"
       << "| case | damping | particles | contacts SS/SV/VV | force error | net-force error | trajectory error | "
          "moved (r_S) |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : r.same_state)
      md << "| " << c.name << " | " << vem::dem::to_string(c.damping) << " | " << c.particles << " | " << c.contacts[0]
         << "/" << c.contacts[1] << "/" << c.contacts[2] << " | " << f(c.force_rel, 3) << " | "
         << f(c.force_rel_net, 3) << " | " << f(c.trajectory_rel, 3) << " | " << f(c.max_displacement, 3) << " |\n";
    md << "\n";
  }

  auto mode_section = [&](const ModeComparison& m, const std::string& tag, const std::string& heading) {
    md << "## " << heading << "\n\n![CN(q)](cn_q_" << tag << ".png)\n\n"
       << "| feature | " << m.label_a << " mean +- sd | " << m.label_b << " mean +- sd | delta | combined scatter | "
          "|delta| / scatter |\n|---|---|---|---|---|---|\n"
       << stat_row("q_i", m.q_i) << "\n"
       << stat_row("CN_i", m.cn_i) << "\n"
       << stat_row("dCN/dq at q_i", m.slope) << "\n"
       << stat_row("q_i n^(1/3)", Comparison{m.q_i.mean_a * std::cbrt(n_ratio), m.q_i.sd_a * std::cbrt(n_ratio),
                                             m.q_i.mean_b * std::cbrt(n_ratio), m.q_i.sd_b * std::cbrt(n_ratio), m.q_i.n})
       << "\n\n"
       << "Curves: max over q of |mean CN difference| = " << f(m.max_delta_cn, 3) << " at q = " << f(m.q_at_max_delta)
       << " (combined scatter there " << f(m.scatter_at_max_delta, 3) << "; largest combined scatter over q "
       << f(m.max_scatter, 3) << "); max over seeds and q of the paired difference (same start) "
       << f(m.max_paired_delta_cn, 3) << ". Verdict for q_i and CN_i: " << verdict(m.agree()) << ".\n\n"
       << "| seed | q_i " << m.label_a << " | q_i " << m.label_b << " | CN_i " << m.label_a << " | CN_i " << m.label_b
       << " | slope " << m.label_a << " | slope " << m.label_b << " |\n|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < m.a.size(); ++k)
      md << "| " << m.a[k].seed << " | " << fixed(m.features_a[k].q_i, 3) << " | " << fixed(m.features_b[k].q_i, 3)
         << " | " << fixed(m.features_a[k].cn_i, 3) << " | " << fixed(m.features_b[k].cn_i, 3) << " | "
         << fixed(m.features_a[k].slope, 2) << " | " << fixed(m.features_b[k].slope, 2) << " |\n";
    md << "\n";
    write(dir / ("curves_" + tag + ".csv"), curves_csv(m));
    write(dir / ("cn_q_" + tag + ".gp"), plot_script(tag, m, heading));
  };
  for (const auto& m : r.modes) {
    const bool same_physics = m.damping == vem::dem::DampingKind::viscous;
    mode_section(m, damping_tag(m.damping),
                 same_physics ? "Statistical level, same physics: " + mode_name(m) + " in both codes"
                              : "Paper's local damping (" + mode_name(m) + "): engine vs LIGGGHTS emulation");
  }
  if (r.has_ranks) mode_section(r.ranks, "ranks", "MPI ranks: " + r.ranks.label_a + " vs " + r.ranks.label_b);

  md << "## Wall time and throughput on this machine\n\n"
     << "Particle-steps per second = particles x time steps / wall time, summed over the seeds. The LIGGGHTS wall "
        "time is the whole process (start-up, one set-up per stage, dumps); \"loop\" counts its time-stepping loops "
        "only. The machine is shared: load average at the end of the runs "
     << [] {
          std::ifstream in("/proc/loadavg");
          std::string a, b, c;
          in >> a >> b >> c;
          return a + " " + b + " " + c;
        }()
     << " (1, 5, 15 min).\n\n"
     << "| mode | code | runs | steps per run | wall time (s) | particle-steps/s (wall) | loop time (s) | "
        "particle-steps/s (loop) |\n|---|---|---|---|---|---|---|---|\n";
  auto timing = [&](const std::string& mode, const std::string& code, const std::vector<SeedRun>& runs, bool lig) {
    md << "| " << mode << " | " << code << " | " << runs.size() << " | " << (runs.empty() ? 0 : runs[0].steps) << " | "
       << fixed(total(runs, false), 2) << " | " << f(throughput(runs, false), 3) << " | "
       << (lig ? fixed(total(runs, true), 2) : std::string("-")) << " | "
       << (lig ? f(throughput(runs, true), 3) : std::string("-")) << " |\n";
  };
  for (const auto& m : r.modes) {
    timing(mode_name(m), "engine, " + std::to_string(o.threads) + " thread" + (o.threads == 1 ? "" : "s"), m.a, false);
    timing(mode_name(m), "LIGGGHTS, " + std::to_string(o.ranks) + " rank" + (o.ranks == 1 ? "" : "s"), m.b, true);
  }
  if (r.has_ranks) timing(mode_name(r.ranks), r.ranks.label_b, r.ranks.b, true);
  md << "\n## Files\n\n"
     << "- `summary.json`: every number above; `features.csv`: q_i, CN_i, slope per seed and code; "
        "`same_state.csv`: the deterministic table\n"
     << "- `curves_<mode>.csv`: CN(q) per seed and code, means and standard deviations; `cn_q_<mode>.gp` plots them "
        "(`cd results/crosscheck && gnuplot cn_q_viscous.gp`)\n"
     << "- `deck_example/`: the LIGGGHTS deck of the first seed of the first mode (in.vem, start.data, schedule/)\n"
     << "- run folders (decks, logs, dumps, engine runs): `" << o.work_dir << "/` (not committed)\n";

  const std::string report_path = (dir / "REPORT.md").string();
  write(report_path, md.str());

  // features.csv, same_state.csv, summary.json
  {
    std::ostringstream c;
    c.precision(10);
    c << "mode,seed,code,q_i,cn_i,slope\n";
    auto rows = [&](const ModeComparison& m, const std::string& tag) {
      for (std::size_t k = 0; k < m.a.size(); ++k) {
        c << tag << "," << m.a[k].seed << "," << m.label_a << "," << m.features_a[k].q_i << "," << m.features_a[k].cn_i
          << "," << m.features_a[k].slope << "\n";
        c << tag << "," << m.b[k].seed << "," << m.label_b << "," << m.features_b[k].q_i << "," << m.features_b[k].cn_i
          << "," << m.features_b[k].slope << "\n";
      }
    };
    for (const auto& m : r.modes) rows(m, damping_tag(m.damping));
    if (r.has_ranks) rows(r.ranks, "ranks");
    write(dir / "features.csv", c.str());
  }
  {
    std::ostringstream c;
    c << "case,damping,particles,contacts_ss,contacts_sv,contacts_vv,dt,force_rel,force_rel_net,steps,trajectory_rel,"
         "trajectory_rel_final,max_displacement\n";
    c.precision(6);
    for (const auto& x : r.same_state)
      c << x.name << "," << vem::dem::to_string(x.damping) << "," << x.particles << "," << x.contacts[0] << ","
        << x.contacts[1] << "," << x.contacts[2] << "," << x.dt << "," << x.force_rel << "," << x.force_rel_net << ","
        << x.steps << "," << x.trajectory_rel << "," << x.trajectory_rel_final << "," << x.max_displacement << "\n";
    write(dir / "same_state.csv", c.str());
  }
  {
    nlohmann::json j;
    j["provenance"] = {{"command", ctx.command}, {"git_commit", ctx.commit}, {"machine", ctx.machine},
                       {"date", ctx.date},       {"scene_file", ctx.scene_file}, {"scene_hash", ctx.scene_hash},
                       {"liggghts", r.liggghts_version}};
    j["seeds"] = o.seeds;
    j["ranks"] = o.ranks;
    j["threads"] = o.threads;
    j["analysis"] = o.analysis_name;
    j["criterion"] = {{"force_rel", kForceTolerance},
                      {"trajectory_rel", kTrajectoryTolerance},
                      {"statistical", "|mean_b - mean_a| <= sqrt(sd_a^2 + sd_b^2) for q_i and CN_i"}};
    j["deterministic"] = {{"worst_force_rel", worst_force}, {"worst_trajectory_rel", worst_traj}, {"pass", det_ok}};
    auto mode_json = [&](const ModeComparison& m) {
      nlohmann::json x;
      x["damping"] = vem::dem::to_string(m.damping);
      x["coefficient"] = m.coefficient;
      x["a"] = m.label_a;
      x["b"] = m.label_b;
      x["q_i"] = stat_json(m.q_i);
      x["cn_i"] = stat_json(m.cn_i);
      x["slope"] = stat_json(m.slope);
      x["max_delta_cn"] = m.max_delta_cn;
      x["q_at_max_delta_cn"] = m.q_at_max_delta;
      x["scatter_at_max_delta_cn"] = m.scatter_at_max_delta;
      x["max_scatter"] = m.max_scatter;
      x["max_paired_delta_cn"] = m.max_paired_delta_cn;
      x["agree"] = m.agree();
      x["wall_time_a_s"] = total(m.a, false);
      x["wall_time_b_s"] = total(m.b, false);
      x["loop_time_b_s"] = total(m.b, true);
      x["particle_steps_per_s_a"] = throughput(m.a, false);
      x["particle_steps_per_s_b"] = throughput(m.b, false);
      x["particle_steps_per_s_b_loop"] = throughput(m.b, true);
      return x;
    };
    for (const auto& m : r.modes) j["modes"].push_back(mode_json(m));
    if (r.has_ranks) j["ranks_check"] = mode_json(r.ranks);
    write(dir / "summary.json", j.dump(2) + "\n");
  }

  // deck_example/: the first LIGGGHTS deck.
  if (!r.modes.empty() && !r.modes[0].b.empty()) {
    const fs::path src(r.modes[0].b[0].dir);
    const fs::path dst = dir / "deck_example";
    std::error_code ec;
    fs::remove_all(dst, ec);
    fs::create_directories(dst / "schedule");
    for (const char* name : {"in.vem", "start.data"}) fs::copy_file(src / name, dst / name, fs::copy_options::overwrite_existing);
    for (const auto& e : fs::directory_iterator(src / "schedule"))
      fs::copy_file(e.path(), dst / "schedule" / e.path().filename(), fs::copy_options::overwrite_existing);
  }

  // Plots (when gnuplot is available).
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    std::vector<std::string> tags;
    for (const auto& m : r.modes) tags.push_back(damping_tag(m.damping));
    if (r.has_ranks) tags.push_back("ranks");
    for (const auto& t : tags) {
      const std::string cmd = "cd '" + dir.string() + "' && gnuplot cn_q_" + t + ".gp > /dev/null 2>&1";
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("gnuplot failed on " + (dir / ("cn_q_" + t + ".gp")).string());
    }
  }
  return report_path;
}

}  // namespace vem::liggghts
