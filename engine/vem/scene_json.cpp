#include "scene_json.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace vem::protocol {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Densest packing of equal spheres (Kepler): no structural fraction above this can exist.
constexpr double kMaxPacking = 0.74048;
// The paper's largest structural fraction; above it a run is possible but unexplored.
constexpr double kPaperMaxPhiS = 0.55;

Material read_material(JsonReader& r, const Material& d) {
  Material m;
  m.density = r.number("density", d.density, 0.0, kInf, true);
  m.k_n = r.number("k_n", d.k_n, 0.0, kInf, true);
  m.k_s = r.number("k_s", d.k_s, 0.0, kInf);
  m.mu = r.number("mu", d.mu, 0.0, kInf);
  return m;
}

RelaxationSpec read_relaxation(JsonReader r, const RelaxationSpec& d) {
  RelaxationSpec x;
  x.mode = r.choice("mode", d.mode == RelaxationSpec::Mode::fixed ? "fixed" : "adaptive",
                    {"adaptive", "fixed"}) == "fixed"
               ? RelaxationSpec::Mode::fixed
               : RelaxationSpec::Mode::adaptive;
  x.length = r.number("length", d.length, 0.0, kInf);
  x.tol_F = r.number("tol_F", d.tol_F, 0.0, kInf, true);
  x.tol_delta = r.number("tol_delta", d.tol_delta, 0.0, kInf, true);
  x.min_length = r.number("min_length", d.min_length, 0.0, kInf);
  x.cap = r.number("cap", d.cap, 0.0, kInf, true);
  x.check_every = r.number("check_every", d.check_every, 0.0, kInf, true);
  if (x.min_length > x.cap) r.fail("min_length", std::to_string(x.min_length), "a value <= cap");
  r.finish();
  return x;
}

nlohmann::json relaxation_json(const RelaxationSpec& x) {
  return {{"mode", x.mode == RelaxationSpec::Mode::fixed ? "fixed" : "adaptive"},
          {"length", x.length},
          {"tol_F", x.tol_F},
          {"tol_delta", x.tol_delta},
          {"min_length", x.min_length},
          {"cap", x.cap},
          {"check_every", x.check_every}};
}

nlohmann::json material_json(const Material& m) {
  return {{"density", m.density}, {"k_n", m.k_n}, {"k_s", m.k_s}, {"mu", m.mu}};
}

}  // namespace

