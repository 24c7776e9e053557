#pragma once
// Shared scaffolding of the engine tests: scene builders and independent oracles (brute-force
// pair loops written without the engine's neighbour list or minimum-image code).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem/rng.hpp"
#include "dem/system.hpp"

namespace vem::dem::test {

inline EngineConfig make_config(std::vector<Species> species, PeriodicBox box, double skin,
                                DampingKind damping, double coefficient, double safety,
                                InertiaKind inertia = InertiaKind::physical) {
  EngineConfig cfg;
  cfg.species = std::move(species);
  cfg.box = box;
  cfg.skin = skin;
  cfg.damping.kind = damping;
  cfg.damping.coefficient = coefficient;
  cfg.inertia.kind = inertia;
  cfg.time_step.safety = safety;
  return cfg;
}

// m = rho 4/3 pi r^3, written here independently of inertia.cpp.
inline double sphere_mass(double density, double r) {
  return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// Minimum image by nearest integer (not the engine's branches); valid for |d| < 1.5 l.
inline Vec3 nearest_image(Vec3 d, const Vec3& l) {
  d.x -= l.x * std::nearbyint(d.x / l.x);
  d.y -= l.y * std::nearbyint(d.y / l.y);
  d.z -= l.z * std::nearbyint(d.z / l.z);
  return d;
}

// Any real number into [0, l).
inline double wrap_any(double x, double l) {
  double y = std::fmod(x, l);
  if (y < 0) y += l;
  if (y >= l) y = 0.0;
  return y;
}

struct PairForces {
  std::vector<Vec3> force;      // N, sum over all contacts of i
  std::vector<double> scale;    // N, sum of |f_ij| over the contacts of i (round-off scale)
  std::size_t contacts = 0;     // pairs with overlap > 0
  std::vector<std::size_t> contacts_per_pair;  // [a * ns + b], a <= b
  std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs;  // i < j
};

// All pairs, minimum image, linear normal law: F_i = sum_j k_ij (r_i + r_j - |d|) d/|d|.
inline PairForces brute_force(const std::vector<Vec3>& x, const std::vector<double>& r,
                              const std::vector<std::uint8_t>& sp, const PeriodicBox& box,
                              const PairTable& pairs) {
  const std::size_t n = x.size();
  const std::size_t ns = pairs.species_count();
  PairForces out;
  out.force.assign(n, Vec3{});
  out.scale.assign(n, 0.0);
  out.contacts_per_pair.assign(ns * ns, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const Vec3 d = nearest_image(x[i] - x[j], box.edges());
      const double r2 = dot(d, d);
      const double reach = r[i] + r[j];
      if (r2 >= reach * reach || r2 == 0.0) continue;
      const double dist = std::sqrt(r2);
      const double fn = pairs.k_n(sp[i], sp[j]) * (reach - dist);
      out.force[i] += d * (fn / dist);
      out.scale[i] += fn;
      if (j > i) {
        ++out.contacts;
        const std::size_t a = std::min(sp[i], sp[j]), b = std::max(sp[i], sp[j]);
        ++out.contacts_per_pair[a * ns + b];
        out.contact_pairs.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
      }
    }
  return out;
}

struct Group {
  std::uint8_t species;
  double radius;
  std::size_t count;
};

// Random sequential addition in the box: a new particle is accepted when its distance to every
// particle placed before is at least `min_sep` (r_i + r_j), so overlaps stay below
// (1 - min_sep) (r_i + r_j). Velocities uniform in [-v, v) per component.
inline ParticleState random_scene(Random& rng, const PeriodicBox& box, const std::vector<Group>& groups,
                                  double min_sep, double v) {
  ParticleState s;
  const Vec3 l = box.edges();
  for (const Group& g : groups)
    for (std::size_t c = 0; c < g.count; ++c) {
      bool placed = false;
      for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
        const Vec3 p{rng.uniform(0, l.x), rng.uniform(0, l.y), rng.uniform(0, l.z)};
        bool ok = true;
        for (std::size_t j = 0; j < s.position.size() && ok; ++j) {
          const Vec3 d = nearest_image(p - s.position[j], l);
          const double m = min_sep * (g.radius + s.radius[j]);
          ok = dot(d, d) >= m * m;
        }
        if (!ok) continue;
        s.position.push_back(p);
        s.radius.push_back(g.radius);
        s.species.push_back(g.species);
        s.velocity.push_back({rng.uniform(-v, v), rng.uniform(-v, v), rng.uniform(-v, v)});
        placed = true;
      }
      if (!placed) throw std::runtime_error("random_scene: could not place a particle");
    }
  return s;
}

// FCC lattice of cells x cells x cells cubic cells of edge a (4 sites per cell), offset a/4 from
// the box corner; nearest-neighbour distance a / sqrt(2).
inline ParticleState fcc_lattice(int cells, double a, double radius) {
  ParticleState s;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const auto& b : basis) {
          s.position.push_back({(i + b[0] + 0.25) * a, (j + b[1] + 0.25) * a, (k + b[2] + 0.25) * a});
          s.radius.push_back(radius);
          s.species.push_back(0);
        }
  return s;
}

inline double mass_of(const ParticleState& s, std::size_t i) { return 1.0 / s.inv_mass[i]; }

}  // namespace vem::dem::test
