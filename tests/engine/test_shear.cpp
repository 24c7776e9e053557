// Incremental shear spring with Coulomb cap (PFC linear model):
//   F_s(m) = -k_s sum v_t dt, |F_s| <= mu F_n,   torque = arm x F_s, arm = contact point - centre,
// and the frictionless path allocating no tangential or rotational state at all.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dem/contact_laws.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

TEST(Shear, UpdateGrowsLinearlyThenSaturatesAtCoulombCap) {
  const Vec3 n{0, 0, 1};
  const Vec3 v_t{0.3, -0.4, 0.0};  // |v_t| = 0.5
  const double dt = 1e-3, k_s = 2e4, mu = 0.4, f_n = 50.0;
  const double cap = mu * f_n;                            // 20 N
  const double per_step = k_s * 0.5 * dt;                 // 10 N per step
  Vec3 spring{};
  for (int m = 1; m <= 6; ++m) {
    const Vec3 f = IncrementalShear::update(spring, n, v_t, dt, k_s, mu, f_n);
    const double expected = std::min(per_step * m, cap);
    EXPECT_NEAR(norm(f), expected, 1e-12 * cap) << "step " << m;
    // Opposes the sliding direction, stays in the tangent plane, and is the stored spring.
    EXPECT_NEAR(dot(f, v_t) / (norm(f) * 0.5), -1.0, 1e-14);
    EXPECT_EQ(f.z, 0.0);
    EXPECT_EQ(spring.x, f.x);
  }
  // Reversing the slip unloads elastically from the cap: cap - per_step, cap - 2 per_step, ...
  for (int m = 1; m <= 3; ++m) {
    const Vec3 f = IncrementalShear::update(spring, n, -v_t, dt, k_s, mu, f_n);
    EXPECT_NEAR(dot(f, v_t) / 0.5, -(cap - per_step * m), 1e-12 * cap) << "unload " << m;
  }
  // The cap follows the current normal force: halving F_n halves the stored force at once.
  Vec3 s2 = v_t * (-cap / 0.5);
  const Vec3 f2 = IncrementalShear::update(s2, n, Vec3{}, dt, k_s, mu, f_n / 2);
  EXPECT_NEAR(norm(f2), cap / 2, 1e-12 * cap);
  // mu = 0: never any shear force.
  Vec3 s0{};
  EXPECT_EQ(norm(IncrementalShear::update(s0, n, v_t, dt, k_s, 0.0, f_n)), 0.0);
}

TEST(Shear, UpdateRotatesSpringIntoNewTangentPlaneKeepingMagnitude) {
  const double theta = 0.1;
  const Vec3 n_new{std::sin(theta), 0.0, std::cos(theta)};  // normal tilted from z towards x
  Vec3 spring{3.0, 0.0, 0.0};                               // in the old plane (n = z)
  const Vec3 f = IncrementalShear::update(spring, n_new, Vec3{}, 1e-3, 1e4, 1.0, 100.0);
  EXPECT_NEAR(norm(f), 3.0, 1e-14);
  EXPECT_NEAR(dot(f, n_new), 0.0, 1e-14);
  EXPECT_NEAR(f.x, 3.0 * std::cos(theta), 1e-14);
  EXPECT_NEAR(f.z, -3.0 * std::sin(theta), 1e-14);
  // A spring along the new normal has no tangential part left: it is dropped.
  Vec3 along = n_new * 2.0;
  const Vec3 g = IncrementalShear::update(along, n_new, Vec3{}, 1e-3, 1e4, 1.0, 100.0);
  EXPECT_LT(norm(g), 1e-15);
}