ParsedScene parse_scene(const nlohmann::json& document, const std::string& file) {
  ParsedScene out;
  Scene& s = out.scene;
  const Scene d;
  JsonReader root(document, file, "");
  s.description = root.text("description", "");

  {
    JsonReader r = root.object("structural");
    s.structural.count = r.integer("count", d.structural.count, 1, 100'000'000);
    s.structural.radius = r.number("radius", d.structural.radius, 0.0, kInf, true);
    s.structural.volume_fraction = r.number("volume_fraction", d.structural.volume_fraction, 0.0, 1.0, true);
    if (s.structural.volume_fraction > kMaxPacking)
      r.fail("volume_fraction", std::to_string(s.structural.volume_fraction),
             "a structural volume fraction <= 0.7405 (no packing of equal spheres is denser)");
    if (s.structural.volume_fraction > kPaperMaxPhiS)
      out.warnings.push_back(file + ": /structural/volume_fraction " +
                             std::to_string(s.structural.volume_fraction) +
                             " is above the paper's range (0.2 - 0.55)");
    s.structural.material = read_material(r, d.structural.material);
    r.finish();
  }
  {
    JsonReader r = root.object("voids");
    s.voids.count = r.integer("count", d.voids.count, 0, 100'000'000);
    s.voids.start_q = r.number("start_q", d.voids.start_q, 0.0, kInf, true);
    s.voids.material = read_material(r, d.voids.material);
    s.voids.insert = r.choice("insert", "start", {"start", "after_growth"}) == "start"
                         ? VoidInsertion::start
                         : VoidInsertion::after_growth;
    r.finish();
  }
  {
    JsonReader r = root.object("damping");
    const std::string kind = r.choice("kind", "local", {"local", "viscous", "none", "fire"});
    s.damping = kind == "local"     ? vem::dem::DampingKind::local
                : kind == "viscous" ? vem::dem::DampingKind::viscous
                : kind == "fire"    ? vem::dem::DampingKind::fire
                                    : vem::dem::DampingKind::none;
    if (s.damping == vem::dem::DampingKind::fire) {
      // FIRE is a minimiser: no damping coefficient, its own parameters (dem/stepper.hpp).
      const vem::dem::FireParams f{};
      s.fire.n_delay = static_cast<int>(r.integer("n_delay", f.n_delay, 0, 1'000'000));
      s.fire.f_inc = r.number("f_inc", f.f_inc, 1.0, 2.0);
      s.fire.f_dec = r.number("f_dec", f.f_dec, 0.0, 1.0, true, true);
      s.fire.alpha_start = r.number("alpha_start", f.alpha_start, 0.0, 1.0, false, true);
      s.fire.f_alpha = r.number("f_alpha", f.f_alpha, 0.0, 1.0, true);
      s.fire.dt_max = r.number("dt_max", f.dt_max, 1.0, 10.0);
      s.fire.dt_min = r.number("dt_min", f.dt_min, 0.0, 1.0, true);
      if (s.structural.material.mu > 0.0 || s.voids.material.mu > 0.0)
        r.fail("kind", "\"fire\" with friction (mu > 0)", "a frictionless scene: FIRE has no rotation to steer");
    } else {
      const double fallback = s.damping == vem::dem::DampingKind::viscous ? 0.5 : 0.7;
      s.damping_coefficient = r.number("coefficient", fallback, 0.0,
                                       s.damping == vem::dem::DampingKind::local ? 1.0 : kInf, false,
                                       s.damping == vem::dem::DampingKind::local);
    }
    r.finish();
  }
  {
    JsonReader r = root.object("inertia");
    const std::string rule = r.choice("rule", "floor", {"physical", "floor", "uniform_dt"});
    s.inertia = rule == "physical" ? vem::dem::InertiaKind::physical
                : rule == "floor"  ? vem::dem::InertiaKind::floor
                                   : vem::dem::InertiaKind::uniform_dt;
    s.inertia_floor_q = r.number("floor_q", d.inertia_floor_q, 0.0, kInf, true);
    r.finish();
  }
  {
    JsonReader r = root.object("time_step");
    s.dt_safety = r.number("safety", d.dt_safety, 0.0, 2.0, true);
    s.coordination_bound = r.number("coordination_bound", d.coordination_bound, 1.0, kInf);
    r.finish();
  }
  {
    JsonReader r = root.object("neighbor");
    s.skin = r.number("skin", d.skin, 0.0, kInf, true);
    r.finish();
  }
  {
    JsonReader r = root.object("growth");
    s.growth.steps = static_cast<int>(r.integer("steps", d.growth.steps, 0, 100000));
    s.growth.relaxation = read_relaxation(r.object("relaxation"), d.growth.relaxation);
    r.finish();
  }
  {
    JsonReader r = root.object("expansion");
    s.expansion.increment_q = r.number("increment_q", s.voids.start_q, 0.0, kInf, true);
    s.expansion.q_max = r.number("q_max", d.expansion.q_max, 0.0, kInf, true);
    JsonReader e = r.object("energy_stop");
    s.expansion.energy_threshold = e.number("threshold", d.expansion.energy_threshold, 0.0, kInf);
    if (e.has("cycles"))
      e.fail("cycles", "a count of cycles",
             "q_past, a distance in q (a count of cycles stopped too close to the inflection at fine increments)");
    s.expansion.energy_q_past = e.number("q_past", d.expansion.energy_q_past, 0.0, kInf);
    e.finish();
    s.expansion.relaxation = read_relaxation(r.object("relaxation"), d.expansion.relaxation);
    r.finish();
  }
  s.seed = static_cast<std::uint64_t>(root.integer("seed", static_cast<std::int64_t>(d.seed), 0,
                                                   std::numeric_limits<std::int64_t>::max()));
  {
    JsonReader r = root.object("record");
    s.record.cn_epsilon = r.number("cn_epsilon", d.record.cn_epsilon, 0.0, 1.0);
    s.record.positions = r.boolean("positions", d.record.positions);
    JsonReader snap = r.object("snapshots");
    s.record.snapshots.q = snap.numbers("q", 0.0, kInf);
    s.record.snapshots.at_inflection = snap.boolean("at_inflection", d.record.snapshots.at_inflection);
    snap.finish();
    r.finish();
  }
  s.checkpoint_every = static_cast<int>(root.integer("checkpoint_every", d.checkpoint_every, 1, 1000000));
  s.blowup_energy = root.number("blowup_energy", d.blowup_energy, 0.0, kInf, true);
  s.placement_tries = static_cast<int>(root.integer("placement_tries", d.placement_tries, 1, 100000000));
  root.finish();

  // Contradictions and impossibilities.
  if (s.voids.count > 0 && s.voids.start_q >= s.expansion.q_max)
    throw InputError(file + ": /voids/start_q: expected a value below /expansion/q_max (" +
                     std::to_string(s.expansion.q_max) + "), found " + std::to_string(s.voids.start_q));
  if (s.voids.count == 0 && s.growth.steps == 0)
    throw InputError(file + ": /voids/count: expected voids (> 0) or structural growth (/growth/steps > 0), "
                     "found neither: the run would do nothing");
  {
    // Minimum image, checked now so that no run starts that must stop later: the largest radius
    // ever reached is max(r_S, q_last r_S), q_last the first q = start_q + k increment_q at or past
    // q_max (the last increment may overshoot q_max), and it must satisfy 2 r + skin < l/2.
    const double l = s.box_edge();
    double q_last = s.expansion.q_max;
    if (s.voids.count > 0) {
      const double k = std::ceil((s.expansion.q_max - 1e-12 - s.voids.start_q) / s.increment());
      q_last = std::max(q_last, s.voids.start_q + std::max(0.0, k) * s.increment());
    }
    const double r_max = s.structural.radius * (s.voids.count > 0 ? std::max(1.0, q_last) : 1.0);
    const double reach = 2 * r_max + s.skin * s.structural.radius;
    if (reach >= l / 2) {
      std::ostringstream m;
      m << file << ": /structural/count: the box of edge " << l / s.structural.radius
        << " r_S (Eq. 6) is too small for minimum image: 2 r_max + skin = " << reach / s.structural.radius
        << " r_S must stay below l/2 = " << l / 2 / s.structural.radius
        << " r_S (r_max = " << r_max / s.structural.radius
        << " r_S from /expansion/q_max and the last /expansion/increment_q); use more structural particles or a "
           "smaller q_max";
      throw InputError(m.str());
    }
  }
  return out;
}

