#include "deterministic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "deck.hpp"
#include "dem/damping.hpp"
#include "dem/rng.hpp"
#include "runner.hpp"

namespace vem::liggghts {

namespace fs = std::filesystem;
using vem::dem::Vec3;

namespace {

std::size_t pair_slot(std::uint8_t a, std::uint8_t b) { return a == b ? (a == 0 ? 0 : 2) : 1; }

// Brute-force contacts: calls f(i, j, overlap, d) for every overlapping pair i < j.
template <class F>
void for_each_contact(const vem::protocol::Snapshot& s, F&& f) {
  const std::size_t n = s.position.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = s.box.min_image(s.position[i] - s.position[j]);
      const double reach = s.radius[i] + s.radius[j];
      const double r2 = dot(d, d);
      if (r2 < reach * reach && r2 > 0) f(i, j, reach - std::sqrt(r2), d);
    }
}

vem::protocol::Snapshot subset(const vem::protocol::Snapshot& s, const std::vector<std::size_t>& keep) {
  vem::protocol::Snapshot o;
  o.box = s.box;
  o.species_names = s.species_names;
  o.species_density = s.species_density;
  o.comment = s.comment;
  for (std::size_t i : keep) {
    o.position.push_back(s.position[i]);
    o.radius.push_back(s.radius[i]);
    o.species.push_back(s.species[i]);
    if (!s.velocity.empty()) o.velocity.push_back(s.velocity[i]);
  }
  return o;
}

double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

// Solves u + dt A(f, u) = target for one component (A: the engine's damped acceleration).
double start_component(double v0, double f, double im, double dt, const vem::dem::DampingSpec& dmp) {
  using K = vem::dem::DampingKind;
  switch (dmp.kind) {
    case K::none: {
      const vem::dem::NoDamping a;
      const double target = v0 + 0.5 * dt * a.acceleration(f, v0, im);
      return target - dt * f * im;
    }
    case K::viscous: {
      const vem::dem::ViscousDamping a{2.0 * dmp.coefficient / dmp.t0};
      const double target = v0 + 0.5 * dt * a.acceleration(f, v0, im);
      return (target - dt * f * im) / (1.0 - dt * a.rate);
    }
    case K::local: {
      const vem::dem::LocalDamping a{dmp.coefficient};
      const double target = v0 + 0.5 * dt * a.acceleration(f, v0, im);
      const double base = target - dt * f * im;
      if (base == 0.0) return 0.0;
      // u = base + s dt d |f| im with sgn(u) = s; the branch s = sgn(base) always exists.
      const double s = sgn(base);
      return base + s * dt * dmp.coefficient * std::abs(f) * im;
    }
    case K::fire:
      throw std::invalid_argument("FIRE has no LIGGGHTS counterpart in the same-state comparison");
  }
  return v0;
}

}  // namespace

std::array<std::size_t, 3> contacts_per_pair(const vem::protocol::Snapshot& s) {
  std::array<std::size_t, 3> c{};
  for_each_contact(s, [&](std::size_t i, std::size_t j, double, const Vec3&) {
    ++c[pair_slot(s.species[i], s.species[j])];
  });
  return c;
}

std::vector<SameStateCase> same_state_cases(const vem::protocol::Snapshot& p, double v_scale, std::uint64_t seed) {
  std::vector<SameStateCase> out;
  std::vector<std::size_t> s_only, v_only, all;
  for (std::size_t i = 0; i < p.position.size(); ++i) {
    if (p.species[i] == 0) s_only.push_back(i);
    all.push_back(i);
  }
  // VV only. LIGGGHTS refuses a granular data file without atoms of type 1 ("Atom types must
  // start from 1"): one structural particle stays, and the voids touching it go.
  if (!s_only.empty()) v_only.push_back(s_only.front());
  for (std::size_t i = 0; i < p.position.size(); ++i) {
    if (p.species[i] == 0) continue;
    if (!s_only.empty()) {
      const std::size_t k = s_only.front();
      const Vec3 d = p.box.min_image(p.position[i] - p.position[k]);
      const double reach = p.radius[i] + p.radius[k];
      if (dot(d, d) < reach * reach) continue;
    }
    v_only.push_back(i);
  }
  // SV only: keep a particle when it overlaps no kept particle of its own species.
  std::vector<std::size_t> mixed;
  for (std::size_t i = 0; i < p.position.size(); ++i) {
    bool clash = false;
    for (std::size_t j : mixed) {
      if (p.species[j] != p.species[i]) continue;
      const Vec3 d = p.box.min_image(p.position[i] - p.position[j]);
      const double reach = p.radius[i] + p.radius[j];
      if (dot(d, d) < reach * reach) { clash = true; break; }
    }
    if (!clash) mixed.push_back(i);
  }
  out.push_back({"SS", subset(p, s_only)});
  out.push_back({"SV", subset(p, mixed)});
  out.push_back({"VV", subset(p, v_only)});
  out.push_back({"all", subset(p, all)});
  vem::dem::Random rng(seed);
  for (auto& c : out) {
    c.state.velocity.resize(c.state.position.size());
    for (auto& v : c.state.velocity)
      v = {rng.uniform(-v_scale, v_scale), rng.uniform(-v_scale, v_scale), rng.uniform(-v_scale, v_scale)};
    c.state.comment = "same-state case " + c.name;
  }
  return out;
}

