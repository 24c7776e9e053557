// vem bench --tile: k^3 copies of a periodic state are the same packing, k times as wide: every
// particle keeps its neighbours, so the CN of each species and every particle's neighbour count
// are those of the original, k^3 times over; the species stay in blocks, each in Morton order.
#include <gtest/gtest.h>

#include <algorithm>

#include "bench_state.hpp"
#include "dem/observables.hpp"
#include "dem/parallel.hpp"
#include "dem/spatial_order.hpp"

namespace vem::bench {
namespace {

TEST(TileState, CopiesKeepEveryParticlesNeighbours) {
  const auto small = bench_scene({200, 100, 0.4, 3, 0.0});
  const auto big = bench_scene({200 * 8, 100 * 8, 0.4, 3, 0.0});
  const auto small_box = bench_config(small, vem::dem::DampingKind::viscous).box;
  const auto big_box = bench_config(big, vem::dem::DampingKind::viscous).box;
  EXPECT_NEAR(big_box.edges().x, 2 * small_box.edges().x, 1e-12 * big_box.edges().x);
  const vem::dem::ParticleState st = prepare_state(small, 1.0);
  const vem::dem::ParticleState tiled = tile_state(st, small_box.edges(), 2, big_box);
  ASSERT_EQ(tiled.size(), 8 * st.size());
  ASSERT_EQ(tiled.velocity.size(), tiled.size());
  ASSERT_EQ(tiled.radius.size(), tiled.size());
  const vem::dem::Segments runs = vem::dem::Segments::of_species(tiled.species);
  ASSERT_EQ(runs.count, 2u);
  EXPECT_EQ(runs.bounds[1], 8u * 200u);
  for (std::uint8_t a = 0; a < 2; ++a) {
    // Morton order within the species' block.
    const std::size_t first = a == 0 ? 0 : runs.bounds[1], last = a == 0 ? runs.bounds[1] : tiled.size();
    const std::vector<vem::dem::Vec3> block(tiled.position.begin() + static_cast<std::ptrdiff_t>(first),
                                            tiled.position.begin() + static_cast<std::ptrdiff_t>(last));
    const auto order = vem::dem::morton_order(block, big_box);
    for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(order[k], k) << "species " << int(a);
    // Same neighbours: the counts of the copies are the original's, eight times over.
    const double distance = 2.02 * small.structural.radius;
    auto counts = vem::dem::neighbor_counts(st.position, st.species, small_box, a, distance);
    auto tiled_counts = vem::dem::neighbor_counts(tiled.position, tiled.species, big_box, a, distance);
    std::vector<std::size_t> expect;
    for (int c = 0; c < 8; ++c) expect.insert(expect.end(), counts.begin(), counts.end());
    std::sort(expect.begin(), expect.end());
    std::sort(tiled_counts.begin(), tiled_counts.end());
    EXPECT_EQ(tiled_counts, expect) << "species " << int(a);
    EXPECT_GT(*std::max_element(counts.begin(), counts.end()), 0u);
  }
}

}  // namespace
}  // namespace vem::bench
