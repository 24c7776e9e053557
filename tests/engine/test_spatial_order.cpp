// The Morton order of a placement: a permutation, deterministic, local (consecutive particles
// are near each other in space), and defined for positions on the box's faces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dem/rng.hpp"
#include "dem/spatial_order.hpp"

namespace vem::dem {
namespace {

std::vector<Vec3> uniform(std::size_t n, const PeriodicBox& box, std::uint64_t seed) {
  Random rng(seed);
  std::vector<Vec3> p(n);
  for (auto& x : p) x = {rng.uniform() * box.edges().x, rng.uniform() * box.edges().y, rng.uniform() * box.edges().z};
  return p;
}

double mean_step(const std::vector<Vec3>& p, const PeriodicBox& box) {
  double sum = 0;
  for (std::size_t k = 1; k < p.size(); ++k) sum += norm(box.min_image(p[k] - p[k - 1]));
  return sum / static_cast<double>(p.size() - 1);
}

TEST(SpatialOrder, IsAPermutationAndDeterministic) {
  const auto box = PeriodicBox({10, 7, 13});
  const auto p = uniform(5000, box, 3);
  const auto order = morton_order(p, box);
  ASSERT_EQ(order.size(), p.size());
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  EXPECT_EQ(order, morton_order(p, box));
}

TEST(SpatialOrder, ConsecutiveParticlesAreNeighbours) {
  // In random order consecutive particles are about half an edge apart (the mean minimum-image
  // distance of two uniform points is 0.48 l), here ~13 mean spacings (V/N)^(1/3); along the
  // Morton curve they are within a few spacings.
  const auto box = PeriodicBox::cube(20.0);
  auto p = uniform(20000, box, 5);
  const double spacing = std::cbrt(box.volume() / static_cast<double>(p.size()));
  const double random_step = mean_step(p, box);
  apply_order(p, morton_order(p, box));
  const double ordered_step = mean_step(p, box);
  EXPECT_GT(random_step, 10 * spacing);
  EXPECT_LT(ordered_step, 3 * spacing) << "random " << random_step << ", spacing " << spacing;
}

TEST(SpatialOrder, FacesAndTiesAreOrdered) {
  // Positions on the lower faces and just below the upper ones land in the first and last lattice
  // cells; equal positions keep their index order.
  const auto box = PeriodicBox::cube(1.0);
  const std::vector<Vec3> p = {{0.9999999, 0.9999999, 0.9999999}, {0, 0, 0}, {0.5, 0.5, 0.5}, {0, 0, 0}};
  EXPECT_EQ(morton_order(p, box), (std::vector<std::uint32_t>{1, 3, 2, 0}));
}

TEST(SpatialOrder, ApplyOrderPermutesValues) {
  std::vector<double> v = {10, 11, 12, 13};
  apply_order(v, {2, 0, 3, 1});
  EXPECT_EQ(v, (std::vector<double>{12, 10, 13, 11}));
}

}  // namespace
}  // namespace vem::dem
