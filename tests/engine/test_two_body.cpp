// Two-sphere head-on collisions against the analytic linear-spring solution.
//
// Undamped: the relative coordinate is a harmonic oscillator of frequency w = sqrt(k / m_eff)
// while the spheres overlap, so the contact lasts T = pi / w and the restitution is 1.
// Local damping d (Cundall, per component): the force is scaled by (1 + d) while it opposes the
// velocity (loading) and by (1 - d) while it pushes along it (unloading); in the centre-of-mass
// frame both spheres turn at the same instant, so the contact is a quarter period at
// w sqrt(1 + d) followed by a quarter period at w sqrt(1 - d):
//   T = (pi / 2) sqrt(m_eff / k) [(1 + d)^-1/2 + (1 - d)^-1/2],   e = sqrt((1 - d) / (1 + d)).
//
// Discretisation error bounds used as tolerances:
//  * duration: the steps with overlap > 0 form one run of N steps; the continuous contact interval
//    of the discrete (leapfrog) trajectory has length pi / w~ with sin(w~ dt / 2) = w dt / 2, and an
//    interval of length T contains between T/dt - 1 and T/dt + 1 grid points; with O(w dt) slack
//    at entry and exit this gives |N dt - T| <= 2 dt.
//  * restitution: leapfrog exactly conserves v(n-1/2) v(n+1/2) / 2 + w^2 x(n)^2 / 2 while in contact;
//    at entry and exit the kink of the force changes it by at most w^2 (v dt)^2 / 8, i.e.
//    (w dt)^2 / 4 of the relative kinetic energy, each, so |e - 1| <= (w dt)^2 / 4 (the measured
//    error is ~1/20 of that). With local damping the switch
//    from loading to unloading happens on the grid, not at the turning instant: there the relative
//    velocity is itself O(w^2 x dt), so the energy error is again second order: we allow
//    (w_load dt)^2 (1 + d) / (1 - d) (the measured error is about 1/8 of that).
//  * duration with local damping: the turning step uses the loading factor (1 + d) for a whole
//    step (sgn of v(n-1/2)), i.e. up to 2 d k x_max dt / m_eff too much impulse; unloading at
//    w^2 (1 - d) then starts early by up to 2 d / (1 - d) dt. So |N dt - T| <= (2 + 2d/(1-d)) dt
//    (measured: -0.87 dt at d = 0.3, -4.3 dt at d = 0.7, against 2.86 dt and 6.7 dt).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;
using test::sphere_mass;

struct Collision {
  std::size_t contact_steps = 0;  // steps n with overlap(x(n)) > 0
  std::size_t contact_runs = 0;   // separate runs of such steps (1 for a single contact)
  double dt = 0.0;
  double restitution = 0.0;
  double max_overlap = 0.0;
  Vec3 momentum_in, momentum_out;  // kg m/s
  Vec3 v_out[2];
};

// Sphere 0 at the box centre - n D/2 moving at u0 n, sphere 1 at centre + n D/2 moving at u1 n,
// D = r0 + r1 + gap. Runs until the spheres have separated, then 200 steps more.
Collision collide(const EngineConfig& cfg, double r0, double r1, std::uint8_t s0, std::uint8_t s1,
                  Vec3 n, double u0, double u1, double gap) {
  n = n * (1.0 / norm(n));
  const Vec3 c = cfg.box.edges() * 0.5;
  const double sep = r0 + r1 + gap;
  ParticleState st;
  st.position = {c - n * (sep / 2), c + n * (sep / 2)};
  st.velocity = {n * u0, n * u1};
  st.radius = {r0, r1};
  st.species = {s0, s1};
  System sys(cfg, st);
  Collision out;
  out.dt = sys.dt();
  const auto momentum = [&] {
    const auto& s = sys.state();
    return s.velocity[0] * (1.0 / s.inv_mass[0]) + s.velocity[1] * (1.0 / s.inv_mass[1]);
  };
  out.momentum_in = momentum();
  bool inside = false;
  std::size_t after = 0;
  for (std::size_t step = 0; step < 2000000 && after < 200; ++step) {
    const auto& s = sys.state();
    const double overlap = r0 + r1 - norm(sys.box().min_image(s.position[1] - s.position[0]));
    if (overlap > 0.0) {
      if (!inside) ++out.contact_runs;
      inside = true;
      ++out.contact_steps;
      out.max_overlap = std::max(out.max_overlap, overlap);
    } else {
      inside = false;
      if (out.contact_runs > 0) ++after;
    }
    sys.advance(1);
  }
  const auto& s = sys.state();
  out.v_out[0] = s.velocity[0];
  out.v_out[1] = s.velocity[1];
  out.momentum_out = momentum();
  out.restitution = dot(s.velocity[1] - s.velocity[0], n) / (u0 - u1);
  return out;
}

struct Pair {
  double r0, r1, rho0, rho1, k0, k1;
};

