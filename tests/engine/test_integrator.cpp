// The leapfrog update against its formulas, written out here one particle at a time:
//   v(n+1/2) = v(n-1/2) + dt * a(F, v, 1/m),  x(n+1) = wrap(x(n) + v(n+1/2) dt),
//   K = sum over fixed blocks of 1024 particles, in particle order, of (|v_mean|^2 / (1/m)) / 2,
// and the largest |v(n+1/2)|^2. The engine runs four particles at a time where AVX2 is there (at
// the steps without the energy) and two at a time where SSE2 is (integrator.hpp); it must give
// these very bits, zeros' signs and wrapped edges included.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <vector>

#include "dem/damping.hpp"
#include "dem/integrator.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/rng.hpp"
#include "dem/system.hpp"

namespace vem::dem {
namespace {

constexpr double kEdge[3] = {1.0, 0.75, 1.25};  // m

// Values that probe every branch: zeros of both signs, subnormals, large and tiny magnitudes
// (no particle moves by an edge in a step, as wrap requires).
constexpr double kSpecial[] = {0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, 0.3, -0.3, 2.5, -2.5, 50.0, -50.0};

struct Fixture {
  ParticleState state;
  PeriodicBox box{Vec3{kEdge[0], kEdge[1], kEdge[2]}};
  double dt = 1e-3;  // s

  explicit Fixture(std::size_t n) {
    state.resize(n, false);
    Random rng(7);
    // A third of the components take a special value, drawn independently for v and F, so
    // that every pairing of signs and zeros occurs.
    auto draw = [&](double scale) {
      const double u = rng.uniform();
      if (u < 1.0 / 3.0) return kSpecial[static_cast<std::size_t>(u * 3.0 * std::size(kSpecial))];
      return scale * (2.0 * rng.uniform() - 1.0);
    };
    for (std::size_t i = 0; i < n; ++i) {
      state.radius[i] = 1e-3;
      state.species[i] = 0;
      state.inv_mass[i] = i % 5 == 0 ? 3.7e2 : 0.25 + rng.uniform();
      double* v = &state.velocity[i].x;
      double* f = &state.force[i].x;
      double* x = &state.position[i].x;
      for (int c = 0; c < 3; ++c) {
        const std::size_t k = 3 * i + static_cast<std::size_t>(c);
        v[c] = draw(1.0);
        f[c] = draw(2.0);
        // Near either edge, so that some cross it by v dt and some land exactly on it.
        switch (k % 6) {
          case 0: x[c] = kEdge[c] - 1e-4 * rng.uniform(); break;
          case 1: x[c] = 1e-4 * rng.uniform(); break;
          case 2: x[c] = 0.0; break;
          case 3: x[c] = std::nextafter(kEdge[c], 0.0); break;
          default: x[c] = kEdge[c] * rng.uniform(); break;
        }
      }
    }
  }
};

template <class Damping>
StepSums reference_update(ParticleState& s, const Damping& damping, double dt) {
  StepSums total;
  for (std::size_t begin = 0; begin < s.size(); begin += kReductionBlock) {
    const std::size_t end = std::min(s.size(), begin + kReductionBlock);
    double twice_ke = 0.0, fastest = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
      const double im = s.inv_mass[i];
      double* v = &s.velocity[i].x;
      double* x = &s.position[i].x;
      const double* f = &s.force[i].x;
      double mean[3], next[3];
      for (int c = 0; c < 3; ++c) {
        next[c] = v[c] + dt * damping.acceleration(f[c], v[c], im);
        mean[c] = (v[c] + next[c]) * 0.5;
        v[c] = next[c];
        double y = x[c] + next[c] * dt;
        const double l = kEdge[c];
        if (y >= l) y -= l;
        else if (y < 0) y += l;
        if (y >= l) y = 0.0;
        x[c] = y;
      }
      twice_ke += (mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]) / im;
      fastest = std::max(fastest, next[0] * next[0] + next[1] * next[1] + next[2] * next[2]);
    }
    total += StepSums{0.5 * twice_ke, fastest};
  }
  return total;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// kEnergy false (the stepper's unchecked steps): the same velocities, positions and speed, and
// no energy (0).
template <bool kEnergy, class Damping>
void expect_same_bits(std::size_t n, const Damping& damping) {
  Fixture engine(n), reference(n);
  std::size_t at_rest = 0;  // components with v = +-0 and F != 0: where local damping's mask acts
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      if ((&engine.state.velocity[i].x)[c] == 0.0 && (&engine.state.force[i].x)[c] != 0.0) ++at_rest;
  NeighborList list(1e-4, ListKind::half);
  list.build(engine.state, engine.box);
  const PairTable pairs;
  StepContext ctx{engine.state, engine.box, pairs, list, engine.dt};
  std::vector<StepSums> scratch;
  const StepSums got = integrate<kEnergy>(ctx, damping, scratch);
  const StepSums want = reference_update(reference.state, damping, reference.dt);
  EXPECT_EQ(bits(got.kinetic_energy), bits(kEnergy ? want.kinetic_energy : 0.0)) << Damping::kName << ", N " << n;
  EXPECT_EQ(bits(got.speed_squared), bits(want.speed_squared)) << Damping::kName << ", N " << n;
  std::size_t differ = 0, wrapped = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const double gv = (&engine.state.velocity[i].x)[c], wv = (&reference.state.velocity[i].x)[c];
      const double gx = (&engine.state.position[i].x)[c], wx = (&reference.state.position[i].x)[c];
      if (bits(gv) != bits(wv) || bits(gx) != bits(wx)) ++differ;
      if (gx >= 0.0 && gx < kEdge[c]) ++wrapped;
    }
  EXPECT_EQ(differ, 0u) << Damping::kName << ", N " << n << ": components whose bits differ";
  EXPECT_EQ(wrapped, 3 * n) << "every component inside [0, l)";
  if (n > kReductionBlock) {
    EXPECT_GT(at_rest, 0u) << "the fixture must hold components at rest under a force";
  }
}

