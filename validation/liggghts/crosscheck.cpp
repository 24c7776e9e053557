#include "crosscheck.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "dem/observables.hpp"
#include "inflection_estimate.hpp"
#include "protocol.hpp"

namespace vem::liggghts {

namespace fs = std::filesystem;
using vem::protocol::Scene;

namespace {

void say(const CrosscheckOptions& o, const std::string& m) {
  if (o.log) o.log(m);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

std::string liggghts_version_of(const std::string& log) {
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("LIGGGHTS (Version", 0) == 0) return line;
  return "";
}

}  // namespace

CurveFeatures quick_inflection(const Curve& c) {
  const auto e = vem::protocol::estimate_inflection(c.q, c.cn);
  return {e.found, e.q_i, e.cn_i, e.slope};
}

Scene with_damping(const Scene& scene, vem::dem::DampingKind kind, double coefficient) {
  Scene s = scene;
  s.damping = kind;
  s.damping_coefficient = coefficient;
  return s;
}

Scene with_seed(const Scene& scene, std::uint64_t seed) {
  Scene s = scene;
  s.seed = seed;
  return s;
}

SeedRun run_engine(const Scene& scene, const std::string& dir, int threads) {
  Scene s = scene;
  s.record.positions = false;
  s.record.snapshots.at_inflection = false;
  const Deck deck = make_deck(s);  // refuses what LIGGGHTS cannot run the same way
  vem::protocol::RunOptions o;
  o.dir = dir;
  o.force = true;
  o.threads = std::max(1, threads);
  o.scene_file = "(vem crosscheck)";
  o.command_line = "vem crosscheck (engine side)";
  omp_set_num_threads(o.threads);
  const auto res = vem::protocol::run_scene(s, o);
  SeedRun r;
  r.seed = s.seed;
  r.wall_time = res.wall_time;
  r.steps = res.total_steps;
  r.particles = static_cast<std::size_t>(s.structural.count + s.voids.count);
  r.ranks = o.threads;
  r.dir = dir;
  for (const auto& row : res.curve) {
    r.curve.q.push_back(row.q);
    r.curve.cn.push_back(row.cn);
  }
  // The deck is built with the engine's rules: its time steps and step counts must be the run's.
  std::uint64_t growth_steps = 0;
  for (const auto& st : deck.growth) growth_steps += st.steps;
  if (!res.curve.empty() && res.curve[0].steps != growth_steps)
    throw TranslationError("the deck's growth has " + std::to_string(growth_steps) + " steps, the engine ran " +
                           std::to_string(res.curve[0].steps) + ": the translation does not follow the engine");
  for (std::size_t c = 1; c < res.curve.size() && c <= deck.expansion.size(); ++c) {
    const auto& st = deck.expansion[c - 1];
    if (res.curve[c].steps != st.steps || res.curve[c].dt != st.dt) {
      std::ostringstream m;
      m.precision(17);
      m << "cycle " << c << ": the deck has dt " << st.dt << " s and " << st.steps << " steps, the engine "
        << res.curve[c].dt << " s and " << res.curve[c].steps << ": the translation does not follow the engine";
      throw TranslationError(m.str());
    }
  }
  return r;
}

Curve read_liggghts_curve(const Deck& deck, const std::string& dir) {
  const Scene& s = deck.scene;
  Curve c;
  const double cut = (1.0 + s.record.cn_epsilon) * 2.0 * s.structural.radius;
  for (std::size_t row = 0; row <= deck.expansion.size(); ++row) {
    const std::string path = (fs::path(dir) / "rows" / ("row_" + std::to_string(row) + ".dump")).string();
    if (!fs::exists(path))
      throw LiggghtsError(path + ": missing (LIGGGHTS did not write row " + std::to_string(row) + "; see " + dir +
                          "/log.liggghts)");
    const Dump d = read_dump(path);
    if (d.rows.size() != static_cast<std::size_t>(s.structural.count))
      throw LiggghtsError(path + ": " + std::to_string(d.rows.size()) + " structural atoms, expected " +
                          std::to_string(s.structural.count));
    const auto p = dump_positions(d, deck.start.box);
    const std::vector<std::uint8_t> species(p.size(), 0);
    c.q.push_back(s.voids.start_q + static_cast<double>(row) * s.increment());
    c.cn.push_back(vem::dem::coordination_number(p, species, deck.start.box, 0, cut));
  }
  return c;
}

Curve read_finished_deck(const Scene& scene, const std::string& dir, std::uint64_t* seed_out) {
  const fs::path in = fs::path(dir) / "in.vem";
  std::ifstream f(in);
  if (!f) throw LiggghtsError(in.string() + ": no deck here");
  std::stringstream text;
  text << f.rdbuf();
  const std::string deck_text = text.str();
  const auto at = deck_text.find("\n# Seed ");
  if (at == std::string::npos) throw LiggghtsError(in.string() + ": not a deck written by vem (no \"# Seed\" line)");
  const std::uint64_t seed = std::stoull(deck_text.substr(at + 8));
  const Deck deck = make_deck(with_seed(scene, seed));
  if (deck_input(deck) != deck_text)
    throw LiggghtsError(in.string() + ": this deck was not written for this scene (seed " + std::to_string(seed) +
                        "): regenerate it with `vem crosscheck SCENE --deck-only`");
  if (seed_out) *seed_out = seed;
  return read_liggghts_curve(deck, dir);
}

void write_curve_csv(const Curve& c, const std::string& path) {
  std::ofstream o(path);
  o << "q,cn\n";
  o.precision(17);
  for (std::size_t k = 0; k < c.q.size(); ++k) o << c.q[k] << "," << c.cn[k] << "\n";
  o.close();
  if (!o) throw std::runtime_error(path + ": cannot write");
}

SeedRun run_liggghts_scene(const Scene& scene, const std::string& dir, int ranks,
                           const std::function<void(Deck&)>& tamper) {
  Deck deck = make_deck(scene);
  if (tamper) tamper(deck);
  write_deck(deck, dir);
  const auto out = run_liggghts({dir, "in.vem", ranks, "VEM DECK COMPLETE"});
  SeedRun r;
  r.seed = scene.seed;
  r.curve = read_liggghts_curve(deck, dir);
  r.wall_time = out.wall_time;
  r.loop_time = out.loop_time();
  r.steps = out.steps();
  r.particles = deck.start.position.size();
  r.ranks = ranks;
  r.dir = dir;
  if (out.steps() != deck.total_steps())
    throw LiggghtsError(dir + "/log.liggghts: LIGGGHTS reports " + std::to_string(out.steps()) +
                        " steps, the deck asks for " + std::to_string(deck.total_steps()));
  return r;
}

double Comparison::combined() const { return std::sqrt(sd_a * sd_a + sd_b * sd_b); }
bool Comparison::within() const { return std::isfinite(delta()) && std::abs(delta()) <= combined(); }

Comparison compare_values(const std::vector<double>& a, const std::vector<double>& b) {
  Comparison c;
  c.mean_a = mean(a);
  c.sd_a = sample_sd(a);
  c.mean_b = mean(b);
  c.sd_b = sample_sd(b);
  c.n = std::min(a.size(), b.size());
  return c;
}

ModeComparison compare_runs(std::vector<SeedRun> a, std::vector<SeedRun> b, const CurveAnalysis& analysis) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("compare_runs: one run per seed on each side");
  ModeComparison m;
  std::size_t rows = std::numeric_limits<std::size_t>::max();
  for (const auto& r : a) rows = std::min(rows, r.curve.q.size());
  for (const auto& r : b) rows = std::min(rows, r.curve.q.size());
  auto cut = [rows](SeedRun& r) {
    r.curve.q.resize(rows);
    r.curve.cn.resize(rows);
  };
  for (auto& r : a) cut(r);
  for (auto& r : b) cut(r);
  m.q = a.front().curve.q;
  for (std::size_t k = 0; k < rows; ++k) {
    std::vector<double> ca, cb;
    for (const auto& r : a) ca.push_back(r.curve.cn[k]);
    for (const auto& r : b) cb.push_back(r.curve.cn[k]);
    m.mean_a.push_back(mean(ca));
    m.sd_a.push_back(sample_sd(ca));
    m.mean_b.push_back(mean(cb));
    m.sd_b.push_back(sample_sd(cb));
    const double d = std::abs(m.mean_b[k] - m.mean_a[k]);
    const double sc = std::sqrt(m.sd_a[k] * m.sd_a[k] + m.sd_b[k] * m.sd_b[k]);
    m.max_scatter = std::max(m.max_scatter, sc);
    if (k == 0 || d > m.max_delta_cn) {
      m.max_delta_cn = d;
      m.q_at_max_delta = m.q[k];
      m.scatter_at_max_delta = sc;
    }
    for (std::size_t s = 0; s < a.size(); ++s)
      m.max_paired_delta_cn = std::max(m.max_paired_delta_cn, std::abs(cb[s] - ca[s]));
  }
  std::vector<double> qa, qb, ca, cb, sa, sb;
  for (const auto& r : a) {
    const auto f = analysis(r.curve);
    if (!f.found) throw std::runtime_error("curve analysis found no inflection in the engine's curve (seed " + std::to_string(r.seed) + ")");
    m.features_a.push_back(f);
    qa.push_back(f.q_i);
    ca.push_back(f.cn_i);
    sa.push_back(f.slope);
  }
  for (const auto& r : b) {
    const auto f = analysis(r.curve);
    if (!f.found) throw std::runtime_error("curve analysis found no inflection in the LIGGGHTS curve (seed " + std::to_string(r.seed) + ")");
    m.features_b.push_back(f);
    qb.push_back(f.q_i);
    cb.push_back(f.cn_i);
    sb.push_back(f.slope);
  }
  m.q_i = compare_values(qa, qb);
  m.cn_i = compare_values(ca, cb);
  m.slope = compare_values(sa, sb);
  m.a = std::move(a);
  m.b = std::move(b);
  return m;
}