std::vector<Vec3> leapfrog_start_velocity(const std::vector<Vec3>& v0, const std::vector<Vec3>& f,
                                          const std::vector<double>& im, double dt,
                                          const vem::dem::DampingSpec& dmp) {
  std::vector<Vec3> u(v0.size());
  for (std::size_t i = 0; i < v0.size(); ++i)
    u[i] = {start_component(v0[i].x, f[i].x, im[i], dt, dmp), start_component(v0[i].y, f[i].y, im[i], dt, dmp),
            start_component(v0[i].z, f[i].z, im[i], dt, dmp)};
  return u;
}

void write_same_state_data(const std::string& path, const vem::dem::System& sys, const std::vector<Vec3>& v,
                           const std::string& comment) {
  const auto& s = sys.state();
  const auto l = sys.box().edges();
  std::ostringstream o;
  o << "LAMMPS data file (atom_style granular) written by vem: " << comment << "\n\n"
    << s.size() << " atoms\n2 atom types\n\n0 " << g17(l.x) << " xlo xhi\n0 " << g17(l.y) << " ylo yhi\n0 "
    << g17(l.z) << " zlo zhi\n\nAtoms # granular\n\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double r = s.radius[i];
    const double density = (1.0 / s.inv_mass[i]) / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    o << i + 1 << ' ' << int(s.species[i]) + 1 << ' ' << g17(2 * r) << ' ' << g17(density) << ' '
      << g17(s.position[i].x) << ' ' << g17(s.position[i].y) << ' ' << g17(s.position[i].z) << '\n';
  }
  o << "\nVelocities\n\n";
  for (std::size_t i = 0; i < s.size(); ++i)
    o << i + 1 << ' ' << g17(v[i].x) << ' ' << g17(v[i].y) << ' ' << g17(v[i].z) << " 0 0 0\n";
  std::ofstream out(path);
  out << o.str();
  out.close();
  if (!out) throw TranslationError(path + ": cannot write");
}