TEST(Shear, UpdateIsOddSoRowsStayExactlyOpposite) {
  Random rng(5);
  for (int t = 0; t < 1000; ++t) {
    Vec3 n{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    n = n * (1.0 / norm(n));
    const Vec3 v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const Vec3 v_t = v - n * dot(v, n);
    Vec3 a{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
    Vec3 b = -a;
    const double f_n = rng.uniform(0, 30);
    const Vec3 fa = IncrementalShear::update(a, n, v_t, 1e-3, 1e4, 0.5, f_n);
    const Vec3 fb = IncrementalShear::update(b, -n, -v_t, 1e-3, 1e4, 0.5, f_n);
    ASSERT_EQ(fa.x, -fb.x);
    ASSERT_EQ(fa.y, -fb.y);
    ASSERT_EQ(fa.z, -fb.z);
    EXPECT_LE(norm(fa), 0.5 * f_n * (1 + 1e-15));
  }
}

// Two spheres held at a fixed normal overlap, sphere 1 sliding at +V y past sphere 0 at rest; the
// positions and velocities are reset before every step (state_changed: the list is rebuilt each
// step and the springs are carried over by (i, j)).
TEST(Shear, SystemSlidingPairBuildsSpringToCapWithTorque) {
  const std::vector<Species> sp = {{"a", 1000.0, 2e5, 1e5, 0.5}, {"b", 2000.0, 1e5, 5e4, 0.3}};
  const auto cfg = make_config(sp, PeriodicBox::cube(10.0), 0.2, DampingKind::none, 0, 0.2);
  const double r0 = 1.0, r1 = 0.7, overlap = 0.02;
  const double k_n = 2e5 * 1e5 / 3e5, k_s = 1e5 * 5e4 / 1.5e5, mu = 0.3;
  const Vec3 x0{5, 5, 5}, x1 = x0 + Vec3{r0 + r1 - overlap, 0, 0};
  ParticleState st;
  st.position = {x0, x1};
  st.radius = {r0, r1};
  st.species = {0, 1};
  System sys(cfg, st);
  ASSERT_TRUE(sys.frictional());
  const double dt = sys.dt();
  const double f_n = k_n * overlap, cap = mu * f_n;
  const int saturate = 80;
  const double V = cap / (k_s * dt * saturate);  // the cap is reached at step 80
  // Contact point and arms (the point sits mid-way in the overlap, a_i = r_i - U/2 from centre i).
  const Vec3 contact = x0 + Vec3{r0 - overlap / 2, 0, 0};
  const Vec3 arm0 = contact - x0, arm1 = contact - x1;
  ASSERT_NEAR(norm(arm1), r1 - overlap / 2, 1e-12);
  for (int m = 1; m <= 2 * saturate; ++m) {
    auto& s = sys.mutable_state();
    s.position = {x0, x1};
    s.velocity = {{0, 0, 0}, {0, V, 0}};
    s.angular_velocity = {{0, 0, 0}, {0, 0, 0}};
    sys.state_changed();
    sys.advance(1);
    const double fs = std::min(k_s * V * dt * m, cap);
    const Vec3 shear0{0, fs, 0};  // friction drags sphere 0 along with sphere 1
    const Vec3 f0 = Vec3{-f_n, 0, 0} + shear0;
    const auto& out = sys.state();
    EXPECT_LT(norm(out.force[0] - f0), 1e-9 * f_n) << "step " << m;
    EXPECT_LT(norm(out.force[1] + f0), 1e-9 * f_n) << "step " << m;
    EXPECT_LT(norm(out.torque[0] - cross(arm0, shear0)), 1e-9 * f_n * r0) << "step " << m;
    EXPECT_LT(norm(out.torque[1] - cross(arm1, -shear0)), 1e-9 * f_n * r0) << "step " << m;
  }
  // Hand values at the cap: friction pushes sphere 0 along +y at its +x side and sphere 1 along
  // -y at its -x side, so both torques are +z, of size a_i mu F_n.
  EXPECT_NEAR(sys.state().torque[0].z, (r0 - overlap / 2) * cap, 1e-9 * cap);
  EXPECT_NEAR(sys.state().torque[1].z, (r1 - overlap / 2) * cap, 1e-9 * cap);
  // The carried spring is the capped force, once per row, exactly opposite.
  const auto springs = sys.export_springs();
  ASSERT_EQ(springs.size(), 2u);
  EXPECT_NEAR(norm(springs[0].force), cap, 1e-12 * cap);
  EXPECT_EQ(springs[0].force.y, -springs[1].force.y);
}

TEST(Shear, MemoryCountsWhatTheStepperKeepsBetweenSteps) {
  // System::memory_bytes is what `vem bench` reports per particle. Besides the particle arrays and
  // the list it must count the stepper's per-entry state when frictional: the shear springs (one
  // Vec3 per entry). Frictionless, the stepper keeps nothing per entry (one pass: no pair scales).
  const std::vector<Species> sp = {{"a", 1000.0, 2e5, 1e5, 0.0}, {"b", 2000.0, 1e5, 5e4, 0.0}};
  auto cfg = make_config(sp, PeriodicBox::cube(6.0), 0.2, DampingKind::local, 0.7, 0.3);
  Random rng(8);
  const ParticleState st = test::random_scene(rng, cfg.box, {{0, 0.5, 40}, {1, 0.3, 40}}, 0.8, 0.1);
  const std::size_t n = st.size();
  {
    System sys(cfg, st);
    sys.advance(20);
    ASSERT_EQ(sys.neighbors().kind(), ListKind::half);
    const std::size_t particles = n * (3 * sizeof(Vec3) + 2 * sizeof(double) + 1);
    EXPECT_GE(sys.memory_bytes(), particles + sys.neighbors().memory_bytes());
    EXPECT_LT(sys.memory_bytes(), particles + sys.neighbors().memory_bytes() + sys.neighbors().entries() * sizeof(double));
  }
  cfg.species[0].mu = 0.5;
  System sys(cfg, st);
  sys.advance(20);
  const std::size_t particles = n * (5 * sizeof(Vec3) + 3 * sizeof(double) + 1);
  EXPECT_GE(sys.memory_bytes(), particles + sys.neighbors().memory_bytes() + sys.neighbors().entries() * sizeof(Vec3));
}

TEST(Shear, FrictionlessSceneAllocatesNoTangentialState) {
  const std::vector<Species> sp = {{"a", 1000.0, 2e5, 1e5, 0.0}, {"b", 2000.0, 1e5, 5e4, 0.0}};
  auto cfg = make_config(sp, PeriodicBox::cube(6.0), 0.2, DampingKind::local, 0.7, 0.3);
  Random rng(8);
  const ParticleState st = test::random_scene(rng, cfg.box, {{0, 0.5, 40}, {1, 0.3, 40}}, 0.8, 0.1);
  {
    System sys(cfg, st);
    sys.advance(20);
    EXPECT_FALSE(sys.frictional());
    EXPECT_EQ(sys.tangential_state_size(), 0u);
    EXPECT_TRUE(sys.state().angular_velocity.empty());
    EXPECT_TRUE(sys.state().torque.empty());
    EXPECT_TRUE(sys.state().inv_inertia.empty());
    EXPECT_EQ(sys.kernel_name().rfind("frictionless", 0), 0u) << sys.kernel_name();
    EXPECT_EQ(sys.kernel_name(), "frictionless+local");
    EXPECT_TRUE(sys.export_springs().empty());
    EXPECT_GT(sys.neighbors().entries(), 0u);
  }
  // The same scene with mu > 0 on one species: frictional kernel, one spring per list entry,
  // rotation arrays with I = 2/5 m r^2.
  cfg.species[0].mu = 0.5;
  System sys(cfg, st);
  sys.advance(20);
  EXPECT_TRUE(sys.frictional());
  EXPECT_EQ(sys.kernel_name().rfind("frictional+", 0), 0u) << sys.kernel_name();
  EXPECT_EQ(sys.tangential_state_size(), sys.neighbors().entries());
  EXPECT_GT(sys.tangential_state_size(), 0u);
  ASSERT_EQ(sys.state().angular_velocity.size(), st.size());
  for (std::size_t i = 0; i < st.size(); ++i) {
    const double m = 1.0 / sys.state().inv_mass[i], r = sys.state().radius[i];
    EXPECT_NEAR(sys.state().inv_inertia[i], 1.0 / (0.4 * m * r * r), 1e-12 * sys.state().inv_inertia[i]);
  }
  // Only pairs of species 0 have mu > 0 (mu_ab = min): some spring is non-zero after sliding.
  bool some_spring = false;
  for (const auto& rec : sys.export_springs())
    some_spring |= (st.species[rec.i] == 0 && st.species[rec.j] == 0);
  EXPECT_TRUE(some_spring);
  for (const auto& rec : sys.export_springs())
    EXPECT_TRUE(st.species[rec.i] == 0 && st.species[rec.j] == 0) << "spring on a mu = 0 pair";
}

}  // namespace
}  // namespace vem::dem
