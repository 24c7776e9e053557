// Observables on hand-built configurations with hand-computed values, and coordination_number
// against a brute-force count over all 27 periodic images.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/errors.hpp"
#include "dem/observables.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

std::vector<Species> two_species() {
  return {{"a", 1000.0, 3e5, 0.0, 0.0}, {"b", 2000.0, 1e5, 0.0, 0.0}};
}

TEST(Observables, NoContactsGiveZeros) {
  const auto cfg = make_config(two_species(), PeriodicBox::cube(20.0), 0.5, DampingKind::none, 0, 0.3);
  ParticleState st;
  st.position = {{2, 2, 2}, {2 + 2.0 + 1e-9, 2, 2}, {10, 10, 10}};  // first pair just apart
  st.radius = {1.0, 1.0, 0.5};
  st.species = {0, 0, 1};
  System sys(cfg, st);
  const ContactSummary c = summarize_contacts(sys);
  EXPECT_EQ(c.contacts, 0u);
  EXPECT_EQ(c.particles_with_contacts, 0u);
  EXPECT_EQ(c.unbalanced_force_ratio, 0.0);
  EXPECT_EQ(c.strain_energy, 0.0);
  EXPECT_EQ(c.max_overlap, 0.0);
  EXPECT_EQ(c.virial_pressure, 0.0);
  EXPECT_EQ(c.mechanical_coordination, 0.0);
  EXPECT_EQ(c.non_rattlers, 0u);
  ASSERT_EQ(c.contacts_per_pair.size(), 4u);
  for (std::size_t k : c.contacts_per_pair) EXPECT_EQ(k, 0u);
}

TEST(Observables, ThreeParticleHandValues) {
  // L-shape: B (species b, r 0.8) at the corner, A (species a, r 1) along +x with overlap u1,
  // C (species a, r 1) along +y with overlap u2; A and C are 2.49 apart (no contact).
  const auto cfg = make_config(two_species(), PeriodicBox({20.0, 21.0, 22.0}), 0.5, DampingKind::none, 0, 0.3);
  const double rb = 0.8, ra = 1.0, u1 = 0.03, u2 = 0.05;
  const double d1 = ra + rb - u1, d2 = ra + rb - u2;
  const Vec3 b{0.5, 0.5, 11.0};  // near a corner: A and C reach through no face, B's images do not matter
  ParticleState st;
  st.position = {b + Vec3{d1, 0, 0}, b, b + Vec3{0, d2, 0}};
  st.radius = {ra, rb, ra};
  st.species = {0, 1, 0};
  System sys(cfg, st);
  const ContactSummary c = summarize_contacts(sys);
  const double k = 3e5 * 1e5 / 4e5;
  const double f1 = k * u1, f2 = k * u2;
  EXPECT_EQ(c.contacts, 2u);
  EXPECT_EQ(c.contacts_per_pair[0 * 2 + 0], 0u);
  EXPECT_EQ(c.contacts_per_pair[0 * 2 + 1], 2u);
  EXPECT_EQ(c.contacts_per_pair[1 * 2 + 1], 0u);
  EXPECT_EQ(c.particles_with_contacts, 3u);
  EXPECT_NEAR(c.strain_energy, 0.5 * k * (u1 * u1 + u2 * u2), 1e-12 * k * u2 * u2);
  EXPECT_NEAR(c.max_overlap, u2, 1e-14);
  // Net forces: |f1| on A, |f2| on C, |f1 x + f2 y| on B.
  const double mean_net = (f1 + f2 + std::hypot(f1, f2)) / 3;
  const double mean_contact = (f1 + f2) / 2;
  EXPECT_NEAR(c.unbalanced_force_ratio, mean_net / mean_contact, 1e-12);
  const double volume = 20.0 * 21.0 * 22.0;
  EXPECT_NEAR(c.virial_pressure, (f1 * d1 + f2 * d2) / (3 * volume), 1e-12 * f2 * d2 / volume);
  EXPECT_EQ(c.non_rattlers, 0u);  // every particle has fewer than 4 contacts
  EXPECT_EQ(c.mechanical_coordination, 0.0);
  EXPECT_EQ(c.stiffness_flags, 0u);
  // The observed state is x(n) of the next step: the engine's F(0) agrees with the hand forces.
  sys.advance(1);
  EXPECT_NEAR(sys.state().force[1].x, -f1, 1e-9 * f1);
  EXPECT_NEAR(sys.state().force[1].y, -f2, 1e-9 * f2);
}

