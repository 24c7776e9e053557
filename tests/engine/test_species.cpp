// Series stiffness between species: PFC's linear model puts the two particles' springs in
// series, k_ab = k_a k_b / (k_a + k_b) (normal and shear separately); friction is min(mu_a, mu_b).
#include <gtest/gtest.h>

#include "dem/species.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

TEST(Species, PairTableSeriesStiffnessAndFriction) {
  const std::vector<Species> sp = {{"a", 1000.0, 3e5, 1e5, 0.5},
                                   {"b", 2500.0, 1e5, 4e4, 0.2},
                                   {"c", 800.0, 7e4, 0.0, 0.0}};
  const PairTable t(sp);
  ASSERT_EQ(t.species_count(), 3u);
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t b = 0; b < 3; ++b) {
      const double kn = sp[a].k_n * sp[b].k_n / (sp[a].k_n + sp[b].k_n);
      EXPECT_NEAR(t.k_n(a, b), kn, 1e-15 * kn) << a << "," << b;
      EXPECT_EQ(t.k_n(a, b), t.k_n(b, a));  // symmetric to the bit (Newton's third law)
      const double ks_sum = sp[a].k_s + sp[b].k_s;
      const double ks = ks_sum > 0 ? sp[a].k_s * sp[b].k_s / ks_sum : 0.0;
      EXPECT_NEAR(t.k_s(a, b), ks, 1e-15 * ks) << a << "," << b;
      EXPECT_EQ(t.mu(a, b), std::min(sp[a].mu, sp[b].mu));
    }
  // Hand values: a-a is half of k_a, a-b = 3e5 * 1e5 / 4e5 = 75000.
  EXPECT_DOUBLE_EQ(t.k_n(0, 0), 1.5e5);
  EXPECT_DOUBLE_EQ(t.k_n(0, 1), 7.5e4);
  EXPECT_DOUBLE_EQ(t.k_s(0, 1), 1e5 * 4e4 / 1.4e5);
  EXPECT_EQ(t.k_s(2, 2), 0.0);  // 0/0 guarded
  EXPECT_TRUE(t.frictional());
  EXPECT_FALSE(PairTable({sp[2]}).frictional());
  // One frictionless species makes its pairs frictionless but the table frictional.
  const PairTable t2({sp[0], sp[2]});
  EXPECT_EQ(t2.mu(0, 1), 0.0);
  EXPECT_TRUE(t2.frictional());
}

TEST(Species, ContactForcesUseSeriesStiffness) {
  // Three isolated pairs in one box: a-a, a-b, b-b, each with its own overlap.
  const double ka = 3e5, kb = 1e5;
  const std::vector<Species> sp = {{"a", 1000.0, ka, 0.0, 0.0}, {"b", 2500.0, kb, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(30.0), 0.1, DampingKind::none, 0.0, 0.1);
  const double ra = 1.0, rb = 0.6;
  struct P {
    std::uint8_t s0, s1;
    double r0, r1, overlap, k;
    Vec3 at, n;
  };
  const P pairs[] = {{0, 0, ra, ra, 0.02, ka / 2, {5, 5, 5}, {1, 0, 0}},
                     {0, 1, ra, rb, 0.013, ka * kb / (ka + kb), {15, 15, 15}, {0.6, 0.8, 0}},
                     {1, 1, rb, rb, 0.007, kb / 2, {25, 25, 25}, {0, 0.28, -0.96}}};
  ParticleState st;
  for (const P& p : pairs) {
    st.position.push_back(p.at);
    st.position.push_back(p.at + p.n * (p.r0 + p.r1 - p.overlap));
    st.radius.insert(st.radius.end(), {p.r0, p.r1});
    st.species.insert(st.species.end(), {p.s0, p.s1});
  }
  System sys(cfg, st);
  sys.advance(1);
  const auto& f = sys.state().force;  // F(0) at x(0)
  for (std::size_t q = 0; q < 3; ++q) {
    const P& p = pairs[q];
    const double fn = p.k * p.overlap;
    const Vec3 e0 = f[2 * q] + p.n * fn;   // particle 0 pushed along -n
    const Vec3 e1 = f[2 * q + 1] - p.n * fn;
    // Positions up to 26 m carry ~4e-15 m of rounding, ~1e-12 of the smallest overlap.
    EXPECT_LT(norm(e0), 1e-11 * fn) << "pair " << q;
    EXPECT_LT(norm(e1), 1e-11 * fn) << "pair " << q;
    // Parallel-springs (sum) or the particle's own stiffness would be far off.
    EXPECT_GT(std::fabs(norm(f[2 * q]) - sp[p.s0].k_n * p.overlap), 0.1 * fn);
  }
}

}  // namespace
}  // namespace vem::dem