TEST(Integrator, TwoAtATimeGivesTheFormulasBitsForEveryDampingAndEveryTail) {
  // With the kinetic energy and without it.
  // 1 and 3: a lone particle and a pair plus one; 4 and 7: four, and four, a pair and one;
  // 2053: two full blocks and a tail of 5; 5121: enough particles for the threaded loop
  // (kParallelMin), ending in an odd block.
  for (const std::size_t n : {std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{7}, std::size_t{2053},
                              std::size_t{5121}}) {
    expect_same_bits<true>(n, NoDamping{});
    expect_same_bits<true>(n, LocalDamping{0.7});
    expect_same_bits<true>(n, ViscousDamping{40.0});
    expect_same_bits<false>(n, NoDamping{});
    expect_same_bits<false>(n, LocalDamping{0.7});
    expect_same_bits<false>(n, ViscousDamping{40.0});
  }
}

TEST(Integrator, TwoAndFourAtATimeKeepTheSpeedOfAParticleAfterANaN) {
  // std::max(running, NaN) keeps the running value; the two- and four-lane maxima must do the
  // same (the blow-up check reads the kinetic energy, which is NaN either way). With the energy
  // two at a time; without it four at a time, where AVX2 is there.
  for (const bool energy : {true, false}) {
    Fixture engine(9), reference(9);
    for (const std::size_t i : {1u, 6u})
      engine.state.force[i].y = reference.state.force[i].y = std::numeric_limits<double>::quiet_NaN();
    NeighborList list(1e-4, ListKind::half);
    list.build(engine.state, engine.box);
    const PairTable pairs;
    StepContext ctx{engine.state, engine.box, pairs, list, engine.dt};
    std::vector<StepSums> scratch;
    const StepSums got = energy ? integrate<true>(ctx, ViscousDamping{1.0}, scratch)
                                : integrate<false>(ctx, ViscousDamping{1.0}, scratch);
    const StepSums want = reference_update(reference.state, ViscousDamping{1.0}, reference.dt);
    if (energy) {
      EXPECT_TRUE(std::isnan(got.kinetic_energy));
    }
    EXPECT_EQ(bits(got.speed_squared), bits(want.speed_squared)) << (energy ? "with" : "without") << " the energy";
    EXPECT_FALSE(std::isnan(got.speed_squared));
  }
}

}  // namespace
}  // namespace vem::dem
