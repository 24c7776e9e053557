#pragma once
// Particle state as a structure of arrays: one contiguous array per quantity, indexed by particle.
// Rotational arrays are empty unless the scene is frictional (no memory, no work for mu = 0).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vec3.hpp"

namespace vem::dem {

struct ParticleState {
  std::vector<Vec3> position;       // m, wrapped into the box
  std::vector<Vec3> velocity;       // m/s, at the half step n - 1/2 (leapfrog)
  std::vector<Vec3> force;          // N, contact force of the last force evaluation
  std::vector<double> radius;       // m
  std::vector<double> inv_mass;     // 1/kg
  std::vector<std::uint8_t> species;

  // Present only when some pair has mu > 0.
  std::vector<Vec3> angular_velocity;  // rad/s, half step n - 1/2
  std::vector<Vec3> torque;            // N m
  std::vector<double> inv_inertia;     // 1/(kg m^2), solid sphere I = 2/5 m r^2

  std::size_t size() const { return position.size(); }
  bool has_rotation() const { return !angular_velocity.empty(); }

  void resize(std::size_t n, bool rotation) {
    position.resize(n);
    velocity.resize(n);
    force.resize(n);
    radius.resize(n);
    inv_mass.resize(n);
    species.resize(n);
    angular_velocity.resize(rotation ? n : 0);
    torque.resize(rotation ? n : 0);
    inv_inertia.resize(rotation ? n : 0);
  }
};

}  // namespace vem::dem
