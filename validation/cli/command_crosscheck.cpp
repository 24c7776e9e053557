// `vem crosscheck SCENE.json [--ranks K]`: runs the scene in the engine and in LIGGGHTS (several
// seeds, viscous damping in both and the paper's local damping against its emulation), compares
// CN(q) and the inflection, checks one identical state to round-off, and writes a report
// (results/crosscheck/REPORT.md). docs/liggghts.md describes the translation and the criterion.
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <sstream>

#include "build_info.hpp"
#include "commands.hpp"
#include "crosscheck.hpp"
#include "machine_info.hpp"
#include "scene_json.hpp"

namespace vem::cli {

namespace {

struct CrosscheckArgs {
  std::string scene;
  std::string out = "results/crosscheck";
  std::string work = "runs/crosscheck";
  std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};
  std::vector<std::string> modes = {"viscous", "local"};
  int ranks = 1;
  int rank_check = 0;
  int threads = 1;
  std::string deck_only;
  std::vector<std::string> read;
  bool no_deterministic = false;
  bool quiet = false;
};

std::string iso_now() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

// --deck-only DIR: the decks, one folder per seed, to run elsewhere (a cluster).
int write_decks(const vem::protocol::Scene& scene, const std::vector<std::uint64_t>& seeds, const std::string& dir) {
  for (std::uint64_t seed : seeds) {
    const auto deck = vem::liggghts::make_deck(vem::liggghts::with_seed(scene, seed));
    const std::string d = dir + "/seed_" + std::to_string(seed);
    vem::liggghts::write_deck(deck, d);
    std::printf("%s: %zu atoms, %zu growth steps, %zu cycles, %llu time steps\n", d.c_str(), deck.start.position.size(),
                deck.growth.size(), deck.expansion.size(), static_cast<unsigned long long>(deck.total_steps()));
  }
  std::printf("run each folder with: cd FOLDER && mpirun -np K liggghts -in in.vem -log log.liggghts\n"
              "then read it back with: vem crosscheck SCENE --read FOLDER\n");
  return 0;
}

// --read DIR...: CN(q) of decks LIGGGHTS finished, written to DIR/curve.csv.
int read_decks(const vem::protocol::Scene& scene, const std::vector<std::string>& dirs) {
  for (const auto& d : dirs) {
    std::uint64_t seed = 0;
    const auto curve = vem::liggghts::read_finished_deck(scene, d, &seed);
    vem::liggghts::write_curve_csv(curve, d + "/curve.csv");
    const auto f = vem::liggghts::quick_inflection(curve);
    std::printf("%s: seed %llu, %zu rows, q %.4f .. %.4f", d.c_str(), static_cast<unsigned long long>(seed),
                curve.q.size(), curve.q.front(), curve.q.back());
    if (f.found) std::printf(", inflection (quick estimate) q_i %.3f, CN_i %.2f, dCN/dq|_i %.1f", f.q_i, f.cn_i, f.slope);
    std::printf("; %s/curve.csv\n", d.c_str());
  }
  return 0;
}

int run(const CrosscheckArgs& a, const std::string& command_line, bool seeds_given) {
  using vem::dem::DampingKind;
  try {
    const auto parsed = vem::protocol::load_scene(a.scene);
    for (const auto& w : parsed.warnings) std::cerr << "warning: " << w << "\n";
    const auto& scene = parsed.scene;
    if (!a.deck_only.empty())
      return write_decks(scene, seeds_given ? a.seeds : std::vector<std::uint64_t>{scene.seed}, a.deck_only);
    if (!a.read.empty()) return read_decks(scene, a.read);
    vem::liggghts::CrosscheckOptions o;
    o.seeds = a.seeds;
    o.ranks = a.ranks;
    o.rank_check = a.rank_check;
    o.threads = a.threads;
    o.deterministic = !a.no_deterministic;
    o.work_dir = a.work;
    o.modes.clear();
    for (const auto& m : a.modes) {
      // The scene's coefficient when it uses this damping, else the scene format's default.
      if (m == "viscous")
        o.modes.push_back({DampingKind::viscous, scene.damping == DampingKind::viscous ? scene.damping_coefficient : 0.5});
      else if (m == "local")
        o.modes.push_back({DampingKind::local, scene.damping == DampingKind::local ? scene.damping_coefficient : 0.7});
      else
        throw vem::protocol::InputError("--modes: expected viscous and/or local, found " + m);
    }
    if (!a.quiet) o.log = [](const std::string& m) { std::cerr << m << "\n"; };
    if (!a.quiet) std::cerr << "vem crosscheck: " << a.scene << ", seeds " << a.seeds.size() << ", LIGGGHTS on " << a.ranks << " rank(s)\n";
    const auto res = vem::liggghts::run_crosscheck(scene, o);
    vem::liggghts::ReportContext ctx;
    ctx.command = command_line;
    ctx.commit = vem::build_commit();
    ctx.machine = vem::protocol::machine_description();
    ctx.date = iso_now();
    ctx.scene_file = a.scene;
    ctx.scene_hash = vem::protocol::scene_hash(scene);
    const std::string report = vem::liggghts::write_report(res, ctx, a.out);

    bool ok = true;
    std::printf("vem crosscheck: %s\n", report.c_str());
    if (!res.same_state.empty()) {
      double wf = 0, wt = 0;
      for (const auto& c : res.same_state) {
        wf = std::max(wf, c.force_rel);
        wt = std::max(wt, c.trajectory_rel);
      }
      const bool det = wf <= vem::liggghts::kForceTolerance && wt <= vem::liggghts::kTrajectoryTolerance;
      ok = ok && det;
      std::printf("  same state: force error %.3g (<= %.0e), trajectory error %.3g r_S (<= %.0e): %s\n", wf,
                  vem::liggghts::kForceTolerance, wt, vem::liggghts::kTrajectoryTolerance, det ? "agree" : "DISAGREE");
    }
    for (const auto& m : res.modes) {
      const bool criterion = m.damping == DampingKind::viscous;
      if (criterion) ok = ok && m.agree();
      std::printf("  %-8s delta q_i %+.4f (scatter %.4f), delta CN_i %+.3f (scatter %.3f), max |delta CN| %.3f: %s%s\n",
                  vem::dem::to_string(m.damping).c_str(), m.q_i.delta(), m.q_i.combined(), m.cn_i.delta(),
                  m.cn_i.combined(), m.max_delta_cn, m.agree() ? "agree" : "DISAGREE",
                  criterion ? "" : " (reported)");
    }
    if (res.has_ranks) {
      ok = ok && res.ranks.agree();
      std::printf("  ranks    delta q_i %+.4f, delta CN_i %+.3f, max |delta CN| %.3f: %s\n", res.ranks.q_i.delta(),
                  res.ranks.cn_i.delta(), res.ranks.max_delta_cn, res.ranks.agree() ? "agree" : "DISAGREE");
    }
    return ok ? 0 : 4;
  } catch (const vem::protocol::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const vem::liggghts::TranslationError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "\nerror: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

Command register_crosscheck(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<CrosscheckArgs>();
  CLI::App* sub = app.add_subcommand(
      "crosscheck", "Run a scene in the engine and in LIGGGHTS and compare CN(q) (docs/liggghts.md)");
  sub->add_option("scene", args->scene, "Scene file (JSON; fixed relaxation, frictionless)")->required();
  sub->add_option("--ranks", args->ranks, "LIGGGHTS MPI ranks (mpirun -np K)")->check(CLI::PositiveNumber);
  CLI::Option* seeds = sub->add_option("--seeds", args->seeds, "Seeds (comma-separated, at least two; default 1,2,3,4,5)")->delimiter(',');
  sub->add_option("--modes", args->modes, "Damping modes: viscous (same physics), local (paper vs emulation)")
      ->delimiter(',');
  sub->add_option("--rank-check", args->rank_check, "Also run the first mode's LIGGGHTS runs on this many ranks");
  sub->add_option("-o,--out", args->out, "Report folder");
  sub->add_option("--work", args->work, "Folder for the runs (decks, logs, dumps, engine runs)");
  sub->add_option("-j,--threads", args->threads, "Engine threads")->check(CLI::PositiveNumber);
  sub->add_flag("--no-deterministic", args->no_deterministic, "Skip the same-state force and trajectory checks");
  sub->add_option("--deck-only", args->deck_only,
                  "Only write the LIGGGHTS decks (DIR/seed_S/, the scene's seed unless --seeds) to run elsewhere");
  sub->add_option("--read", args->read, "Read decks LIGGGHTS finished elsewhere: CN(q) to DIR/curve.csv");
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  return {sub, [args, command_line, seeds] { return run(*args, command_line, seeds->count() > 0); }};
}

}  // namespace vem::cli
