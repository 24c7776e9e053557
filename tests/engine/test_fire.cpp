// FIRE (Bitzek et al. 2006) as the engine's alternative relaxation scheme.
//
// Analytic checks: (1) a step that starts uphill (F.v <= 0) zeroes the velocities and then kicks
// with dt F/m at f_dec times the rule's dt; (2) a downhill step mixes v towards F with
// |v| preserved by the mixing; (3) a jammed random packing relaxes to force balance, and
// System::time() is the sum of the adaptive steps, not steps x dt.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/observables.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

EngineConfig fire_config(double edge) {
  auto cfg = make_config({{"S", 1000.0, 1e3, 1e-2, 0.0}}, PeriodicBox::cube(edge), 0.1, DampingKind::fire, 0.0, 1.0);
  return cfg;
}

// Two unit-radius spheres overlapping by 0.1 along x.
ParticleState overlapping_pair(double edge, Vec3 v0, Vec3 v1) {
  ParticleState st;
  const Vec3 c{edge / 2, edge / 2, edge / 2};
  st.position = {c - Vec3{0.95, 0, 0}, c + Vec3{0.95, 0, 0}};
  st.velocity = {v0, v1};
  st.radius = {1.0, 1.0};
  st.species = {0, 0};
  return st;
}

TEST(Fire, UphillStepRestartsFromRestAtTheReducedStep) {
  const double edge = 10.0;
  // Velocities pushing the spheres further together: F.v < 0.
  System sys(fire_config(edge), overlapping_pair(edge, {0.01, 0, 0}, {-0.01, 0, 0}));
  const double dt = sys.dt(), im = sys.state().inv_mass[0];
  const double f = 1e3 * 0.1 / 2.0;  // series stiffness of two equal springs x overlap, N
  const Vec3 x0 = sys.state().position[0];
  sys.advance(1);
  const double dt1 = 0.5 * dt;  // f_dec = 0.5
  EXPECT_NEAR(sys.state().velocity[0].x, -dt1 * f * im, 1e-12 * std::abs(dt1 * f * im));
  EXPECT_NEAR(sys.state().velocity[1].x, dt1 * f * im, 1e-12 * std::abs(dt1 * f * im));
  EXPECT_NEAR(sys.state().position[0].x - x0.x, -dt1 * dt1 * f * im, 1e-12 * dt1 * dt1 * f * im);
  EXPECT_DOUBLE_EQ(sys.time(), dt1);
}

TEST(Fire, DownhillStepMixesTowardsTheForceKeepingSpeed) {
  const double edge = 10.0;
  // Sphere 0 moves apart along x (downhill) and sideways along y; sphere 1 at rest.
  const Vec3 v0{-0.02, 0.03, 0.0};
  System sys(fire_config(edge), overlapping_pair(edge, v0, {0, 0, 0}));
  const double dt = sys.dt(), im = sys.state().inv_mass[0];
  const double f = 1e3 * 0.1 / 2.0;
  sys.advance(1);  // P = F.v > 0 but n_delay not passed: dt and alpha unchanged (0.1)
  const double alpha = 0.1;
  const double vnorm = std::sqrt(dot(v0, v0));           // |v| over both particles
  const double fnorm = std::sqrt(2.0) * f;               // |F| over both particles
  const Vec3 mixed0 = v0 * (1 - alpha) + Vec3{-f, 0, 0} * (alpha * vnorm / fnorm);
  const Vec3 mixed1 = Vec3{f, 0, 0} * (alpha * vnorm / fnorm);
  const Vec3 e0 = mixed0 + Vec3{-f, 0, 0} * (dt * im);
  const Vec3 e1 = mixed1 + Vec3{f, 0, 0} * (dt * im);
  for (int c = 0; c < 3; ++c) {
    const double a0 = c == 0 ? sys.state().velocity[0].x : c == 1 ? sys.state().velocity[0].y : sys.state().velocity[0].z;
    const double b0 = c == 0 ? e0.x : c == 1 ? e0.y : e0.z;
    EXPECT_NEAR(a0, b0, 1e-14);
  }
  EXPECT_NEAR(sys.state().velocity[1].x, e1.x, 1e-14);
  EXPECT_DOUBLE_EQ(sys.time(), dt);
}

TEST(Fire, RelaxesAJammedPackingToForceBalance) {
  // 300 spheres of radius 1 at Phi 0.70 in a periodic box: overlapping, jammed.
  const std::size_t n = 300;
  const double phi = 0.70;
  const double edge = std::cbrt(n * 4.0 / 3.0 * std::numbers::pi / phi);
  ParticleState st;
  Random rng(11);
  for (std::size_t i = 0; i < n; ++i) {
    st.position.push_back({rng.uniform() * edge, rng.uniform() * edge, rng.uniform() * edge});
    st.radius.push_back(1.0);
    st.species.push_back(0);
  }
  System sys(fire_config(edge), st);
  const double e0 = relaxation_metrics(sys).strain_energy;
  double ratio = 1.0;
  std::uint64_t steps = 0;
  for (; steps < 200000 && ratio > 1e-6; steps += 500) {
    sys.advance(500);
    ratio = relaxation_metrics(sys).unbalanced_force_ratio;
  }
  EXPECT_LT(ratio, 1e-6) << "after " << steps << " steps";
  EXPECT_LT(relaxation_metrics(sys).strain_energy, e0);
  // FIRE grows its step up to dt_max = 2 rule steps: simulated time exceeds steps x dt.
  EXPECT_GT(sys.time(), 1.2 * static_cast<double>(sys.step_count()) * sys.dt());
  EXPECT_LE(sys.time(), 2.0 * static_cast<double>(sys.step_count()) * sys.dt() * (1 + 1e-12));
}

TEST(Fire, RefusesFrictionalScenes) {
  auto cfg = make_config({{"S", 1000.0, 1e3, 1e-2, 0.5}}, PeriodicBox::cube(10.0), 0.1, DampingKind::fire, 0.0, 1.0);
  EXPECT_THROW(System(cfg, overlapping_pair(10.0, {}, {})), EngineError);
}

}  // namespace
}  // namespace vem::dem
