// The cache-line model of a two-thread step (thread_traffic.hpp) on a simple cubic lattice of
// 16^3 touching spheres, stored plane by plane (z slowest): every pass then gives planes z 0 - 7
// to one thread and 8 - 15 to the other, and the only pairs across the threads are those across
// the planes z = 7 | 8 and (periodic) z = 15 | 0: 2 x 256.
#include <gtest/gtest.h>

#include <omp.h>

#include "thread_traffic.hpp"

namespace vem::bench {
namespace {

vem::dem::System lattice(int side) {
  const double a = 1.0;  // m, the lattice spacing
  vem::dem::EngineConfig cfg;
  cfg.species = {{"S", 1000.0, 1e3, 0.0, 0.0}};
  cfg.box = vem::dem::PeriodicBox::cube(side * a);
  cfg.skin = 0.05;  // lists the 6 nearest neighbours only (the next are at 1.41 a)
  cfg.damping = {vem::dem::DampingKind::viscous, 0.5, 1.0, {}};
  cfg.inertia = {vem::dem::InertiaKind::floor, 1.0, 0};
  vem::dem::ParticleState s;
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        s.position.push_back({(x + 0.5) * a, (y + 0.5) * a, (z + 0.5) * a});
        s.radius.push_back(0.505 * a);
        s.species.push_back(0);
      }
  vem::dem::System sys(cfg, std::move(s));
  sys.advance(1);
  return sys;
}

TEST(ThreadTraffic, NothingMovesOnOneThread) {
  const vem::dem::System sys = lattice(16);
  const ThreadTraffic one = thread_traffic(sys, 1);
  EXPECT_EQ(one.particles, 4096u);
  EXPECT_EQ(one.entries, 3u * 4096u);  // a half list: 6 neighbours, each pair once
  EXPECT_EQ(one.entries_across, 0u);
  EXPECT_EQ(one.lines(), 0u);
}

TEST(ThreadTraffic, TwoThreadsTradeTheBoundaryPlanes) {
  const vem::dem::System sys = lattice(16);
  const ThreadTraffic two = thread_traffic(sys, 2);
  EXPECT_EQ(two.entries_across, 2u * 256u);
  // Both passes split at the same particle (2048 x 24 bytes: a line boundary), and each thread
  // writes and reads the forces of its own particles only.
  EXPECT_EQ(two.force_lines, 0u);
  // Each thread reads only its own positions: the other's come through its halo. A thread's halo
  // is the other's two boundary planes, 512 x 24 bytes = 192 lines, and moves twice a step: its
  // owner's copies write it (the reader held it), then the reader reads it. So as many lines as
  // the planes themselves, read where they lie, would move (2 x 4 x 96): these planes are
  // contiguous already; the halo makes scattered boundary particles so.
  EXPECT_EQ(two.position_lines, 0u);
  EXPECT_EQ(two.halo_lines, 2u * 2u * 192u);
  EXPECT_EQ(two.lines(), 2u * 4u * 96u);
  // The pairs across are evaluated by both threads: each a boundary entry that names one
  // particle of each.
  EXPECT_EQ(two.entries_twice, 2u * 256u);
}

TEST(ThreadTraffic, RejectsAFullList) {
  vem::dem::EngineConfig cfg;
  cfg.species = {{"S", 1000.0, 1e3, 1e3, 0.5}};  // friction: a full list
  cfg.box = vem::dem::PeriodicBox::cube(10.0);
  cfg.skin = 0.05;
  cfg.damping = {vem::dem::DampingKind::viscous, 0.5, 1.0, {}};
  cfg.inertia = {vem::dem::InertiaKind::floor, 1.0, 0};
  vem::dem::ParticleState s;
  s.position = {{1, 1, 1}, {5, 5, 5}};
  s.radius = {0.5, 0.5};
  s.species = {0, 0};
  vem::dem::System sys(cfg, std::move(s));
  sys.advance(1);
  EXPECT_THROW(thread_traffic(sys, 2), std::invalid_argument);
}

}  // namespace
}  // namespace vem::bench
