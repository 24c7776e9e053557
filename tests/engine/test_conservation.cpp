// Conservation laws of the undamped leapfrog, and the exact decay of the viscous policy.
//
// Energy at step n: E(n) = K(n) + U(x(n)), K from System::kinetic_energy() (the mean of the two
// half-step velocities, reported by the advance that goes from x(n) to x(n+1)) and U the strain
// energy of x(n) from summarize_contacts, read before that advance.
//
// For a quadratic U leapfrog conserves I(n) = v(n-1/2).M.v(n+1/2)/2 + U(x(n)) exactly, and with the
// mean velocity K(n) = I-part + dt^2/8 F.M^-1.F, so
//   E(n) - E(0) = dt^2/8 [F(n).M^-1.F(n) - F(0).M^-1.F(0)],
// bounded by (w_max dt)^2/4 times the fluctuating energy (F.M^-1.F <= w_max^2 2 U_fluct):
// second order in dt, and halving dt divides the error by 4.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>

#include "dem/damping.hpp"
#include "dem/observables.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

struct EnergyRun {
  double max_abs_error = 0.0;  // J, max_n |E(n) - E(0)|
  double e0 = 0.0, k0 = 0.0;   // J
  double dt = 0.0;
  std::size_t min_contacts = ~std::size_t{0}, max_contacts = 0;
};

// FCC lattice, 3x3x3 cells of edge 2: 108 spheres, nearest neighbours at sqrt(2) overlapping by
// 5% of the diameter sum, second neighbours at 2 (gap 0.5): with thermal displacements of ~1e-3
// the 12 contacts of every sphere never open and no new one closes.
constexpr double kLatticeA = 2.0;
constexpr double kNn = 1.4142135623730951;
constexpr double kLatticeR = 1.05 * kNn / 2;
constexpr double kStiff = 1e4;    // particle k_n; pair k = 5e3
constexpr double kDensity = 1000.0;

EnergyRun run_lattice(double safety, double duration) {
  const std::vector<Species> sp = {{"s", kDensity, kStiff, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(3 * kLatticeA), 0.2, DampingKind::none, 0, safety);
  ParticleState st = test::fcc_lattice(3, kLatticeA, kLatticeR);
  Random rng(2024);
  Vec3 mean{};
  for (std::size_t i = 0; i < st.size(); ++i) {
    st.velocity.push_back({rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)});
    mean += st.velocity.back();
  }
  for (auto& v : st.velocity) v -= mean * (1.0 / static_cast<double>(st.size()));
  System sys(cfg, st);
  EnergyRun out;
  out.dt = sys.dt();
  const auto steps = static_cast<std::size_t>(std::llround(duration / sys.dt()));
  for (std::size_t n = 0; n < steps; ++n) {
    const ContactSummary c = summarize_contacts(sys);
    out.min_contacts = std::min(out.min_contacts, c.contacts);
    out.max_contacts = std::max(out.max_contacts, c.contacts);
    sys.advance(1);
    const double e = sys.kinetic_energy() + c.strain_energy;
    if (n == 0) {
      out.e0 = e;
      out.k0 = sys.kinetic_energy();
    }
    out.max_abs_error = std::max(out.max_abs_error, std::fabs(e - out.e0));
  }
  return out;
}

