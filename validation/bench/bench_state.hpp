#pragma once
// States for benchmarks: the paper's particles (N_S structural, N_V voids, Phi_S 0.4) brought to a
// void radius q by a quick, deterministic preparation (the VEM protocol with coarse increments,
// fixed short relaxations and viscous damping). The timed runs then start from these states.
#include <cstdint>

#include "dem/system.hpp"
#include "scene.hpp"

namespace vem::bench {

struct BenchScene {
  std::int64_t structural = 8000;
  std::int64_t voids = 4000;
  double phi_s = 0.4;
  std::uint64_t seed = 1;
  double skin = 0.0;  // r_S; 0: the scene default
};

// The scene whose materials, inertia rule and skin every benchmark uses.
vem::protocol::Scene bench_scene(const BenchScene& b);

// Particles at void radius q (m): positions, velocities, radii, species.
vem::dem::ParticleState prepare_state(const vem::protocol::Scene& scene, double q);

// `k` x `k` x `k` copies of a periodic state whose box has edges `small` (m), in the box `big`
// (edges k times `small`): the same contacts per particle at k^3 times N, a dense state at 1e6
// particles without relaxing one. Species stay in blocks (the copies of species 0 first), each
// in Morton order of the large box, as the protocol's placement stores them.
vem::dem::ParticleState tile_state(const vem::dem::ParticleState& st, vem::dem::Vec3 small, int k,
                                   const vem::dem::PeriodicBox& big);

// The engine configuration of a scene with the given damping (local or viscous).
vem::dem::EngineConfig bench_config(const vem::protocol::Scene& scene, vem::dem::DampingKind damping);

}  // namespace vem::bench