TEST(Observables, BalancedLatticeHasZeroUnbalancedForceAndHandVirial) {
  // FCC, 2x2x2 cells of edge 2 (32 spheres), every sphere 12 contacts overlapping by U.
  const double a = 2.0, nn = a / std::sqrt(2.0), r = 0.52 * nn;
  const std::vector<Species> sp = {{"s", 1000.0, 1e4, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(2 * a), 0.1, DampingKind::none, 0, 0.3);
  System sys(cfg, test::fcc_lattice(2, a, r));
  const ContactSummary c = summarize_contacts(sys);
  const double k = 5e3, u = 2 * r - nn;
  EXPECT_EQ(c.contacts, 32u * 6);
  EXPECT_EQ(c.contacts_per_pair[0], 32u * 6);
  EXPECT_NEAR(c.strain_energy, 32 * 6 * 0.5 * k * u * u, 1e-9 * 32 * 6 * 0.5 * k * u * u);
  EXPECT_NEAR(c.max_overlap, u, 1e-12);
  EXPECT_LT(c.unbalanced_force_ratio, 1e-12);
  EXPECT_NEAR(c.virial_pressure, 32 * 6 * k * u * nn / (3 * 64.0), 1e-9 * 32 * 6 * k * u * nn / 192.0);
  EXPECT_EQ(c.non_rattlers, 32u);
  EXPECT_DOUBLE_EQ(c.mechanical_coordination, 12.0);
}

// Triangular bipyramid of radius-1 spheres: triangle edge 1.5, apexes 0.9 above and below. All
// ten distances lie in [1.249, 1.8] < 2: a complete contact graph K5, every sphere 4 contacts.
std::vector<Vec3> bipyramid(const Vec3& c) {
  const double rho = 1.5 / std::sqrt(3.0);
  std::vector<Vec3> p;
  for (int q = 0; q < 3; ++q) {
    const double t = 2 * std::numbers::pi * q / 3;
    p.push_back(c + Vec3{rho * std::cos(t), rho * std::sin(t), 0});
  }
  p.push_back(c + Vec3{0, 0, 0.9});
  p.push_back(c + Vec3{0, 0, -0.9});
  return p;
}

TEST(Observables, MechanicalCoordinationRemovesRattlersRecursively) {
  // Core K5 (0-4); P touches core 0 and 3 and two rattlers R1, R2 (4 contacts, so P survives the
  // first pass); R1, R2 touch only P; Z touches nothing. Peeling: R1, R2 (1 contact) go, P drops
  // to 2 and goes, core 0 and 3 drop back from 5 to 4. Backbone: the 5 core spheres, 4 each.
  const std::vector<Species> sp = {{"s", 1000.0, 1e4, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(20.0), 0.1, DampingKind::none, 0, 0.3);
  const Vec3 c{10, 10, 10};
  ParticleState st;
  st.position = bipyramid(c);
  const Vec3 p = c + Vec3{1.5 / std::sqrt(3.0) + 0.9, 0, 1.0};
  st.position.push_back(p);                          // P: 1.345 from core 0, 1.769 from core 3
  st.position.push_back(p + Vec3{1.8, 0, 0.2});      // R1: 1.811 from P, > 2.9 from the rest
  st.position.push_back(p + Vec3{0.2, 1.8, 0.3});    // R2: 1.836 from P, > 2.4 from the rest
  st.position.push_back({3, 3, 3});                  // Z
  st.radius.assign(st.position.size(), 1.0);
  st.species.assign(st.position.size(), 0);
  System sys(cfg, st);
  // The designed contact graph, checked by brute force first.
  const test::PairForces bf = test::brute_force(sys.state().position, sys.state().radius,
                                                sys.state().species, sys.box(), sys.pairs());
  ASSERT_EQ(bf.contacts, 14u);
  const ContactSummary s = summarize_contacts(sys);
  EXPECT_EQ(s.contacts, 14u);
  EXPECT_EQ(s.particles_with_contacts, 8u);
  EXPECT_EQ(s.non_rattlers, 5u);
  EXPECT_DOUBLE_EQ(s.mechanical_coordination, 4.0);

  // Without R2, P has 3 contacts from the start: same backbone.
  ParticleState st2 = st;
  st2.position[7] = {16, 16, 16};
  System sys2(cfg, st2);
  const ContactSummary s2 = summarize_contacts(sys2);
  EXPECT_EQ(s2.contacts, 13u);
  EXPECT_EQ(s2.non_rattlers, 5u);
  EXPECT_DOUBLE_EQ(s2.mechanical_coordination, 4.0);

  // Moving core 4 away leaves 4 spheres with 3 core contacts each (+1 for core 0 and 3 from P):
  // everything peels, nothing is left.
  ParticleState st3 = st;
  st3.position[4] = {16, 3, 16};
  System sys3(cfg, st3);
  const ContactSummary s3 = summarize_contacts(sys3);
  EXPECT_EQ(s3.non_rattlers, 0u);
  EXPECT_EQ(s3.mechanical_coordination, 0.0);
}

TEST(Observables, CoincidentCentresAreNoContactInRattlerRemovalEither) {
  // A tiny sphere (species b, r 0.01) exactly at the centre of core sphere 0. The engine treats a
  // pair at zero distance as no contact (no force, not counted), so the tiny sphere is a
  // rattler with 0 contacts; removing it must not take a contact away from core sphere 0.
  const std::vector<Species> sp = {{"s", 1000.0, 1e4, 0.0, 0.0}, {"t", 1000.0, 1e4, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox::cube(20.0), 0.1, DampingKind::none, 0, 0.3);
  ParticleState st;
  st.position = bipyramid({10, 10, 10});
  st.position.push_back(st.position[0]);
  st.radius = {1, 1, 1, 1, 1, 0.01};
  st.species = {0, 0, 0, 0, 0, 1};
  System sys(cfg, st);
  const ContactSummary s = summarize_contacts(sys);
  EXPECT_EQ(s.contacts, 10u);
  EXPECT_EQ(s.particles_with_contacts, 5u);
  EXPECT_EQ(s.non_rattlers, 5u);
  EXPECT_DOUBLE_EQ(s.mechanical_coordination, 4.0);
  sys.advance(1);
  EXPECT_EQ(norm(sys.state().force[5]), 0.0);
}

TEST(Observables, StiffnessFlagsAtTheLeapfrogBound) {
  // Two equal spheres in contact: dt^2 k (1/m + 1/sqrt(m m)) = dt^2 2k/m = safety^2 / 12 with the
  // engine's dt = safety sqrt(m/2 / (12 k)); flagged when safety > sqrt(48) = 6.93.
  const std::vector<Species> sp = {{"s", 1000.0, 1e4, 0.0, 0.0}};
  ParticleState st;
  st.position = {{5, 5, 5}, {6.9, 5, 5}};
  st.radius = {1, 1};
  st.species = {0, 0};
  for (double safety : {6.5, 7.5}) {
    const auto cfg = make_config(sp, PeriodicBox::cube(20.0), 0.1, DampingKind::none, 0, safety);
    System sys(cfg, st);
    EXPECT_EQ(summarize_contacts(sys).stiffness_flags, safety > std::sqrt(48.0) ? 2u : 0u) << safety;
  }
}

// Brute force: every image of every same-species pair, on positions wrapped independently.
std::vector<std::size_t> brute_counts(const std::vector<Vec3>& pos, const std::vector<std::uint8_t>& sp,
                                      const Vec3& l, std::uint8_t a, double distance) {
  std::vector<Vec3> w(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i)
    w[i] = {test::wrap_any(pos[i].x, l.x), test::wrap_any(pos[i].y, l.y), test::wrap_any(pos[i].z, l.z)};
  std::vector<std::size_t> count(pos.size(), 0);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    if (sp[i] != a) continue;
    for (std::size_t j = 0; j < pos.size(); ++j) {
      if (j == i || sp[j] != a) continue;
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy)
          for (int sz = -1; sz <= 1; ++sz) {
            const Vec3 d = w[i] - w[j] + Vec3{sx * l.x, sy * l.y, sz * l.z};
            if (dot(d, d) < distance * distance) ++count[i];
          }
    }
  }
  return count;
}

TEST(Observables, RelaxationMetricsFromTheSystemListMatchAFreshFullList) {
  // relaxation_metrics walks the system's own list when it is current: a half list for
  // frictionless scenes (each pair once, the reaction handed back), a full one for frictional
  // scenes. summarize_contacts always walks a full list. Both must see the same contacts.
  for (const double mu : {0.0, 0.5}) {
    const std::vector<Species> sp = {{"a", 1000.0, 3e5, mu > 0 ? 1e5 : 0.0, mu}, {"b", 2000.0, 1e5, mu > 0 ? 3e4 : 0.0, mu}};
    const auto cfg = make_config(sp, PeriodicBox::cube(9.0), 0.3, DampingKind::none, 0, 0.3);
    Random rng(4242);
    ParticleState st = test::random_scene(rng, cfg.box, {{0, 1.0, 40}, {1, 0.6, 60}}, 0.9, 0.0);
    System sys(cfg, st);
    sys.advance(1);
    ASSERT_TRUE(sys.neighbors_current());
    EXPECT_EQ(sys.neighbors().kind(), mu > 0 ? ListKind::full : ListKind::half);
    const RelaxationMetrics m = relaxation_metrics(sys);
    const ContactSummary c = summarize_contacts(sys);
    EXPECT_GT(m.contacts, 20u) << "mu " << mu;
    EXPECT_EQ(m.contacts, c.contacts) << "mu " << mu;
    EXPECT_EQ(m.max_overlap, c.max_overlap) << "mu " << mu;
    EXPECT_NEAR(m.strain_energy, c.strain_energy, 1e-12 * c.strain_energy) << "mu " << mu;
    EXPECT_NEAR(m.unbalanced_force_ratio, c.unbalanced_force_ratio, 1e-12) << "mu " << mu;
    EXPECT_GT(m.unbalanced_force_ratio, 0.0) << "mu " << mu;
  }
}

TEST(Observables, CoordinationNumberHandPairsAtThreshold) {
  // distance D = (1 + eps) 2 r_S with r_S = 1, eps = 0.1. Pairs at D (1 - 1e-9) count, at
  // D (1 + 1e-9) do not, in the interior and through a face, an edge and a corner; positions may
  // be given up to one box outside. A species-1 sphere close to species-0 ones never counts.
  const PeriodicBox box({10.0, 11.0, 12.0});
  const double D = 1.1 * 2.0, in = D * (1 - 1e-9), out = D * (1 + 1e-9);
  const Vec3 ex{1, 0, 0}, exy = Vec3{1, 1, 0} * (1 / std::sqrt(2.0));
  const Vec3 exyz = Vec3{1, 1, 1} * (1 / std::sqrt(3.0));
  std::vector<Vec3> pos;
  std::vector<std::uint8_t> sp;
  std::vector<std::size_t> expect;
  auto pair = [&](Vec3 p, Vec3 n, double dist, std::size_t count) {
    pos.push_back(p);
    pos.push_back(p + n * dist);
    sp.insert(sp.end(), {0, 0});
    expect.insert(expect.end(), {count, count});
  };
  pair({4.0, 5.0, 6.0}, ex, in, 1);              // interior, inside D
  pair({4.0, 8.5, 6.0}, ex, out, 0);             // interior, just outside
  pair({0.3, 2.0, 3.0}, -ex, in, 1);             // through the x = 0 face (partner given at x < 0)
  pair({0.3, 6.0, 3.0}, -ex, out, 0);
  pair({9.5, 10.6, 7.0}, exy, in, 1);            // through the (x = l, y = l) edge
  pair({5.0, 0.4, 0.4}, Vec3{0, -1, -1} * (1 / std::sqrt(2.0)), out, 0);  // the (y, z) edge
  pair({0.4, 0.4, 0.4}, -exyz, in, 1);           // through the corner (all 8 are one point)
  pair({7.0, 8.5, 11.8}, {0, 0, 1}, out, 0);     // through the z = l face
  pos.push_back({4.0 + 0.5, 5.5, 6.0});          // species 1 between the first pair
  sp.push_back(1);
  expect.push_back(0);
  pos.push_back({-5.0, 5.0, 6.0});                // = (5, 5, 6), given one box out in -x
  sp.push_back(1);
  expect.push_back(0);

  const auto brute = brute_counts(pos, sp, box.edges(), 0, D);
  ASSERT_EQ(brute, expect) << "hand configuration is not what it claims";
  EXPECT_EQ(neighbor_counts(pos, sp, box, 0, D), expect);
  EXPECT_DOUBLE_EQ(coordination_number(pos, sp, box, 0, D), 8.0 / 16.0);
  // Species 1: its two members are 0.71 apart once the second is wrapped.
  const auto c1 = neighbor_counts(pos, sp, box, 1, D);
  EXPECT_EQ(c1, brute_counts(pos, sp, box.edges(), 1, D));
  EXPECT_EQ(c1[pos.size() - 1], 1u);
  EXPECT_EQ(c1[pos.size() - 2], 1u);
  EXPECT_DOUBLE_EQ(coordination_number(pos, sp, box, 1, D), 1.0);
  EXPECT_THROW(neighbor_counts(pos, sp, box, 0, 5.0), EngineError);  // D must stay below l/2
}

TEST(Observables, CoordinationNumberMatchesBruteForceOver27Images) {
  const PeriodicBox box({9.0, 10.0, 12.5});
  Random rng(11);
  std::vector<Vec3> pos;
  std::vector<std::uint8_t> sp;
  for (int i = 0; i < 400; ++i) {
    Vec3 p{rng.uniform(0, 9.0), rng.uniform(0, 10.0), rng.uniform(0, 12.5)};
    if (i % 7 == 0) p.x -= 9.0;   // some given one box outside, both sides
    if (i % 11 == 0) p.z += 12.5;
    pos.push_back(p);
    sp.push_back(i % 3 == 0 ? 1 : 0);
  }
  for (double D : {0.8, 1.7, 2.9, 4.4}) {
    for (std::uint8_t a : {std::uint8_t{0}, std::uint8_t{1}}) {
      const auto brute = brute_counts(pos, sp, box.edges(), a, D);
      EXPECT_EQ(neighbor_counts(pos, sp, box, a, D), brute) << "D " << D << " species " << int(a);
      std::size_t total = 0, members = 0;
      for (std::size_t i = 0; i < pos.size(); ++i)
        if (sp[i] == a) {
          total += brute[i];
          ++members;
        }
      EXPECT_DOUBLE_EQ(coordination_number(pos, sp, box, a, D),
                       static_cast<double>(total) / static_cast<double>(members));
      EXPECT_GT(total, 0u);
    }
  }
}

}  // namespace
}  // namespace vem::dem