TEST(Energy, DenseLatticeErrorIsBoundedAndSecondOrder) {
  const double m = test::sphere_mass(kDensity, kLatticeR);
  const double k = kStiff / 2;
  const double overlap0 = 2 * kLatticeR - kNn;
  const double u_lattice = 108 * 6 * 0.5 * k * overlap0 * overlap0;  // 6 contacts per sphere
  // Gershgorin: each 3x3 block of the stiffness matrix has norm k (normal k, transverse
  // -k U/|d| with U/|d| < 1), 12 off-diagonal blocks and a diagonal block of norm <= 12 k:
  // w_max^2 <= 24 k / m. (The engine's dt = safety sqrt(m/2 / (12 k)), so w_max dt <= safety.)
  const double w_max = std::sqrt(24 * k / m);
  const double duration = 400 * 0.2 * std::sqrt(m / 2 / (12 * k));  // 400 coarse steps

  const EnergyRun coarse = run_lattice(0.2, duration);
  const EnergyRun fine = run_lattice(0.1, duration);
  ASSERT_NEAR(fine.dt, coarse.dt / 2, 1e-15 * coarse.dt);
  for (const EnergyRun* r : {&coarse, &fine}) {
    EXPECT_EQ(r->min_contacts, 108u * 6) << "a contact opened";
    EXPECT_EQ(r->max_contacts, 108u * 6) << "a contact closed";
    // The lattice is in equilibrium at t = 0, so the fluctuating energy is K(0).
    EXPECT_NEAR(r->e0, u_lattice + r->k0, 1e-9 * r->e0);
    const double bound = (w_max * r->dt) * (w_max * r->dt) / 4 * r->k0;
    EXPECT_LT(r->max_abs_error, bound) << "dt " << r->dt;
    EXPECT_GT(r->max_abs_error, 1e-6 * bound) << "error at round-off: the test would not see dt^2";
  }
  const double ratio = coarse.max_abs_error / fine.max_abs_error;
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

TEST(Energy, DiluteGasWithContactEventsStaysBounded) {
  // 64 spheres (r = 0.5) at 3.4% volume fraction, collisions of ~54 steps (safety 0.2). Between
  // contacts E = K exactly. A collision with relative kinetic energy E_rel = m_eff |v_rel|^2 / 2
  // (|v_rel| >= its normal part) changes the energy by at most (w dt)^2/4 E_rel at entry and the
  // same at exit (the kink of the force, see test_two_body.cpp), and while it lasts K carries
  // dt^2/8 F.M^-1.F <= (w dt)^2/4 E_rel, w = sqrt(k / m_eff). So
  //   |E(n) - E(0)| <= 3/4 (w dt)^2 sum over collisions of E_rel.
  const double r = 0.5, kp = 2e6, rho = 1000.0;
  const std::vector<Species> sp = {{"g", rho, kp, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(10.0), 0.3, DampingKind::none, 0, 0.2);
  Random rng(31);
  const ParticleState st = test::random_scene(rng, cfg.box, {{0, r, 64}}, 1.0, 1.0);
  System sys(cfg, st);
  const double m = test::sphere_mass(rho, r), m_eff = m / 2;
  const double w = std::sqrt(kp / 2 / m_eff);
  std::set<std::pair<std::uint32_t, std::uint32_t>> previous;
  std::size_t events = 0;
  double e_rel_sum = 0.0, e0 = 0.0, max_err = 0.0;
  for (std::size_t n = 0; n < 5000; ++n) {
    const auto& s = sys.state();
    const test::PairForces bf = test::brute_force(s.position, s.radius, s.species, sys.box(), sys.pairs());
    std::set<std::pair<std::uint32_t, std::uint32_t>> now(bf.contact_pairs.begin(), bf.contact_pairs.end());
    for (const auto& [i, j] : now)
      if (previous.count({i, j}) == 0) {
        ++events;
        const Vec3 v = s.velocity[i] - s.velocity[j];  // v(n-1/2): no force before entry
        e_rel_sum += 0.5 * m_eff * dot(v, v);
      }
    previous = std::move(now);
    const double u = summarize_contacts(sys).strain_energy;
    sys.advance(1);
    const double e = sys.kinetic_energy() + u;
    if (n == 0) e0 = e;
    max_err = std::max(max_err, std::fabs(e - e0));
  }
  ASSERT_GT(events, 20u) << "too few collisions to test anything";
  const double wdt2 = (w * sys.dt()) * (w * sys.dt());
  EXPECT_LT(max_err, 0.75 * wdt2 * e_rel_sum);
  EXPECT_GT(max_err, 1e-8 * e0) << "no collision error at all: contacts not resolved as expected";
}

TEST(Momentum, ConservedToRoundOffInDenseRandomSystem) {
  // Two species (different radius, density and stiffness), overlaps up to 20% of r_i + r_j,
  // 400 steps undamped. Pair forces are exactly opposite (odd minimum image, symmetric k), so the
  // total momentum changes only by the rounding of m (dt F / m) per particle.
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 0.0, 0.0}, {"b", 3000.0, 4e4, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(5.0), 0.1, DampingKind::none, 0, 0.3);
  Random rng(4242);
  const ParticleState st = test::random_scene(rng, cfg.box, {{0, 0.5, 70}, {1, 0.3, 60}}, 0.8, 0.3);
  System sys(cfg, st);
  const auto momentum = [&](double& abs_sum) {
    const auto& s = sys.state();
    Vec3 p{};
    abs_sum = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      p += s.velocity[i] * (1.0 / s.inv_mass[i]);
      abs_sum += norm(s.velocity[i]) / s.inv_mass[i];
    }
    return p;
  };
  double scale = 0.0;
  const Vec3 p0 = momentum(scale);
  double worst = 0.0, max_force = 0.0;
  for (int n = 0; n < 400; ++n) {
    sys.advance(1);
    double abs_sum = 0.0;
    const Vec3 p = momentum(abs_sum);
    scale = std::max(scale, abs_sum);
    worst = std::max(worst, norm(p - p0));
    for (const Vec3& f : sys.state().force) max_force = std::max(max_force, norm(f));
  }
  EXPECT_GT(max_force * sys.dt() * 400, 0.1 * scale) << "forces too weak to test conservation";
  EXPECT_LE(worst, 1e-12 * scale);
}