CrosscheckResult run_crosscheck(const Scene& scene, const CrosscheckOptions& o) {
  if (o.seeds.size() < 2) throw std::invalid_argument("vem crosscheck: at least two seeds (the scatter is over seeds)");
  (void)make_deck(scene);  // refuse early, before any run
  if (find_liggghts().empty())
    throw LiggghtsError("liggghts is not on PATH (Debian package `liggghts`; scripts/install-deps.sh installs it)");
  CrosscheckResult res;
  res.scene = scene;
  res.options = o;
  const fs::path work(o.work_dir);
  std::string first_engine_final;
  for (std::size_t mi = 0; mi < o.modes.size(); ++mi) {
    const auto [kind, coefficient] = o.modes[mi];
    const Scene sm = with_damping(scene, kind, coefficient);
    const std::string tag = vem::dem::to_string(kind);
    std::vector<SeedRun> e, l;
    for (std::uint64_t seed : o.seeds) {
      const Scene ss = with_seed(sm, seed);
      const fs::path dir = work / tag / ("seed_" + std::to_string(seed));
      say(o, "  " + tag + " seed " + std::to_string(seed) + ": engine ...");
      e.push_back(run_engine(ss, (dir / "engine").string(), o.threads));
      say(o, "  " + tag + " seed " + std::to_string(seed) + ": LIGGGHTS on " + std::to_string(o.ranks) + " rank(s) ...");
      l.push_back(run_liggghts_scene(ss, (dir / "liggghts").string(), o.ranks));
      if (res.liggghts_version.empty()) res.liggghts_version = liggghts_version_of(l.back().dir + "/log.liggghts");
      if (first_engine_final.empty()) first_engine_final = (dir / "engine" / "snapshots" / "final.data").string();
    }
    if (mi == 0 && o.rank_check > 1) {
      std::vector<SeedRun> k;
      for (std::uint64_t seed : o.seeds) {
        const fs::path dir = work / tag / ("seed_" + std::to_string(seed)) / ("liggghts_np" + std::to_string(o.rank_check));
        say(o, "  " + tag + " seed " + std::to_string(seed) + ": LIGGGHTS on " + std::to_string(o.rank_check) + " ranks ...");
        k.push_back(run_liggghts_scene(with_seed(sm, seed), dir.string(), o.rank_check));
      }
      res.ranks = compare_runs(l, k, o.analysis);
      res.ranks.damping = kind;
      res.ranks.coefficient = coefficient;
      res.ranks.label_a = "LIGGGHTS " + std::to_string(o.ranks) + " rank" + (o.ranks == 1 ? "" : "s");
      res.ranks.label_b = "LIGGGHTS " + std::to_string(o.rank_check) + " ranks";
      res.has_ranks = true;
    }
    ModeComparison m = compare_runs(std::move(e), std::move(l), o.analysis);
    m.damping = kind;
    m.coefficient = coefficient;
    res.modes.push_back(std::move(m));
  }
  if (o.deterministic && !first_engine_final.empty()) {
    const auto packing = vem::protocol::read_lammps_data(first_engine_final);
    const double v_scale = 1e-3 * scene.structural.radius / scene.t0();
    const auto cases = same_state_cases(packing, v_scale, 12345);
    const std::pair<vem::dem::DampingKind, double> dampings[] = {
        {vem::dem::DampingKind::none, 0.0}, {vem::dem::DampingKind::viscous, 0.5}, {vem::dem::DampingKind::local, 0.7}};
    for (const auto& [kind, coefficient] : dampings)
      for (const auto& c : cases) {
        const std::string tag = c.name + "_" + vem::dem::to_string(kind);
        say(o, "  same state " + tag + " ...");
        res.same_state.push_back(compare_same_state(scene, c, {kind, coefficient, scene.t0(), {}}, o.deterministic_steps,
                                                    (work / "same_state" / tag).string(), o.ranks));
      }
  }
  return res;
}

}  // namespace vem::liggghts