ParsedScene load_scene(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not a scene file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scene file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/false);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for numbers beyond a double (1e400)
    throw InputError(path + ": malformed JSON: " + e.what());
  } catch (const std::ios_base::failure& e) {
    throw InputError(path + ": cannot read the scene file: " + e.what());
  }
  return parse_scene(doc, path);
}

nlohmann::json scene_to_json(const Scene& s) {
  nlohmann::json j;
  j["description"] = s.description;
  j["structural"] = material_json(s.structural.material);
  j["structural"]["count"] = s.structural.count;
  j["structural"]["radius"] = s.structural.radius;
  j["structural"]["volume_fraction"] = s.structural.volume_fraction;
  j["voids"] = material_json(s.voids.material);
  j["voids"]["count"] = s.voids.count;
  j["voids"]["start_q"] = s.voids.start_q;
  j["voids"]["insert"] = s.voids.insert == VoidInsertion::start ? "start" : "after_growth";
  if (s.damping == vem::dem::DampingKind::fire)
    j["damping"] = {{"kind", "fire"},           {"n_delay", s.fire.n_delay},
                    {"f_inc", s.fire.f_inc},     {"f_dec", s.fire.f_dec},
                    {"alpha_start", s.fire.alpha_start}, {"f_alpha", s.fire.f_alpha},
                    {"dt_max", s.fire.dt_max},   {"dt_min", s.fire.dt_min}};
  else
    j["damping"] = {{"kind", vem::dem::to_string(s.damping)}, {"coefficient", s.damping_coefficient}};
  j["inertia"] = {{"rule", vem::dem::to_string(s.inertia)}, {"floor_q", s.inertia_floor_q}};
  j["time_step"] = {{"safety", s.dt_safety}, {"coordination_bound", s.coordination_bound}};
  j["neighbor"] = {{"skin", s.skin}};
  j["growth"] = {{"steps", s.growth.steps}, {"relaxation", relaxation_json(s.growth.relaxation)}};
  j["expansion"] = {{"increment_q", s.increment()},
                    {"q_max", s.expansion.q_max},
                    {"energy_stop", {{"threshold", s.expansion.energy_threshold},
                                     {"q_past", s.expansion.energy_q_past}}},
                    {"relaxation", relaxation_json(s.expansion.relaxation)}};
  j["seed"] = s.seed;
  j["record"] = {{"cn_epsilon", s.record.cn_epsilon},
                 {"positions", s.record.positions},
                 {"snapshots", {{"q", s.record.snapshots.q}, {"at_inflection", s.record.snapshots.at_inflection}}}};
  j["checkpoint_every"] = s.checkpoint_every;
  j["blowup_energy"] = s.blowup_energy;
  j["placement_tries"] = s.placement_tries;
  return j;
}

std::string scene_hash(const Scene& scene) {
  const std::string text = scene_to_json(scene).dump();
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace vem::protocol
