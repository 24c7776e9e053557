#pragma once
// The statistical level of the cross-check: the same scene, the same seeds, run by the engine
// (`vem run`'s protocol, in process) and by LIGGGHTS (the translated deck); CN(q) of both from the
// project's own observable (vem::dem::coordination_number), the curve features of both from one
// curve analysis, and their differences against each engine's seed-to-seed scatter.
//
// Agreement criterion (docs/liggghts.md): for q_i and CN_i,
//   |mean_LIGGGHTS - mean_engine| <= sqrt(s_engine^2 + s_LIGGGHTS^2)
// with s the sample standard deviation over seeds: changing the engine moves the result by less
// than changing the seed does. Needs at least two seeds.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "deck.hpp"
#include "deterministic.hpp"
#include "runner.hpp"
#include "scene.hpp"

namespace vem::liggghts {

struct Curve {
  std::vector<double> q, cn;
};

// What the curve analysis returns for one curve. The quick estimate is the default; the
// curve-analysis library (validation/analysis) plugs in through CurveAnalysis.
struct CurveFeatures {
  bool found = false;
  double q_i = 0.0, cn_i = 0.0, slope = 0.0;  // slope: dCN/dq at q_i
};
using CurveAnalysis = std::function<CurveFeatures(const Curve&)>;

// vem::protocol::estimate_inflection (largest slope of a local linear fit over +-5 rows).
CurveFeatures quick_inflection(const Curve& curve);

// One run of one engine.
struct SeedRun {
  std::uint64_t seed = 0;
  Curve curve;
  double wall_time = 0.0;    // s, whole run (process for LIGGGHTS, run_scene for the engine)
  double loop_time = 0.0;    // s, LIGGGHTS' time-stepping loops only (0 for the engine)
  std::uint64_t steps = 0;   // time steps
  std::size_t particles = 0;
  int ranks = 1;             // LIGGGHTS MPI ranks, or engine threads
  std::string dir;           // run folder (kept)
};

// The scene with the damping replaced (kind, coefficient), for the "same physics" (viscous) and
// the paper's (local) comparisons.
vem::protocol::Scene with_damping(const vem::protocol::Scene& scene, vem::dem::DampingKind kind, double coefficient);
vem::protocol::Scene with_seed(const vem::protocol::Scene& scene, std::uint64_t seed);

// Runs the engine's protocol (vem::protocol::run_scene) into `dir`. Checks that the engine's time
// step and step count per row are the deck's (the translation uses the engine's rules).
SeedRun run_engine(const vem::protocol::Scene& scene, const std::string& dir, int threads = 1);

// Writes the deck into `dir`, runs LIGGGHTS on `ranks` ranks and reads CN(q) from its row dumps.
// `tamper` (tests only) may change the deck before it is written.
SeedRun run_liggghts_scene(const vem::protocol::Scene& scene, const std::string& dir, int ranks = 1,
                           const std::function<void(Deck&)>& tamper = {});
// CN(q) from a deck folder that LIGGGHTS completed.
Curve read_liggghts_curve(const Deck& deck, const std::string& dir);

// A deck folder that LIGGGHTS finished elsewhere (a cluster): checks that its in.vem is the deck
// of `scene` (the seed is read from the deck's header), then reads CN(q) from its rows.
Curve read_finished_deck(const vem::protocol::Scene& scene, const std::string& dir, std::uint64_t* seed = nullptr);
// q,cn per row (17 digits).
void write_curve_csv(const Curve& curve, const std::string& path);

// Mean and sample standard deviation of one feature over seeds, per engine.
struct Comparison {
  double mean_a = 0, sd_a = 0, mean_b = 0, sd_b = 0;
  std::size_t n = 0;
  double delta() const { return mean_b - mean_a; }
  double combined() const;  // sqrt(sd_a^2 + sd_b^2)
  bool within() const;      // |delta| <= combined
};
Comparison compare_values(const std::vector<double>& a, const std::vector<double>& b);

// Both engines' runs of one damping mode and their comparison.
struct ModeComparison {
  vem::dem::DampingKind damping = vem::dem::DampingKind::viscous;
  double coefficient = 0.0;
  std::string label_a = "engine", label_b = "LIGGGHTS";
  std::vector<SeedRun> a, b;                 // per seed, same order
  std::vector<CurveFeatures> features_a, features_b;
  // On the common q grid (the shortest curve's rows).
  std::vector<double> q, mean_a, sd_a, mean_b, sd_b;
  double max_delta_cn = 0.0;    // max_q |mean_b(q) - mean_a(q)|
  double q_at_max_delta = 0.0;
  double scatter_at_max_delta = 0.0;  // sqrt(sd_a^2 + sd_b^2) at that q
  double max_scatter = 0.0;           // max_q sqrt(sd_a^2 + sd_b^2)
  double max_paired_delta_cn = 0.0;   // max over seeds and q of |cn_b - cn_a| (same start)
  Comparison q_i, cn_i, slope;
  bool agree() const { return q_i.within() && cn_i.within(); }
};

ModeComparison compare_runs(std::vector<SeedRun> a, std::vector<SeedRun> b, const CurveAnalysis& analysis);

struct CrosscheckOptions {
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  int ranks = 1;            // LIGGGHTS MPI ranks
  int threads = 1;          // engine threads
  // Damping modes: {kind, coefficient}. Default: viscous zeta 0.5 (same physics) and the paper's
  // local d 0.7 (engine) against its LIGGGHTS emulation.
  std::vector<std::pair<vem::dem::DampingKind, double>> modes = {{vem::dem::DampingKind::viscous, 0.5},
                                                                 {vem::dem::DampingKind::local, 0.7}};
  int rank_check = 0;       // > 1: rerun the first mode's LIGGGHTS runs on this many ranks
  bool deterministic = true;  // the same-state checks on the first engine run's final state
  int deterministic_steps = 50;
  std::string work_dir = "runs/crosscheck";
  CurveAnalysis analysis = quick_inflection;
  std::string analysis_name = "quick estimate: largest slope of a local linear fit over +-5 rows";
  std::function<void(const std::string&)> log;
};

struct CrosscheckResult {
  vem::protocol::Scene scene;
  CrosscheckOptions options;
  std::vector<ModeComparison> modes;
  ModeComparison ranks;  // LIGGGHTS on 1 rank (a) vs rank_check ranks (b); empty when not asked
  bool has_ranks = false;
  std::vector<SameStateResult> same_state;
  std::string liggghts_version;
};

CrosscheckResult run_crosscheck(const vem::protocol::Scene& scene, const CrosscheckOptions& options);

// The deterministic thresholds (docs/liggghts.md).
inline constexpr double kForceTolerance = 1e-10;       // relative, per particle
inline constexpr double kTrajectoryTolerance = 1e-8;   // |dx| / r_S over the steps

struct ReportContext {
  std::string command, commit, machine, date, scene_file, scene_hash;
};

// Writes REPORT.md, summary.json, curves_<mode>.csv, features.csv, same_state.csv and the CN(q)
// plots (gnuplot script, and png/svg when gnuplot is on PATH) into `dir`; copies the first
// LIGGGHTS deck as deck_example/. Returns the report's path.
std::string write_report(const CrosscheckResult& result, const ReportContext& context, const std::string& dir);

}  // namespace vem::liggghts
