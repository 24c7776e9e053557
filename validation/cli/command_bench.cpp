// `vem bench`: particle-steps per second of the engine on the paper's particles in an early (q 0.1)
// and a dense (q 1.0, Phi_T 0.6) state, on 1 and 2 threads, repeated and interleaved; results
// to results/bench/. No output during the timed part.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "bench_state.hpp"
#include "state_file.hpp"
#include "core_round_trip.hpp"
#include "phase_times.hpp"
#include "step_parts.hpp"
#include "thread_traffic.hpp"
#include "two_copies.hpp"
#include "deck.hpp"
#include "deterministic.hpp"
#include "runner.hpp"
#include "build_info.hpp"
#include "machine_info.hpp"
#include "validation_commands.hpp"

namespace vem::cli {

namespace {

struct BenchArgs {
  std::int64_t structural = 8000, voids = 4000;
  std::uint64_t steps = 2000;
  int reps = 3;
  int copies = 3;  // runs of the two independent copies kept at their fastest; 0: none
  int parts = 3;   // runs of the team's step part by part, and of the one-thread step, kept at their fastest; 0: none
  std::string out = "results/bench";
  std::vector<int> threads = {1, 2};
  std::vector<int> ranks = {1, 2};
  double skin = 0.0;  // LIGGGHTS; empty or no liggghts on PATH: engine only
  int tile = 1;       // the prepared states, k x k x k copies
  std::vector<std::string> newton = {"on"};  // LIGGGHTS' newton pair settings to time
  std::string save_states;  // write the prepared states here and stop
  std::string states_file;  // time these saved states instead of preparing them
  // Set on the command line (not defaults): with --states they must agree with the file.
  CLI::Option *structural_opt = nullptr, *voids_opt = nullptr, *skin_opt = nullptr;
};

struct Sample {
  std::string state, damping;
  int threads;  // engine threads, or LIGGGHTS ranks when the code is LIGGGHTS
  std::string code = "engine";
  std::vector<double> rate;  // particle-steps per second
  double rebuilds_per_1000 = 0;
  double measurements_per_1000 = 0;  // displacement measurements of the rebuild rule (engine only)
  double bytes_per_particle = 0;
  double contacts_per_particle = 0;
  std::vector<double> round_trip_ns;  // per repetition, measured just before it (more than one thread)
  bool newton_pair = true;            // LIGGGHTS: `newton on`
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

vem::dem::DampingKind damping_kind(const Sample& s) {
  return s.damping == "local" ? vem::dem::DampingKind::local : vem::dem::DampingKind::viscous;
}

// Steps run before the timed ones, in both codes, from the same prepared state.
constexpr std::size_t kWarmUp = 200;

// The scene and states to time: prepared here, or read from --states (whose scene must agree
// with any --structural, --voids or --skin given).
vem::bench::BenchStates bench_states(const BenchArgs& a) {
  vem::bench::BenchStates s;
  if (a.states_file.empty()) {
    s.scene = {a.structural, a.voids, 0.4, 1, a.skin};
    s.prepared_by = "this binary";
    const auto scene = vem::bench::bench_scene(s.scene);
    std::cerr << "preparing states (N_S " << a.structural << ", N_V " << a.voids << ") ...\n";
    s.states = {{"early q 0.1", vem::bench::prepare_state(scene, 0.1)},
                {"dense q 1.0", vem::bench::prepare_state(scene, 1.0)}};
    return s;
  }
  try {
    s = vem::bench::load_bench_states(a.states_file);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("--states: ") + e.what());
  }
  const auto agree = [&](const CLI::Option* opt, const std::string& name, double given, double saved) {
    if (opt != nullptr && opt->count() > 0 && given != saved) {
      std::ostringstream msg;
      msg << "vem bench: " << name << " " << given << " disagrees with " << a.states_file << ", whose states were "
          << "prepared with " << name << " " << saved << (name == "--skin" && saved == 0 ? " (the scene default)" : "")
          << " (leave " << name << " out, or prepare new states)";
      throw std::invalid_argument(msg.str());
    }
  };
  agree(a.structural_opt, "--structural", static_cast<double>(a.structural), static_cast<double>(s.scene.structural));
  agree(a.voids_opt, "--voids", static_cast<double>(a.voids), static_cast<double>(s.scene.voids));
  agree(a.skin_opt, "--skin", a.skin, s.scene.skin);
  if (s.states.empty()) throw std::invalid_argument("vem bench: " + a.states_file + " holds no state");
  std::cerr << "states read from " << a.states_file << " (prepared by " << s.prepared_by << ")\n";
  return s;
}

int run(const BenchArgs& a, const std::string& command_line) {
  vem::bench::BenchStates prepared = bench_states(a);
  if (!a.save_states.empty()) {
    prepared.prepared_by = std::string("vem ") + build_version() + " (" + build_commit() + ", engine " +
                           build_engine_id() + ")";
    vem::bench::save_bench_states(a.save_states, prepared);
    std::cerr << "written " << a.save_states << " (" << prepared.states.size() << " states; nothing timed)\n";
    return 0;
  }
  const vem::bench::BenchScene& bs = prepared.scene;
  const auto small = vem::bench::bench_scene(bs);
  std::map<std::string, vem::dem::ParticleState>& states = prepared.states;
  // Tiled: the box of k^3 times the particles at the same Phi_S is k times as wide.
  const std::int64_t copies = static_cast<std::int64_t>(a.tile) * a.tile * a.tile;
  const auto scene =
      a.tile > 1 ? vem::bench::bench_scene({bs.structural * copies, bs.voids * copies, bs.phi_s, bs.seed, bs.skin}) : small;
  if (a.tile > 1) {
    const auto small_box = vem::bench::bench_config(small, vem::dem::DampingKind::viscous).box;
    const auto big_box = vem::bench::bench_config(scene, vem::dem::DampingKind::viscous).box;
    for (auto& [name, st] : states) st = vem::bench::tile_state(st, small_box.edges(), a.tile, big_box);
    std::cerr << "tiled " << a.tile << "^3: " << states.begin()->second.size() << " particles\n";
  }
  const std::vector<std::pair<std::string, vem::dem::DampingKind>> dampings = {
      {"local", vem::dem::DampingKind::local}, {"viscous", vem::dem::DampingKind::viscous}};
  std::vector<Sample> samples;
  for (const auto& [name, st] : states)
    for (const auto& [dname, d] : dampings)
      for (int threads : a.threads) samples.push_back({name, dname, threads, "engine", {}, 0, 0, 0, 0, {}});
  std::vector<int> ranks;
  for (int r : a.ranks)
    if (r > 0) ranks.push_back(r);
  const bool with_liggghts = !ranks.empty() && !vem::liggghts::find_liggghts().empty();
  if (with_liggghts)
    for (const auto& [name, st] : states)
      for (const std::string& nw : a.newton)
        for (int r : ranks) {
          Sample smp{name, "viscous", r, nw == "on" ? "LIGGGHTS" : "LIGGGHTS (newton off)", {}, 0, 0, 0, 0, {}};
          smp.newton_pair = nw == "on";
          samples.push_back(smp);
        }
  else
    std::cerr << "LIGGGHTS not timed (not on PATH, or --ranks 0)\n";
  const std::string lig_dir = "runs/bench-liggghts";

  for (int rep = 0; rep < a.reps; ++rep)
    for (auto& smp : samples) {
      // Two-thread speed follows how far apart the host put the two hardware threads; measure it.
      if (smp.threads > 1) {
        const double trip = vem::bench::cache_line_round_trip_ns();  // NaN with one hardware thread
        if (std::isfinite(trip)) smp.round_trip_ns.push_back(trip);
      }
      if (smp.code != "engine") {
        // The same state, viscous damping, the same dt and skin after the same warm-up; its own
        // rebuild rule (check yes: one displacement past half the skin); time stepping only.
        vem::dem::System sys(vem::bench::bench_config(scene, vem::dem::DampingKind::viscous), states.at(smp.state));
        std::filesystem::create_directories(lig_dir);
        vem::liggghts::write_same_state_data(lig_dir + "/state.data", sys, sys.state().velocity, smp.state);
        double gamma[2] = {0, 0};
        for (std::size_t i = 0; i < sys.state().size(); ++i)
          gamma[sys.state().species[i]] = 2.0 * 0.5 / scene.t0() / sys.state().inv_mass[i];
        std::ofstream(lig_dir + "/in.bench")
            << "# vem bench: LIGGGHTS on the engine's state, viscous damping, no output while timed\n"
            << vem::liggghts::deck_header("state.data", sys.pairs(), sys.config().skin, smp.newton_pair)
            << "timestep        " << vem::liggghts::g17(sys.dt()) << "\n"
            << vem::liggghts::deck_viscous(gamma) << "run             " << kWarmUp << "\nrun             " << a.steps
            << "\nprint           \"VEM BENCH COMPLETE\"\n";
        const auto out = vem::liggghts::run_liggghts({lig_dir, "in.bench", smp.threads, "VEM BENCH COMPLETE"});
        if (out.runs.size() != 2 || out.runs.back().steps != a.steps)
          throw std::runtime_error("vem bench: " + out.log + " does not show a warm-up run and a timed run of " +
                                   std::to_string(a.steps) + " steps");
        // The timed run: LIGGGHTS' own "Loop time" (its set-up and neighbour build excluded) and
        // statistics: builds, pairs (a half list), its estimate of its arrays summed over the
        // ranks. Its deck checks the displacements at every step.
        const vem::liggghts::RunStats& timed = out.runs.back();
        const double n = static_cast<double>(sys.state().size());
        smp.rate.push_back(n * static_cast<double>(timed.steps) / timed.loop_time);
        smp.rebuilds_per_1000 = 1000.0 * static_cast<double>(timed.neighbor_builds) / static_cast<double>(timed.steps);
        smp.measurements_per_1000 = 1000.0;
        smp.contacts_per_particle = timed.neighbors_per_atom;
        smp.bytes_per_particle = timed.memory_mbytes_per_rank * 1048576.0 * smp.threads / n;
        std::cerr << "rep " << rep + 1 << "/" << a.reps << " " << smp.state << " LIGGGHTS " << smp.threads
                  << " rank(s): " << smp.rate.back() / 1e6 << " M particle-steps/s\n";
        continue;
      }
      omp_set_num_threads(smp.threads);
      vem::dem::System sys(vem::bench::bench_config(scene, damping_kind(smp)), states.at(smp.state));
      sys.advance(kWarmUp);  // warm-up: list built, caches warm
      const std::size_t builds0 = sys.neighbors().builds(), checks0 = sys.neighbors().displacement_checks();
      const auto t0 = std::chrono::steady_clock::now();
      sys.advance(a.steps);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      smp.rate.push_back(static_cast<double>(sys.state().size()) * static_cast<double>(a.steps) / wall);
      smp.rebuilds_per_1000 = 1000.0 * static_cast<double>(sys.neighbors().builds() - builds0) / static_cast<double>(a.steps);
      smp.measurements_per_1000 =
          1000.0 * static_cast<double>(sys.neighbors().displacement_checks() - checks0) / static_cast<double>(a.steps);
      smp.bytes_per_particle = static_cast<double>(sys.memory_bytes()) / static_cast<double>(sys.state().size());
      // Pairs, not entries: a full list holds each pair twice, a half list once.
      const double per_pair = sys.neighbors().kind() == vem::dem::ListKind::full ? 2.0 : 1.0;
      smp.contacts_per_particle =
          static_cast<double>(sys.neighbors().entries()) / per_pair / static_cast<double>(sys.state().size());
      std::cerr << "rep " << rep + 1 << "/" << a.reps << " " << smp.state << " " << smp.damping << " " << smp.threads
                << " thread(s): " << smp.rate.back() / 1e6 << " M particle-steps/s\n";
    }

  std::ostringstream md;
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  md << "# Engine benchmark\n\n"
     << "- command: `" << command_line << "`\n- commit: " << build_commit() << " (engine " << build_engine_id()
     << ", " << build_compiler() << ", " << build_flags() << ")\n- machine: " << vem::protocol::machine_description()
     << "\n- date: " << date << "\n- scene: N_S " << bs.structural * copies << ", N_V " << bs.voids * copies
     << (a.tile > 1 ? " (the states of N_S " + std::to_string(bs.structural) + ", N_V " + std::to_string(bs.voids) +
                          " tiled " + std::to_string(a.tile) + " x " + std::to_string(a.tile) + " x " +
                          std::to_string(a.tile) + ")"
                    : std::string())
     << ", Phi_S " << bs.phi_s << ", the paper's materials, inertia `" << vem::dem::to_string(scene.inertia) << "`, skin "
     << scene.skin << " r_S; " << a.steps << " timed steps after " << kWarmUp << " warm-up steps (both codes), " << a.reps
     << " repetitions interleaved\n- states: "
     << (a.states_file.empty() ? std::string("prepared by this binary (validation/bench/bench_state.hpp)")
                               : "read from `" + a.states_file + "`, prepared by " + prepared.prepared_by)
     << "\n"
     << "- core round trip: the time a cache line takes from one thread to the other and back, measured "
        "just before each repetition on more than one thread or rank (median, min - max); the host moves "
        "the two hardware threads, and two-thread speeds move with it (engine-reps.csv has every "
        "repetition)\n"
     << "- LIGGGHTS' columns are from its log: `Neighbor list builds` of the timed run, `Ave neighs/atom` "
        "(its half list; with `newton off` a pair across a face or a rank boundary is held on both sides; "
        "LIGGGHTS is timed with `newton on` unless the row says otherwise), and `Memory usage per processor` times the ranks (its estimate of its arrays; the "
        "engine's is the heap its arrays hold); its deck (`neigh_modify delay 0 every 1 check yes`) "
        "measures the displacements at every step\n\n"
     << "| code | state | damping | threads / ranks | median M particle-steps/s | min | max | listed pairs / particle | rebuilds / 1000 steps | displacement measurements / 1000 steps | bytes / particle | core round trip, ns |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream csv;
  csv << "code,state,damping,threads,median,min,max,listed_pairs_per_particle,rebuilds_per_1000,measurements_per_1000,bytes_per_particle\n";
  std::ostringstream reps_csv;
  reps_csv << "code,state,damping,threads,rep,rate,round_trip_ns\n";
  char line[320];
  for (const auto& s : samples) {
    const double med = median(s.rate) / 1e6, lo = *std::min_element(s.rate.begin(), s.rate.end()) / 1e6,
                 hi = *std::max_element(s.rate.begin(), s.rate.end()) / 1e6;
    char trip[64] = "-";
    if (!s.round_trip_ns.empty())
      std::snprintf(trip, sizeof trip, "%.0f (%.0f - %.0f)", median(s.round_trip_ns),
                    *std::min_element(s.round_trip_ns.begin(), s.round_trip_ns.end()),
                    *std::max_element(s.round_trip_ns.begin(), s.round_trip_ns.end()));
    std::snprintf(line, sizeof line, "| %s | %s | %s | %d | %.2f | %.2f | %.2f | %.1f | %.1f | %.1f | %.0f | %s |\n",
                  s.code.c_str(), s.state.c_str(), s.damping.c_str(), s.threads, med, lo, hi, s.contacts_per_particle,
                  s.rebuilds_per_1000, s.measurements_per_1000, s.bytes_per_particle, trip);
    md << line;
    for (std::size_t r = 0; r < s.rate.size(); ++r) {
      std::snprintf(line, sizeof line, "%s,%s,%s,%d,%zu,%.4g,", s.code.c_str(), s.state.c_str(), s.damping.c_str(),
                    s.threads, r + 1, s.rate[r]);
      reps_csv << line;
      if (r < s.round_trip_ns.size()) reps_csv << std::lround(s.round_trip_ns[r]);
      reps_csv << "\n";
    }
    std::snprintf(line, sizeof line, "%s,%s,%s,%d,%.4g,%.4g,%.4g,%.3g,%.3g,%.4g,%.4g\n", s.code.c_str(), s.state.c_str(),
                  s.damping.c_str(), s.threads, med * 1e6, lo * 1e6, hi * 1e6, s.contacts_per_particle,
                  s.rebuilds_per_1000, s.measurements_per_1000, s.bytes_per_particle);
    csv << line;
  }
  // Each repetition on more than one thread or rank against the one-thread (one-rank) median of
  // the same code, state and damping, beside the round trip measured just before it: the
  // placement of the two hardware threads is what moves these ratios (docs/performance.md).
  std::ostringstream by_rep;
  for (const auto& s : samples) {
    if (s.threads < 2) continue;
    const auto one = std::find_if(samples.begin(), samples.end(), [&](const Sample& o) {
      return o.threads == 1 && o.code == s.code && o.state == s.state && o.damping == s.damping;
    });
    if (one == samples.end()) continue;
    const double base = median(one->rate);
    for (std::size_t r = 0; r < s.rate.size() && r < s.round_trip_ns.size(); ++r) {
      std::snprintf(line, sizeof line, "| %s | %s | %s | %d | %zu | %.0f | %.2f | %.2fx |\n", s.code.c_str(),
                    s.state.c_str(), s.damping.c_str(), s.threads, r + 1, s.round_trip_ns[r], s.rate[r] / 1e6,
                    s.rate[r] / base);
      by_rep << line;
    }
  }
  if (!by_rep.str().empty())
    md << "\nEvery repetition on more than one thread or rank, against the median on one of the same code, state "
          "and damping:\n\n"
       << "| code | state | damping | threads / ranks | repetition | core round trip, ns | M particle-steps/s | "
          "against one |\n|---|---|---|---|---|---|---|---|\n"
       << by_rep.str();
  // The engine against LIGGGHTS repetition by repetition: within one repetition the two ran
  // minutes apart at most, where the medians above mix every minute of the run (on a shared
  // machine they can be taken in minutes of different speeds for the two codes).
  std::ostringstream against;
  for (const auto& e : samples) {
    if (e.code != "engine" || e.damping != "viscous") continue;
    const auto lig = std::find_if(samples.begin(), samples.end(), [&](const Sample& o) {
      return o.code == "LIGGGHTS" && o.state == e.state && o.threads == e.threads;
    });
    if (lig == samples.end() || lig->rate.size() != e.rate.size()) continue;
    std::vector<double> ratio;
    for (std::size_t r = 0; r < e.rate.size(); ++r) ratio.push_back(e.rate[r] / lig->rate[r]);
    std::ostringstream by;
    for (std::size_t r = 0; r < ratio.size(); ++r) {
      std::snprintf(line, sizeof line, "%s%.2fx", r ? ", " : "", ratio[r]);
      by << line;
    }
    std::snprintf(line, sizeof line, "| %s | %d | %s | %.2fx | %.2fx - %.2fx |\n", e.state.c_str(), e.threads,
                  by.str().c_str(), median(ratio), *std::min_element(ratio.begin(), ratio.end()),
                  *std::max_element(ratio.begin(), ratio.end()));
    against << line;
  }
  if (!against.str().empty())
    md << "\nThe engine (viscous) against LIGGGHTS on as many threads as ranks, repetition by repetition (the ratio "
          "of the two rates taken in the same repetition):\n\n"
       << "| state | threads / ranks | by repetition | median | min - max |\n|---|---|---|---|---|\n"
       << against.str();
  // Each part of the step timed on its own on the same states (phase_times.hpp), weighted by how
  // often the timed runs did it, beside the timed step.
  std::ostringstream phases, split;
  std::map<std::string, double> forces_one;  // by state and damping: the one-thread pass
  std::vector<std::pair<const Sample*, vem::bench::PhaseTimes>> team_phases;  // the split's table, after
  for (const auto& s : samples) {
    if (s.code != "engine") continue;
    omp_set_num_threads(s.threads);
    vem::dem::System sys(vem::bench::bench_config(scene, damping_kind(s)), states.at(s.state));
    sys.advance(1);
    const vem::bench::PhaseTimes p = vem::bench::time_phases(sys, 20);
    const double builds = s.rebuilds_per_1000 / 1000.0, measurements = s.measurements_per_1000 / 1000.0;
    const double sum = p.step_ns(builds, measurements), timed = 1e9 / median(s.rate);
    std::snprintf(line, sizeof line,
                  "| %s | %s | %d | %.1f | %.1f | %.0f | %.4f | %.1f | %.2f | %.1f | %.0f %% | %.1f | %.2f |\n",
                  s.state.c_str(), s.damping.c_str(), s.threads, p.forces_ns, p.update_ns, p.build_ns, builds,
                  builds * p.build_ns, p.measure_ns, measurements * p.measure_ns,
                  100.0 * builds * p.build_ns / sum, sum, sum / timed);
    phases << line;
    if (s.threads == 1) forces_one[s.state + " " + s.damping] = p.forces_ns;
    else if (p.shares_in_turn_ns > 0.0) team_phases.emplace_back(&s, p);
  }
  // Against the one-thread pass of the same state and damping, whichever order --threads gave.
  for (const auto& [s, p] : team_phases) {
    const auto one = forces_one.find(s->state + " " + s->damping);
    if (one == forces_one.end()) continue;
    std::snprintf(line, sizeof line, "| %s | %s | %d | %.1f | %.1f | %.0f %% | %.1f | %.2fx | %.2fx |\n", s->state.c_str(),
                  s->damping.c_str(), s->threads, one->second, p.shares_in_turn_ns,
                  100.0 * (p.shares_in_turn_ns / one->second - 1.0), p.forces_ns, one->second / p.forces_ns,
                  s->threads * one->second / p.shares_in_turn_ns);
    split << line;
  }
  if (!phases.str().empty())
    md << "\nWhere the step's time goes: each part timed on its own on the same state (validation/bench/phase_times.hpp; "
          "the fastest of 20 calls, ns per particle), the build and the rule's measurement weighted by how often the "
          "timed runs did them; the sum against the timed step (1 / the median above):\n\n"
       << "| state | damping | threads | forces (the pair pass) | update | one build | builds / step | builds, per step | "
          "one measurement | measurements, per step | build share | sum, ns per particle-step | sum / timed step |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
       << phases.str();
  if (!split.str().empty())
    md << "\nThe force pass's split among the threads, in work: its shares run one after another by one thread "
          "(compute_forces_shares_in_turn: the boundary entries across two threads evaluated by both, each read where "
          "its entry says), against the one-thread pass; the team's pass against it; and the most the split allows on "
          "that team (threads x the one-thread pass / the shares in turn: its shares in perfect parallel), ns per "
          "particle, the fastest of 20 calls:\n\n"
       << "| state | damping | threads | forces, one thread | the shares in turn, one thread | extra work | forces on "
          "the team | the team's gain | the most the split allows |\n|---|---|---|---|---|---|---|---|---|\n"
       << split.str();
  // The team's step part by part where it runs (step_parts.hpp), thread by thread.
  std::vector<std::pair<std::string, vem::bench::StepParts>> parts;
  for (int threads : a.threads) {
    if (threads < 2 || a.parts < 1) continue;
    const int saved = omp_get_max_threads();
    for (const auto& [name, st] : states) {
      omp_set_num_threads(threads);
      vem::dem::System sys(vem::bench::bench_config(scene, vem::dem::DampingKind::viscous), st);
      sys.advance(kWarmUp);
      if (!sys.neighbors().force_shares().split_now(sys.state().size())) continue;  // one share: nothing to part
      parts.emplace_back(name, vem::bench::time_step_parts(sys, a.steps, a.parts));
    }
    omp_set_num_threads(saved);
  }
  if (!parts.empty())
    md << "\nThe team's unchecked step part by part where it runs (validation/bench/step_parts.hpp): each thread's "
          "moments inside the step (viscous damping, ns per particle-step over the "
       << a.steps
       << " steps after the warm-up, the list rebuilt by the stepper's rule between steps and not timed), against the "
          "one-thread step (forces, then the update) over the same steps from the same state; the faster of "
       << a.parts
       << " runs of each, the core round trip measured just before (the host's placement of the threads sets what the halo's "
          "lines cost). A thread's parts add up to the team's step; its share per thread is the one-thread step "
          "over the team, what a split with no cost would give:\n\n"
       << vem::bench::step_parts_table(parts);
  // What the machine gives two threads that share nothing (two_copies.hpp), beside what the
  // engine's two threads gave in the timed runs above.
  std::ostringstream two_copies;
  if (a.copies > 0 && std::find(a.threads.begin(), a.threads.end(), 2) != a.threads.end()) {
    const int saved = omp_get_max_threads();
    for (const auto& [name, st] : states) {
      const vem::bench::TwoCopies c =
          vem::bench::time_two_copies(vem::bench::bench_config(scene, vem::dem::DampingKind::viscous), st, kWarmUp, a.steps,
                                      a.copies);
      omp_set_num_threads(saved);
      auto rate_of = [&](int threads) {
        const auto s = std::find_if(samples.begin(), samples.end(), [&](const Sample& o) {
          return o.code == "engine" && o.state == name && o.damping == "viscous" && o.threads == threads;
        });
        return s == samples.end() ? 0.0 : median(s->rate);
      };
      const double one = rate_of(1), two = rate_of(2);
      char gain[32] = "-";
      if (one > 0.0 && two > 0.0) std::snprintf(gain, sizeof gain, "%.2fx", two / one);
      std::snprintf(line, sizeof line, "| %s | viscous | %.2f | %.2f | %.2fx | %s | %s |\n", name.c_str(), c.alone_ns,
                    c.together_ns, c.ceiling(), gain, c.same_end ? "yes" : "NO");
      two_copies << line;
    }
  }
  if (!two_copies.str().empty())
    md << "\nWhat this machine gives two threads that share nothing (validation/bench/two_copies.hpp): two independent "
          "copies of the state step the timed steps at once, each on its own thread, against each alone (ns per "
          "particle-step, the fastest of "
       << a.copies
       << ", each run from the prepared state after the warm-up); the machine's ceiling for any split of one system "
          "(2 x alone / the slower at once) beside the engine's own two threads (the medians above):\n\n"
       << "| state | damping | one copy alone | two at once, the slower | the machine's ceiling | the engine's two threads "
          "| every run the same end |\n|---|---|---|---|---|---|---|\n"
       << two_copies.str();
  // The cache lines a step on several threads hands between the cores, on the model of
  // thread_traffic.hpp, for each state as the timed runs list it (after one step).
  std::ostringstream traffic;
  for (int threads : a.threads) {
    if (threads < 2) continue;
    for (const auto& [name, st] : states) {
      omp_set_num_threads(threads);
      vem::dem::System sys(vem::bench::bench_config(scene, vem::dem::DampingKind::viscous), st);
      sys.advance(1);
      if (sys.neighbors().kind() != vem::dem::ListKind::half) continue;  // the model is the half list's
      const vem::bench::ThreadTraffic t = vem::bench::thread_traffic(sys, threads);
      std::snprintf(line, sizeof line, "| %s | %d | %zu | %zu | %zu | %zu | %zu | %zu | %zu | %zu |\n", name.c_str(),
                    threads, t.particles, t.entries, t.entries_across, t.entries_twice, t.position_lines, t.force_lines,
                    t.halo_lines, t.lines());
      traffic << line;
    }
  }
  if (!traffic.str().empty())
    md << "\nCache lines one step hands between the cores, on the model of validation/bench/thread_traffic.hpp "
          "(each pass's split of the particles replayed; a line moves when a thread reads a line the other wrote, "
          "or writes one the other holds):\n\n"
       << "| state | threads | particles | list entries | entries across the threads | entries evaluated twice | "
          "position lines | force lines | halo lines | lines per step |\n|---|---|---|---|---|---|---|---|---|---|\n"
       << traffic.str();
  std::cout << md.str();
  std::filesystem::create_directories(a.out);
  std::ofstream(a.out + "/engine.md") << md.str();
  std::ofstream(a.out + "/engine.csv") << csv.str();
  std::ofstream(a.out + "/engine-reps.csv") << reps_csv.str();
  std::cerr << "written " << a.out << "/engine.md, engine.csv and engine-reps.csv\n";
  return 0;
}

}  // namespace

Command register_bench(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("bench", "Time the engine on the paper's particles (early and dense states)");
  args->structural_opt = sub->add_option("--structural", args->structural, "N_S")->capture_default_str();
  args->voids_opt = sub->add_option("--voids", args->voids, "N_V")->capture_default_str();
  sub->add_option("--steps", args->steps, "Timed steps per repetition")->capture_default_str();
  sub->add_option("--reps", args->reps, "Repetitions")->capture_default_str();
  sub->add_option("--copies", args->copies,
                  "Runs of two independent copies stepped at once, one a thread (the machine's own two-thread "
                  "ceiling; with 2 among --threads); 0: none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--parts", args->parts,
                  "Runs of the team's step part by part, each against a run of the one-thread step (with more "
                  "than one among --threads); 0: none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("-o,--out", args->out, "Output folder")->capture_default_str();
  sub->add_option("--threads", args->threads, "Thread counts to time")->delimiter(',');
  args->skin_opt = sub->add_option("--skin", args->skin, "Verlet skin in r_S (default: the scene default)");
  CLI::Option* save = sub->add_option("--save-states", args->save_states,
                  "Write the prepared states to this file and stop (for --states: an A/B of two binaries on "
                  "the same states)");
  sub->add_option("--states", args->states_file, "Time the states saved in this file (--save-states) instead of "
                                                 "preparing them")
      ->check(CLI::ExistingFile)
      ->excludes(save);
  sub->add_option("--tile", args->tile, "Time k x k x k copies of the prepared states (N times k^3)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  sub->add_option("--ranks", args->ranks, "LIGGGHTS MPI ranks to time (0: engine only)")->delimiter(',');
  sub->add_option("--newton", args->newton, "LIGGGHTS newton pair settings to time")
      ->delimiter(',')
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  return {sub, [args, command_line] {
            try {
              return run(*args, command_line);
            } catch (const std::invalid_argument& e) {  // the options or the --states file
              std::cerr << "error: " << e.what() << "\n";
              return 2;
            } catch (const std::exception& e) {
              std::cerr << "\nerror: " << e.what() << "\n";
              return 1;
            }
          }};
}

}  // namespace vem::cli
