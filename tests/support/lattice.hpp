#pragma once
// A simple cubic lattice for the timing helpers' tests: side^3 particles of one species, one per
// unit cell of a periodic cube, each overlapping its six neighbours by 2 r - 1. Jostled, each is
// moved by up to 0.03 of a cell in a fixed pattern, so that the steps move them.
#include "dem/system.hpp"

namespace vem::test_support {

inline vem::dem::EngineConfig lattice_config(int side, vem::dem::DampingKind damping, double mu = 0.0) {
  vem::dem::EngineConfig cfg;
  cfg.species = {{"S", 1000.0, 1e3, mu > 0 ? 1e3 : 0.0, mu}};
  cfg.box = vem::dem::PeriodicBox::cube(side);
  cfg.skin = 0.05;
  cfg.damping = {damping, 0.5, 1.0, {}};
  cfg.inertia = {vem::dem::InertiaKind::floor, 1.0, 0};
  return cfg;
}

inline vem::dem::ParticleState lattice_state(int side, double radius, bool jostled) {
  vem::dem::ParticleState s;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const double j = jostled ? 0.03 * ((x * 7 + y * 13 + z * 5) % 11 - 5) / 5.0 : 0.0;
        s.position.push_back({x + 0.5 + j, y + 0.5 - j, z + 0.5 + 0.5 * j});
        s.radius.push_back(radius);
        s.species.push_back(0);
      }
  return s;
}

}  // namespace vem::test_support