void expect_elastic(const Pair& p, Vec3 n, double u0, double u1, double safety) {
  const std::vector<Species> sp = {{"a", p.rho0, p.k0, 0.0, 0.0}, {"b", p.rho1, p.k1, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(20.0), 0.2, DampingKind::none, 0.0, safety);
  const double m0 = sphere_mass(p.rho0, p.r0), m1 = sphere_mass(p.rho1, p.r1);
  const double m_eff = m0 * m1 / (m0 + m1);
  const double k = p.k0 * p.k1 / (p.k0 + p.k1);  // springs in series
  const double w = std::sqrt(k / m_eff);
  const double T = std::numbers::pi / w;

  const Collision c = collide(cfg, p.r0, p.r1, 0, 1, n, u0, u1, 0.01 * p.r1);
  ASSERT_EQ(c.contact_runs, 1u);
  ASSERT_GT(T / c.dt, 200.0) << "safety too large for a resolved contact";
  EXPECT_NEAR(static_cast<double>(c.contact_steps) * c.dt, T, 2.0 * c.dt);
  EXPECT_NEAR(c.restitution, 1.0, (w * c.dt) * (w * c.dt) / 4);
  EXPECT_NEAR(c.max_overlap, (u0 - u1) / w, (u0 - u1) / w * 1e-3 + (u0 - u1) * c.dt);
  // Head-on: nothing leaves the line of centres; momentum is conserved to round-off.
  for (const Vec3& v : c.v_out) EXPECT_LT(norm(v - n * (dot(v, n) / dot(n, n))), 1e-12 * norm(v));
  const double p_scale = m0 * std::fabs(u0) + m1 * std::fabs(u1);
  EXPECT_LT(norm(c.momentum_out - c.momentum_in), 1e-12 * p_scale);
}

TEST(Contact, HeadOnEqualSpheresUndamped) {
  expect_elastic({1.0, 1.0, 1000.0, 1000.0, 1e5, 1e5}, {1, 0, 0}, 0.05, -0.05, 0.04);
}

TEST(Contact, HeadOnUnequalMassesAndSpeciesUndamped) {
  // Unequal radius, density and stiffness; lab frame (centre of mass moving); axis and diagonal.
  const Pair p{1.0, 0.6, 1000.0, 3000.0, 1e5, 4e4};
  expect_elastic(p, {1, 0, 0}, 0.1, -0.03, 0.04);
  expect_elastic(p, {1, -2, 2}, 0.02, -0.09, 0.04);
  expect_elastic({0.5, 1.5, 2500.0, 800.0, 3e4, 2e5}, {0, 1, 1}, 0.07, 0.01, 0.03);
}

TEST(Contact, DtDerivedBoundsHoldAtCoarseAndFineSteps) {
  // The same dt-derived bounds hold at a coarse step (about 55 steps per contact) and at a 4x
  // finer one (bounds 4x and 16x tighter), off the coordinate axes.
  const Pair p{1.0, 0.6, 1000.0, 3000.0, 1e5, 4e4};
  const std::vector<Species> sp = {{"a", p.rho0, p.k0, 0.0, 0.0}, {"b", p.rho1, p.k1, 0.0, 0.0}};
  const double m0 = sphere_mass(p.rho0, p.r0), m1 = sphere_mass(p.rho1, p.r1);
  const double w = std::sqrt(p.k0 * p.k1 / (p.k0 + p.k1) / (m0 * m1 / (m0 + m1)));
  for (double safety : {0.2, 0.05}) {
    const auto cfg = make_config(sp, PeriodicBox::cube(20.0), 0.2, DampingKind::none, 0.0, safety);
    const Collision c = collide(cfg, p.r0, p.r1, 0, 1, {1, 1, 0}, 0.1, -0.03, 0.006);
    ASSERT_EQ(c.contact_runs, 1u);
    EXPECT_NEAR(static_cast<double>(c.contact_steps) * c.dt, std::numbers::pi / w, 2.0 * c.dt);
    EXPECT_NEAR(c.restitution, 1.0, (w * c.dt) * (w * c.dt) / 4) << "safety " << safety;
  }
}

void expect_local_damping(double d, Vec3 n, double safety) {
  const double r = 1.0, rho = 2000.0, kp = 2e5;
  const std::vector<Species> sp = {{"s", rho, kp, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(20.0), 0.2, DampingKind::local, d, safety);
  const double m = sphere_mass(rho, r);
  const double m_eff = m / 2, k = kp / 2;
  const double T = std::numbers::pi / 2 * std::sqrt(m_eff / k) *
                   (1.0 / std::sqrt(1.0 + d) + 1.0 / std::sqrt(1.0 - d));
  const double e = std::sqrt((1.0 - d) / (1.0 + d));
  const double w_load = std::sqrt(k * (1.0 + d) / m_eff);

  // Centre-of-mass frame: equal masses, equal and opposite velocities.
  const Collision c = collide(cfg, r, r, 0, 0, n, 0.04, -0.04, 0.01);
  ASSERT_EQ(c.contact_runs, 1u);
  ASSERT_GT(T / c.dt, 200.0);
  const double wdt2 = (w_load * c.dt) * (w_load * c.dt);
  EXPECT_NEAR(static_cast<double>(c.contact_steps) * c.dt, T, (2.0 + 2.0 * d / (1.0 - d)) * c.dt)
      << "d = " << d;
  EXPECT_NEAR(c.restitution, e, wdt2 * (1.0 + d) / (1.0 - d)) << "d = " << d;
  // Max overlap: quarter period of loading, v_rel / w_load.
  EXPECT_NEAR(c.max_overlap, 0.08 / w_load, 0.08 / w_load * 1e-3 + 0.08 * c.dt);
  // The COM stays at rest: the two velocities remain exactly opposite.
  EXPECT_EQ(c.v_out[0].x, -c.v_out[1].x);
  EXPECT_EQ(c.v_out[0].y, -c.v_out[1].y);
  EXPECT_EQ(c.v_out[0].z, -c.v_out[1].z);
  // The tolerance is far tighter than the effect: an undamped contact (e = 1) would fail.
  EXPECT_GT(std::fabs(1.0 - e), 100.0 * wdt2 * (1.0 + d) / (1.0 - d));
}

TEST(Contact, LocalDampingRestitutionAndDuration) {
  expect_local_damping(0.3, {1, 0, 0}, 0.03);
  expect_local_damping(0.7, {0, 0, 1}, 0.03);
  expect_local_damping(0.7, {1, 1, 1}, 0.03);  // every component damped in step
}

}  // namespace
}  // namespace vem::dem
