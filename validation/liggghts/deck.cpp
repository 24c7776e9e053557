#include "deck.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "binary_io.hpp"
#include "dem/inertia.hpp"
#include "dem/rng.hpp"
#include "placement.hpp"

namespace vem::liggghts {

namespace fs = std::filesystem;
using vem::dem::Vec3;
using vem::protocol::Scene;

namespace {

constexpr std::uint8_t kS = 0, kV = 1;

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// The engine's step count for a fixed relaxation (engine/vem/relaxation.cpp, steps_for).
std::uint64_t fixed_steps(double length_t0, double t0, double dt) {
  return static_cast<std::uint64_t>(std::ceil(length_t0 * t0 / dt - 1e-9));
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream o(p);
  o << text;
  o.close();
  if (!o) throw TranslationError(p.string() + ": cannot write");
}

// One value per line: the file-style variables of the stage loop read one line per `next`.
template <class F>
std::string column(const std::vector<Stage>& stages, F&& value) {
  std::string s;
  for (const auto& st : stages) s += value(st) + "\n";
  return s;
}

}  // namespace

std::string g17(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::uint64_t Deck::total_steps() const {
  std::uint64_t n = 0;
  for (const auto& s : growth) n += s.steps;
  for (const auto& s : expansion) n += s.steps;
  return n;
}


vem::protocol::Snapshot initial_placement(const Scene& s) {
  const auto cfg = engine_config(s);
  vem::dem::Random rng(s.seed);
  const double r0 = s.structural.radius / (s.growth.steps + 1);
  std::vector<Vec3> centres;
  std::vector<double> radii;
  vem::protocol::place_without_overlap(cfg.box, rng, {s.structural.count, r0, s.placement_tries}, centres,
                                       radii, "structural");
  std::vector<std::uint8_t> species(centres.size(), kS);
  if (s.voids.insert == vem::protocol::VoidInsertion::start && s.voids.count > 0) {
    vem::protocol::place_without_overlap(cfg.box, rng,
                                         {s.voids.count, s.voids.start_q * s.structural.radius, s.placement_tries},
                                         centres, radii, "void");
    species.resize(centres.size(), kV);
  }
  const auto n_s = static_cast<std::size_t>(s.structural.count);
  vem::protocol::order_spatially(cfg.box, centres, radii, 0, n_s);  // as the engine's protocol
  vem::protocol::order_spatially(cfg.box, centres, radii, n_s, centres.size());
  vem::protocol::Snapshot snap;
  snap.box = cfg.box;
  snap.position = centres;
  snap.radius = radii;
  snap.species = species;
  snap.species_names = {"S", "V"};
  snap.species_density = {s.structural.material.density, s.voids.material.density};
  snap.comment = "VEM placement, seed " + std::to_string(s.seed);
  return snap;
}

void stage_inertia(const Scene& s, Stage& st) {
  const auto cfg = engine_config(s);
  // One particle per species present is enough: each species has a single radius at any stage,
  // and the engine's rules (physical, floor, uniform_dt) depend only on radius and species.
  vem::dem::ParticleState ps;
  const bool voids = s.voids.count > 0;
  ps.resize(voids ? 2 : 1, false);
  ps.radius[0] = st.radius[kS];
  ps.species[0] = kS;
  if (voids) {
    ps.radius[1] = st.radius[kV];
    ps.species[1] = kV;
  }
  vem::dem::assign_masses(ps, cfg.species, cfg.inertia);
  st.dt = vem::dem::critical_time_step(ps, vem::dem::PairTable(cfg.species), cfg.time_step);
  for (std::size_t a = 0; a < 2; ++a) {
    const std::size_t k = voids ? a : 0;
    st.mass[a] = 1.0 / ps.inv_mass[k];
    if (!voids && a == kV) st.mass[a] = cfg.species[kV].density * sphere_volume(st.radius[kV]);
    st.density[a] = st.mass[a] / sphere_volume(st.radius[a]);
    st.gamma[a] = s.damping == vem::dem::DampingKind::viscous
                      ? 2.0 * s.damping_coefficient / s.t0() * st.mass[a]
                      : 0.0;
  }
}

Deck make_deck(const Scene& s, int max_cycles) {
  using Mode = vem::protocol::RelaxationSpec::Mode;
  if (s.growth.steps > 0 && s.growth.relaxation.mode != Mode::fixed)
    throw TranslationError(
        "/growth/relaxation/mode is \"adaptive\": LIGGGHTS cannot evaluate the engine's stop rule "
        "(unbalanced force, overlap); use \"fixed\" relaxation for a cross-check");
  if (s.voids.count > 0 && s.expansion.relaxation.mode != Mode::fixed)
    throw TranslationError(
        "/expansion/relaxation/mode is \"adaptive\": LIGGGHTS cannot evaluate the engine's stop rule "
        "(unbalanced force, overlap); use \"fixed\" relaxation for a cross-check");
  if (s.structural.material.mu > 0 || s.voids.material.mu > 0)
    throw TranslationError(
        "friction (mu > 0) is not translated: the cross-check covers the paper's frictionless model "
        "(hooke/stiffness, tangential no_history, zero friction)");
  if (s.damping == vem::dem::DampingKind::fire)
    throw TranslationError(
        "/damping/kind \"fire\" is not translated: LIGGGHTS' FIRE is a minimiser (min_style fire) "
        "without the engine's per-cycle protocol; cross-check damped dynamics (local or viscous)");
  if (s.voids.insert == vem::protocol::VoidInsertion::after_growth && s.voids.count > 0)
    throw TranslationError(
        "/voids/insert \"after_growth\" is not translated: the voids would be placed into the "
        "LIGGGHTS-grown structure; use \"start\"");

  Deck d;
  d.scene = s;
  d.start = initial_placement(s);
  const auto cfg = engine_config(s);
  d.pairs = vem::dem::PairTable(cfg.species);
  d.skin = cfg.skin;
  d.damping = {s.damping, s.damping_coefficient, s.t0()};
  const double r_s = s.structural.radius, t0 = s.t0();
  const int m = s.growth.steps;
  const double r0 = r_s / (m + 1);
  for (int k = 1; k <= m; ++k) {
    Stage st;
    st.growth = true;
    st.index = k;
    st.radius[kS] = r0 * (k + 1);
    st.radius[kV] = s.voids.start_q * r_s;
    stage_inertia(s, st);
    st.steps = fixed_steps(s.growth.relaxation.length, t0, st.dt);
    d.growth.push_back(st);
  }
  if (s.voids.count > 0) {
    const double r_struct = m > 0 ? r0 * (m + 1) : r0;
    // The engine's rule: cycle c has q = start_q + c increment; stop once q >= q_max - 1e-12.
    for (int c = 1;; ++c) {
      const double q_prev = s.voids.start_q + (c - 1) * s.increment();
      if (q_prev >= s.expansion.q_max - 1e-12) break;
      if (max_cycles >= 0 && c > max_cycles) break;
      Stage st;
      st.index = c;
      st.radius[kS] = r_struct;
      st.radius[kV] = (s.voids.start_q + c * s.increment()) * r_s;
      stage_inertia(s, st);
      st.steps = fixed_steps(s.expansion.relaxation.length, t0, st.dt);
      d.expansion.push_back(st);
    }
  }
  return d;
}

std::string deck_header(const std::string& data_file, const vem::dem::PairTable& p, double skin, bool newton_pair) {
  std::ostringstream o;
  auto pair4 = [&](const char* name, auto value) {
    o << "fix prop_" << name << " all property/global " << name << " peratomtypepair 2 " << g17(value(0, 0))
      << " " << g17(value(0, 1)) << " " << g17(value(1, 0)) << " " << g17(value(1, 1)) << "\n";
  };
  o << "units           si\n"
       "atom_style      granular\n"
       "atom_modify     map array\n"
       "boundary        p p p\n"
    << "newton          " << (newton_pair ? "on" : "off") << "\n"
       "communicate     single vel yes\n"
       "read_data       "
    << data_file << "\n"
    << "# The default skin of units si (0.001 m) is larger than the box: always set it.\n"
       "neighbor        "
    << g17(skin) << " bin\n"
    << "neigh_modify    delay 0 every 1 check yes\n"
       "# Series stiffnesses k_ab = k_a k_b / (k_a + k_b) per type pair (vem::dem::PairTable), N/m.\n";
  pair4("kn", [&](int a, int b) { return p.k_n(a, b); });
  pair4("kt", [&](int a, int b) { return p.k_s(a, b); });
  pair4("gamman", [](int, int) { return 0.0; });
  pair4("gammat", [](int, int) { return 0.0; });
  pair4("coefficientFriction", [](int, int) { return 0.0; });
  o << "pair_style      gran model hooke/stiffness tangential no_history\n"
       "pair_coeff      * *\n"
       "fix             integrate all nve/sphere\n"
       "thermo_style    custom step atoms ke\n"
       "thermo_modify   lost error norm no\n";
  return o.str();
}

std::string deck_static_damping(const DampingMap& damping) {
  if (damping.kind != vem::dem::DampingKind::local) return "";
  std::ostringstream o;
  const std::string d = g17(damping.coefficient);
  o << "# Cundall local damping -d |f| sgn(v) per component, emulated with fix addforce (post_force:\n"
       "# f is the contact force, v the half-step velocity, as in the engine's leapfrog form).\n";
  for (const char* c : {"x", "y", "z"})
    o << "variable        local_" << c << " atom -" << d << "*abs(f" << c << ")*(v" << c << "/(abs(v" << c
      << ")+1e-30))\n";
  o << "fix             local_damping all addforce v_local_x v_local_y v_local_z\n";
  return o.str();
}

std::string deck_viscous(const double gamma[2]) {
  return "fix             viscous all viscous 1.0 scale 1 " + g17(gamma[0]) + " scale 2 " + g17(gamma[1]) + "\n";
}

std::string deck_input(const Deck& d) {
  const Scene& s = d.scene;
  const bool viscous = d.damping.kind == vem::dem::DampingKind::viscous;
  std::ostringstream o;
  o << "# LIGGGHTS 3.8.0 input deck written by vem (validation/liggghts) from a VEM scene.\n"
       "# Scene: "
    << (s.description.empty() ? "(no description)" : s.description) << "\n"
    << "# Seed " << s.seed << ", N_S " << s.structural.count << ", N_V " << s.voids.count << ", damping "
    << vem::dem::to_string(d.damping.kind) << " " << g17(d.damping.coefficient) << ", inertia "
    << vem::dem::to_string(s.inertia) << ", " << d.growth.size() << " growth steps, " << d.expansion.size()
    << " expansion cycles, " << d.total_steps() << " steps.\n"
    << "# Never edit this file while LIGGGHTS runs it: `jump SELF` re-reads it every stage.\n"
    << deck_header("start.data", d.pairs, d.skin) << "group           structural type 1\n"
    << "thermo          0\n"
    << deck_static_damping(d.damping);
  auto loop = [&](const char* p, std::size_t n, const std::string& after_run) {
    o << "variable        " << p << "stage loop " << n << "\n";
    for (const char* v : {"dS", "rhoS", "dV", "rhoV", "dt", "n", "gS", "gV"})
      o << "variable        " << p << v << " file schedule/" << p << v << ".txt\n";
    o << "label           " << p << "loop\n"
      << "set             type 1 diameter ${" << p << "dS}\n"
      << "set             type 1 density ${" << p << "rhoS}\n"
      << "set             type 2 diameter ${" << p << "dV}\n"
      << "set             type 2 density ${" << p << "rhoV}\n"
      << "timestep        ${" << p << "dt}\n";
    if (viscous)
      o << "fix             viscous all viscous 1.0 scale 1 ${" << p << "gS} scale 2 ${" << p << "gV}\n";
    o << "run             ${" << p << "n} post no\n" << after_run;
    o << "next            " << p << "dS " << p << "rhoS " << p << "dV " << p << "rhoV " << p << "dt " << p << "n "
      << p << "gS " << p << "gV\n"
      << "next            " << p << "stage\n"
      << "jump            SELF " << p << "loop\n";
  };
  const std::string dump_format = " modify format \"%d %.17g %.17g %.17g\"\n";
  if (!d.growth.empty()) {
    o << "# Structural growth: " << d.growth.size() << " steps, radius r_S k/(m+1).\n";
    loop("g", d.growth.size(), "");
  }
  o << "# Row 0: the state after growth.\n"
    << "run             0 post no\n"
    << "write_dump      structural custom rows/row_0.dump id x y z" << dump_format;
  if (!d.expansion.empty()) {
    o << "# Void expansion: " << d.expansion.size() << " cycles, a row after each.\n";
    loop("e", d.expansion.size(),
         "write_dump      structural custom rows/row_${estage}.dump id x y z" + dump_format);
  }
  o << "print           \"VEM DECK COMPLETE\"\n";
  return o.str();
}

void write_deck(const Deck& d, const std::string& dir) {
  const fs::path root(dir);
  std::error_code ec;
  fs::create_directories(root / "schedule", ec);
  fs::create_directories(root / "rows", ec);
  if (ec) throw TranslationError(dir + ": cannot create the deck folder: " + ec.message());
  for (const auto& e : fs::directory_iterator(root / "rows")) fs::remove(e.path(), ec);
  vem::protocol::write_lammps_data((root / "start.data").string(), d.start);
  auto columns = [&](const char* p, const std::vector<Stage>& stages) {
    auto put = [&](const char* name, auto f) {
      write_text(root / "schedule" / (std::string(p) + name + ".txt"), column(stages, f));
    };
    put("dS", [](const Stage& s) { return g17(2 * s.radius[kS]); });
    put("rhoS", [](const Stage& s) { return g17(s.density[kS]); });
    put("dV", [](const Stage& s) { return g17(2 * s.radius[kV]); });
    put("rhoV", [](const Stage& s) { return g17(s.density[kV]); });
    put("dt", [](const Stage& s) { return g17(s.dt); });
    put("n", [](const Stage& s) { return std::to_string(s.steps); });
    put("gS", [](const Stage& s) { return g17(s.gamma[kS]); });
    put("gV", [](const Stage& s) { return g17(s.gamma[kV]); });
  };
  columns("g", d.growth);
  columns("e", d.expansion);
  write_text(root / "in.vem", deck_input(d));
}

}  // namespace vem::liggghts