TEST(EnergyDissipation, ViscousDecayIsExplicitAndExact) {
  // Free particles (no contact): v(n+1/2) = v(n-1/2) (1 - dt 2 zeta / t0), the same rate for
  // both masses (mass-proportional c = 2 zeta m / t0), per component.
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 0.0, 0.0}, {"b", 7000.0, 1e5, 0.0, 0.0}};
  auto cfg = make_config(sp, PeriodicBox::cube(20.0), 0.2, DampingKind::none, 0, 0.3);
  ParticleState st;
  st.position = {{2, 2, 2}, {12, 12, 12}};
  st.radius = {1.0, 0.7};
  st.species = {0, 1};
  st.velocity = {{0.3, -0.2, 0.05}, {-1.0, 0.0, 2.0}};
  const double dt = System(cfg, st).dt();
  cfg.damping.kind = DampingKind::viscous;
  cfg.damping.t0 = 3.0;
  cfg.damping.coefficient = 0.01 * cfg.damping.t0 / (2 * dt);  // rate dt = 0.01
  System sys(cfg, st);
  ASSERT_EQ(sys.dt(), dt);
  const double a = 1.0 - dt * 2 * cfg.damping.coefficient / cfg.damping.t0;
  const int steps = 200;
  sys.advance(steps);
  const double expected = std::pow(a, steps);
  const double tol = 4 * steps * 1.1102230246251565e-16;  // per-step rounding, relative
  const double given[2][3] = {{0.3, -0.2, 0.05}, {-1.0, 0.0, 2.0}};
  for (int i = 0; i < 2; ++i) {
    const Vec3 v = sys.state().velocity[static_cast<std::size_t>(i)];
    const double got[3] = {v.x, v.y, v.z};
    for (int d = 0; d < 3; ++d)
      EXPECT_NEAR(got[d], given[i][d] * expected, tol * std::fabs(given[i][d]) + 1e-300);
  }
  // Explicit, not exponential or semi-implicit: those differ by ~1% here.
  const double vx = sys.state().velocity[0].x / 0.3;
  EXPECT_GT(std::fabs(vx - std::exp(-0.01 * steps)), 1e-3);
  EXPECT_GT(std::fabs(vx - std::pow(1.0 / 1.01, steps)), 1e-3);
  // The free particles moved by dt sum v, so positions confirm the half-step velocities.
  const double travelled = 0.3 * dt * a * (1 - std::pow(a, steps)) / (1 - a);
  EXPECT_NEAR(sys.state().position[0].x, 2.0 + travelled, 1e-12);
}

TEST(EnergyDissipation, LocalDampingLeavesFreeParticleUntouched) {
  // Local damping scales with |F|: with no contact force a particle coasts exactly.
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(20.0), 0.2, DampingKind::local, 0.7, 0.3);
  ParticleState st;
  st.position = {{2, 2, 2}};
  st.radius = {1.0};
  st.species = {0};
  st.velocity = {{0.3, -0.2, 0.05}};
  System sys(cfg, st);
  sys.advance(100);
  EXPECT_EQ(sys.state().velocity[0].x, 0.3);
  EXPECT_EQ(sys.state().velocity[0].y, -0.2);
  EXPECT_EQ(sys.state().velocity[0].z, 0.05);
}

TEST(EnergyDissipation, LocalDampingIsTheProductWithTheSignOfVBitForBit) {
  // The policy computes d |F| sgn(v) with the sign of v and a mask, not a product with
  // sgn(v) in {-1, 0, 1}; the results must be the same bits, zeros' signs included, so that runs
  // stay those of the product form.
  const LocalDamping damping{0.7};
  const double values[] = {0.0, -0.0, 5e-324, -5e-324, 2.2e-308, 1e-12, -1e-12, 0.3, -0.3, 7.5, -7.5, 1e300, -1e300};
  const double inv_masses[] = {1.0, 3.7e4, 2.5e-3};
  std::size_t compared = 0;
  for (double f : values)
    for (double v : values)
      for (double im : inv_masses) {
        const double sgn = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
        const double expected = (f - 0.7 * std::fabs(f) * sgn) * im;
        const double got = damping.acceleration(f, v, im);
        EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(expected))
            << "f " << f << ", v " << v << ", 1/m " << im << ": " << got << " against " << expected;
        ++compared;
      }
  EXPECT_EQ(compared, 13u * 13u * 3u);
}

}  // namespace
}  // namespace vem::dem
