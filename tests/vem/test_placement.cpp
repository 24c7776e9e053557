// Random placement: never overlapping, uniform in the box, reproducible from the seed.
#include <gtest/gtest.h>

#include <cmath>

#include "json_reader.hpp"
#include "placement.hpp"

using namespace vem::protocol;
using vem::dem::PeriodicBox;
using vem::dem::Random;
using vem::dem::Vec3;

TEST(Placement, DenseRandomSequentialAdditionNeverOverlaps) {
  // 1500 spheres at Phi = 0.30 (random sequential addition jams near 0.38): hard but feasible.
  const PeriodicBox box = PeriodicBox::cube(1.0);
  const double r = std::cbrt(0.30 * 3.0 / (4.0 * 3.14159265358979323846 * 1500));
  Random rng(42);
  std::vector<Vec3> c;
  std::vector<double> rad;
  place_without_overlap(box, rng, {1500, r, 100000}, c, rad, "test");
  ASSERT_EQ(c.size(), 1500u);
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      ASSERT_GE(norm(box.min_image(c[i] - c[j])), 2 * r) << i << " " << j;
}

TEST(Placement, AvoidsSpheresAlreadyPlaced) {
  const PeriodicBox box = PeriodicBox::cube(1.0);
  Random rng(3);
  std::vector<Vec3> c;
  std::vector<double> rad;
  place_without_overlap(box, rng, {200, 0.05, 10000}, c, rad, "big");
  place_without_overlap(box, rng, {2000, 0.002, 10000}, c, rad, "small");
  for (std::size_t i = 200; i < c.size(); ++i)
    for (std::size_t j = 0; j < 200; ++j) ASSERT_GE(norm(box.min_image(c[i] - c[j])), 0.052);
}

TEST(Placement, PositionsAreUniform) {
  // Chi-square of 20000 points over 5x5x5 cells: 124 degrees of freedom, 99.9 % quantile 170.
  // And per axis over 10 bins: 9 degrees of freedom, 99.9 % quantile 27.9.
  const PeriodicBox box({2.0, 1.0, 1.5});
  Random rng(7);
  std::vector<Vec3> c;
  std::vector<double> rad;
  place_without_overlap(box, rng, {20000, 1e-4, 100}, c, rad, "point");
  std::vector<double> cells(125, 0.0), ax[3] = {std::vector<double>(10), std::vector<double>(10), std::vector<double>(10)};
  for (const auto& p : c) {
    const int ix = static_cast<int>(p.x / 2.0 * 5), iy = static_cast<int>(p.y * 5), iz = static_cast<int>(p.z / 1.5 * 5);
    cells[static_cast<std::size_t>((iz * 5 + iy) * 5 + ix)] += 1;
    ax[0][static_cast<std::size_t>(p.x / 2.0 * 10)] += 1;
    ax[1][static_cast<std::size_t>(p.y * 10)] += 1;
    ax[2][static_cast<std::size_t>(p.z / 1.5 * 10)] += 1;
  }
  auto chi2 = [](const std::vector<double>& h, double expected) {
    double s = 0;
    for (double o : h) s += (o - expected) * (o - expected) / expected;
    return s;
  };
  EXPECT_LT(chi2(cells, 20000.0 / 125), 170.0);
  for (auto& a : ax) EXPECT_LT(chi2(a, 2000.0), 27.9);
  // A non-uniform sample must fail the same statistic (the test can fail).
  std::vector<double> skew(10, 2000.0);
  skew[0] += 300;
  skew[9] -= 300;
  EXPECT_GT(chi2(skew, 2000.0), 27.9);
}

TEST(Placement, TheSeedDeterminesTheScene) {
  const PeriodicBox box = PeriodicBox::cube(1.0);
  std::vector<Vec3> a, b, c;
  std::vector<double> ra, rb, rc;
  Random r1(5), r2(5), r3(6);
  place_without_overlap(box, r1, {100, 0.01, 100}, a, ra, "x");
  place_without_overlap(box, r2, {100, 0.01, 100}, b, rb, "x");
  place_without_overlap(box, r3, {100, 0.01, 100}, c, rc, "x");
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].z, b[i].z);
  }
  EXPECT_NE(a[0].x, c[0].x);
  // The generator is xoshiro256**: from the state {1, 2, 3, 4} its first output is
  // rotl(2 * 5, 7) * 9 = 11520 by the algorithm's definition, on every platform.
  Random ref(0);
  const std::uint64_t s[4] = {1, 2, 3, 4};
  ref.set_state(s);
  EXPECT_EQ(ref.next(), 11520u);
  Random r(5);
  const double u = r.uniform();
  Random again(5);
  EXPECT_EQ(u, again.uniform());
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
}

TEST(Placement, AFullBoxFailsClearly) {
  const PeriodicBox box = PeriodicBox::cube(1.0);
  Random rng(1);
  std::vector<Vec3> c;
  std::vector<double> rad;
  try {
    place_without_overlap(box, rng, {100, 0.2, 50}, c, rad, "structural");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("placement failed: structural particle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/placement_tries"), std::string::npos);
  }
}
