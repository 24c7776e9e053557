#include "snapshot_io.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "binary_io.hpp"

namespace vem::protocol {

namespace {
std::string g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
}  // namespace

void write_lammps_data(const std::string& path, const Snapshot& s) {
  std::ostringstream o;
  const auto l = s.box.edges();
  o << "LAMMPS data file (atom_style granular) written by vem: " << s.comment << "\n\n";
  o << s.position.size() << " atoms\n" << s.species_names.size() << " atom types\n\n";
  o << "0 " << g(l.x) << " xlo xhi\n0 " << g(l.y) << " ylo yhi\n0 " << g(l.z) << " zlo zhi\n\n";
  o << "Atoms # granular\n\n";
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const auto& p = s.position[i];
    o << i + 1 << ' ' << int(s.species[i]) + 1 << ' ' << g(2 * s.radius[i]) << ' '
      << g(s.species_density[s.species[i]]) << ' ' << g(p.x) << ' ' << g(p.y) << ' ' << g(p.z) << '\n';
  }
  if (!s.velocity.empty()) {
    o << "\nVelocities\n\n";
    for (std::size_t i = 0; i < s.velocity.size(); ++i) {
      const auto& v = s.velocity[i];
      o << i + 1 << ' ' << g(v.x) << ' ' << g(v.y) << ' ' << g(v.z) << " 0 0 0\n";
    }
  }
  write_text_atomic(path, o.str());
}

void write_extended_xyz(const std::string& path, const Snapshot& s) {
  std::ostringstream o;
  const auto l = s.box.edges();
  o << s.position.size() << "\n";
  o << "Lattice=\"" << g(l.x) << " 0 0 0 " << g(l.y) << " 0 0 0 " << g(l.z)
    << "\" Properties=species:S:1:pos:R:3:radius:R:1 pbc=\"T T T\" Comment=\"" << s.comment << "\"\n";
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const auto& p = s.position[i];
    o << s.species_names[s.species[i]] << ' ' << g(p.x) << ' ' << g(p.y) << ' ' << g(p.z) << ' '
      << g(s.radius[i]) << '\n';
  }
  write_text_atomic(path, o.str());
}

Snapshot read_lammps_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Snapshot s;
  std::string line;
  std::getline(in, line);
  s.comment = line;
  std::size_t atoms = 0, types = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::map<long, std::size_t> index;
  auto trim = [](std::string t) {
    const auto hash = t.find('#');
    std::string head = hash == std::string::npos ? t : t.substr(0, hash);
    const auto b = head.find_first_not_of(" \t\r");
    const auto e = head.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : head.substr(b, e - b + 1);
  };
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (t.empty()) continue;
    std::istringstream ls(t);
    if (t.find("atom types") != std::string::npos) { ls >> types; continue; }
    if (t.find("atoms") != std::string::npos) { ls >> atoms; continue; }
    const char* axes[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
    bool bound = false;
    for (int d = 0; d < 3; ++d)
      if (t.find(axes[d]) != std::string::npos) { ls >> lo[d] >> hi[d]; bound = true; }
    if (bound) continue;
    if (t == "Atoms") {
      s.position.resize(atoms);
      s.radius.resize(atoms);
      s.species.resize(atoms);
      s.species_density.assign(types, 0.0);
      for (std::size_t k = 0; k < atoms;) {
        if (!std::getline(in, line)) throw std::runtime_error(path + ": Atoms section truncated");
        const std::string a = trim(line);
        if (a.empty()) continue;
        std::istringstream as(a);
        long id; int type; double diameter, density, x, y, z;
        if (!(as >> id >> type >> diameter >> density >> x >> y >> z) || type < 1 ||
            static_cast<std::size_t>(type) > types)
          throw std::runtime_error(path + ": bad Atoms line: " + a);
        s.position[k] = {x - lo[0], y - lo[1], z - lo[2]};
        s.radius[k] = diameter / 2;
        s.species[k] = static_cast<std::uint8_t>(type - 1);
        s.species_density[static_cast<std::size_t>(type - 1)] = density;
        index[id] = k;
        ++k;
      }
      continue;
    }
    if (t == "Velocities") {
      s.velocity.resize(atoms);
      for (std::size_t k = 0; k < atoms;) {
        if (!std::getline(in, line)) throw std::runtime_error(path + ": Velocities section truncated");
        const std::string a = trim(line);
        if (a.empty()) continue;
        std::istringstream as(a);
        long id; double vx, vy, vz;
        if (!(as >> id >> vx >> vy >> vz) || !index.count(id))
          throw std::runtime_error(path + ": bad Velocities line: " + a);
        s.velocity[index[id]] = {vx, vy, vz};
        ++k;
      }
      continue;
    }
  }
  s.box = vem::dem::PeriodicBox({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  for (std::size_t t = 0; t < types; ++t) s.species_names.push_back("type" + std::to_string(t + 1));
  return s;
}

}  // namespace vem::protocol
