#pragma once
// Snapshots in formats other tools read:
//   - LAMMPS/LIGGGHTS data file, atom_style granular (`read_data` loads it):
//       id type diameter density x y z, and a Velocities section (id vx vy vz wx wy wz);
//     type = species + 1; density = the species' physical density (the engine's inertia rule
//     may use other masses: the run's run.json says which).
//   - extended XYZ (OVITO, ASE): Lattice, Properties=species:S:1:pos:R:3:radius:R:1.
// Positions with 17 significant digits: CN's cut-off is sensitive to the 7th digit.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/box.hpp"
#include "dem/vec3.hpp"

namespace vem::protocol {

struct Snapshot {
  vem::dem::PeriodicBox box;
  std::vector<vem::dem::Vec3> position;   // m
  std::vector<vem::dem::Vec3> velocity;   // m/s (may be empty)
  std::vector<double> radius;             // m
  std::vector<std::uint8_t> species;
  std::vector<std::string> species_names;
  std::vector<double> species_density;    // kg/m^3
  std::string comment;
};

void write_lammps_data(const std::string& path, const Snapshot& s);
void write_extended_xyz(const std::string& path, const Snapshot& s);

// Reads back what write_lammps_data wrote (and LIGGGHTS' write_data of atom_style granular).
Snapshot read_lammps_data(const std::string& path);

}  // namespace vem::protocol