SameStateResult compare_same_state(const vem::protocol::Scene& scene, const SameStateCase& c,
                                   const vem::dem::DampingSpec& damping, int steps, const std::string& dir,
                                   int ranks, const std::function<void(const std::string& dir)>& tamper) {
  fs::create_directories(dir);
  SameStateResult res;
  res.name = c.name;
  res.damping = damping.kind;
  res.steps = steps;
  res.particles = c.state.position.size();
  res.contacts = contacts_per_pair(c.state);

  vem::dem::EngineConfig cfg = engine_config(scene);
  cfg.box = c.state.box;
  cfg.damping = damping;
  cfg.max_kinetic_energy = std::numeric_limits<double>::infinity();
  auto initial = [](const vem::protocol::Snapshot& s, const std::vector<Vec3>& v) {
    vem::dem::ParticleState ps;
    ps.position = s.position;
    ps.radius = s.radius;
    ps.species = s.species;
    ps.velocity = v;
    return ps;
  };
  const std::vector<Vec3> v0 = c.state.velocity.empty() ? std::vector<Vec3>(res.particles) : c.state.velocity;

  // Masses and time step from the engine; the data file gives LIGGGHTS the same masses.
  vem::dem::System reference(cfg, initial(c.state, v0));
  res.dt = reference.dt();
  const std::string data = (fs::path(dir) / "state.data").string();
  write_same_state_data(data, reference, v0, c.state.comment);
  // Read back what both codes read (17 digits round-trip, but read it anyway).
  const auto parsed = vem::protocol::read_lammps_data(data);
  vem::protocol::Snapshot st = c.state;
  st.position = parsed.position;
  st.radius = parsed.radius;
  st.velocity = parsed.velocity;

  // Engine: the contact force F(0) and the total (damped) force of a step from v(0).
  vem::dem::System fsys(cfg, initial(st, st.velocity));
  if (fsys.dt() != res.dt) throw TranslationError("same-state data file did not round-trip (time step differs)");
  const auto im = fsys.state().inv_mass;
  fsys.advance(1);
  const std::vector<Vec3> contact = fsys.state().force;
  std::vector<Vec3> total(res.particles);
  for (std::size_t i = 0; i < res.particles; ++i)
    total[i] = (fsys.state().velocity[i] - st.velocity[i]) * (1.0 / (res.dt * im[i]));

  // Engine trajectory from the synchronised half-step velocity.
  vem::dem::System tsys(cfg, initial(st, leapfrog_start_velocity(st.velocity, contact, im, res.dt, damping)));
  std::vector<std::vector<Vec3>> engine_path;
  for (int n = 1; n <= steps; ++n) {
    tsys.advance(1);
    engine_path.push_back(tsys.state().position);
  }

  // LIGGGHTS: the same data file, dumps of x and f every step (step 0: set-up forces).
  double gamma[2] = {0, 0};
  if (damping.kind == vem::dem::DampingKind::viscous) {
    for (int a = 0; a < 2; ++a) {
      double m = 0;
      for (std::size_t i = 0; i < res.particles; ++i)
        if (reference.state().species[i] == a) {
          const double mi = 1.0 / reference.state().inv_mass[i];
          if (m != 0 && mi != m)
            throw TranslationError("fix viscous scales gamma per type: every particle of a type needs the same mass");
          m = mi;
        }
      gamma[a] = 2.0 * damping.coefficient / damping.t0 * m;
    }
  }
  std::ostringstream deck;
  deck << "# Same-state comparison (validation/liggghts/deterministic.cpp): case " << c.name << ", damping "
       << vem::dem::to_string(damping.kind) << ", " << steps << " steps.\n"
       << deck_header("state.data", fsys.pairs(), cfg.skin) << "timestep        " << g17(res.dt) << "\n";
  if (damping.kind == vem::dem::DampingKind::viscous) deck << deck_viscous(gamma);
  deck << deck_static_damping({damping.kind, damping.coefficient, damping.t0})
       << "dump            traj all custom 1 traj.dump id x y z fx fy fz\n"
          "dump_modify     traj format \"%d %.17g %.17g %.17g %.17g %.17g %.17g\"\n"
       << "run             " << steps << "\n"
       << "print           \"VEM DECK COMPLETE\"\n";
  {
    std::ofstream o(fs::path(dir) / "in.same_state");
    o << deck.str();
  }
  std::error_code ec;
  fs::remove(fs::path(dir) / "traj.dump", ec);
  if (tamper) tamper(dir);
  const auto run = run_liggghts({dir, "in.same_state", ranks, "VEM DECK COMPLETE"});
  res.liggghts_wall = run.wall_time;
  const auto dumps = read_dumps((fs::path(dir) / "traj.dump").string());
  if (dumps.size() != static_cast<std::size_t>(steps) + 1)
    throw LiggghtsError(dir + "/traj.dump: " + std::to_string(dumps.size()) + " snapshots, expected " +
                        std::to_string(steps + 1));
  for (const auto& d : dumps)
    if (d.rows.size() != res.particles)
      throw LiggghtsError(dir + "/traj.dump: " + std::to_string(d.rows.size()) + " atoms at step " +
                          std::to_string(d.timestep) + ", expected " + std::to_string(res.particles));

  // Forces.
  std::vector<double> scale(res.particles, 0.0);
  for_each_contact(st, [&](std::size_t i, std::size_t j, double overlap, const Vec3&) {
    const double f = fsys.pairs().k_n(st.species[i], st.species[j]) * overlap;
    scale[i] += f;
    scale[j] += f;
  });
  const auto fx = dumps[0].values("fx"), fy = dumps[0].values("fy"), fz = dumps[0].values("fz");
  for (std::size_t i = 0; i < res.particles; ++i) {
    const Vec3 fl{fx[i], fy[i], fz[i]};
    const Vec3 fe = damping.kind == vem::dem::DampingKind::none ? contact[i] : total[i];
    const double s = scale[i] + norm(total[i] - contact[i]);
    const double err = norm(fe - fl);
    if (s == 0) {
      if (err != 0) res.force_rel = std::numeric_limits<double>::infinity();
      continue;
    }
    res.force_rel = std::max(res.force_rel, err / s);
    if (norm(fe) >= 1e-3 * s) res.force_rel_net = std::max(res.force_rel_net, err / norm(fe));
  }

  // Trajectories.
  const double r_s = scene.structural.radius;
  for (int n = 1; n <= steps; ++n) {
    const auto xl = dump_positions(dumps[static_cast<std::size_t>(n)], st.box);
    double worst = 0;
    for (std::size_t i = 0; i < res.particles; ++i)
      worst = std::max(worst, norm(st.box.min_image(engine_path[n - 1][i] - xl[i])) / r_s);
    res.trajectory_rel = std::max(res.trajectory_rel, worst);
    if (n == steps) res.trajectory_rel_final = worst;
  }
  if (steps > 0)
    for (std::size_t i = 0; i < res.particles; ++i)
      res.max_displacement =
          std::max(res.max_displacement, norm(st.box.min_image(engine_path.back()[i] - st.position[i])) / r_s);
  return res;
}

}  // namespace vem::liggghts
