// Contacts through the periodic boundary: one pair straddling each of the 6 faces, 12 edges and
// 8 corners of an orthorhombic box (three different edges, so an axis mix-up shows), with the
// force checked against k * overlap along the line of centres.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/observables.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

struct Straddle {
  Vec3 a, b, n;     // positions as given (b outside the box), unit vector from a to b
  double overlap;
};

// Particle a sits `inset` inside the boundary along every non-zero component of e; b is placed at
// a + n (2r - overlap), outside the box, and wrapped by the System.
Straddle straddle(const Vec3& l, int ex, int ey, int ez, double r, double overlap, double inset) {
  const int e[3] = {ex, ey, ez};
  const double edge[3] = {l.x, l.y, l.z};
  double a[3];
  for (int d = 0; d < 3; ++d)
    a[d] = e[d] == 0 ? 0.37 * edge[d] : (e[d] > 0 ? edge[d] - inset : inset);
  Vec3 n{double(ex), double(ey), double(ez)};
  n = n * (1.0 / norm(n));
  const Vec3 pa{a[0], a[1], a[2]};
  return {pa, pa + n * (2 * r - overlap), n, overlap};
}

TEST(Periodic, ContactAcrossEveryFaceEdgeAndCorner) {
  const Vec3 l{10.0, 11.0, 12.5};
  const double r = 1.0, kp = 4e5, k = kp / 2;
  const std::vector<Species> sp = {{"s", 1000.0, kp, 0.0, 0.0}};
  const auto cfg = make_config(sp, PeriodicBox(l), 0.3, DampingKind::none, 0.0, 0.2);
  int cases = 0, faces = 0, edges = 0, corners = 0;
  for (int ex = -1; ex <= 1; ++ex)
    for (int ey = -1; ey <= 1; ++ey)
      for (int ez = -1; ez <= 1; ++ez) {
        const int nonzero = (ex != 0) + (ey != 0) + (ez != 0);
        if (nonzero == 0) continue;
        const double overlap = 0.01 + 0.002 * cases;
        // Alternate the inset, including a particle exactly on the boundary plane (x = 0 wraps
        // to itself, x = l - 0 is not representable inside, so use inset 0 only on the low side).
        const double inset = (cases % 3 == 0) ? 0.25 : (cases % 3 == 1 ? 0.6 : 0.0);
        Straddle s = straddle(l, ex, ey, ez, r, overlap, inset);
        if (inset == 0.0) {
          // On the high side an inset of 0 would put a at l: mirror to a tiny positive inset.
          if (ex > 0) s.a.x = l.x - 1e-12;
          if (ey > 0) s.a.y = l.y - 1e-12;
          if (ez > 0) s.a.z = l.z - 1e-12;
          s.b = s.a + s.n * (2 * r - overlap);
        }
        ++cases;
        faces += nonzero == 1;
        edges += nonzero == 2;
        corners += nonzero == 3;
        ParticleState st;
        st.position = {s.a, s.b};
        st.radius = {r, r};
        st.species = {0, 0};
        System sys(cfg, st);
        // b really lies across the boundary: its wrapped position differs from the given one
        // along every non-zero component of e.
        const Vec3 bw = sys.state().position[1];
        const double given[3] = {s.b.x, s.b.y, s.b.z}, wrapped[3] = {bw.x, bw.y, bw.z};
        const int e[3] = {ex, ey, ez};
        for (int d = 0; d < 3; ++d) {
          if (e[d] != 0) {
            EXPECT_NE(given[d], wrapped[d]) << "pair does not straddle";
          }
          EXPECT_GE(wrapped[d], 0.0);
        }
        EXPECT_LT(bw.x, l.x);
        EXPECT_LT(bw.y, l.y);
        EXPECT_LT(bw.z, l.z);

        sys.advance(1);
        const auto& f = sys.state().force;
        const double fn = k * overlap;
        // Position round-off after wrapping (|x| <= 12.5) perturbs the overlap by ~1e-15 m.
        const double tol = k * 1e-13;
        const std::string where = "e = (" + std::to_string(ex) + "," + std::to_string(ey) + "," +
                                  std::to_string(ez) + ")";
        EXPECT_LT(norm(f[0] + s.n * fn), tol) << where;  // a pushed back, along -n
        EXPECT_LT(norm(f[1] - s.n * fn), tol) << where;
        ASSERT_EQ(sys.neighbors().row_size(0), 1u) << where;

        // Observables see the same single contact.
        System fresh(cfg, st);
        const ContactSummary c = summarize_contacts(fresh);
        EXPECT_EQ(c.contacts, 1u) << where;
        EXPECT_NEAR(c.max_overlap, overlap, 1e-13) << where;
        EXPECT_NEAR(c.strain_energy, 0.5 * k * overlap * overlap, 1e-12 * k * overlap) << where;
      }
  EXPECT_EQ(faces, 6);
  EXPECT_EQ(edges, 12);
  EXPECT_EQ(corners, 8);
}

TEST(Periodic, MinimumImageIsOddAndShortest) {
  const PeriodicBox box({10.0, 11.0, 12.5});
  Random rng(7);
  for (int t = 0; t < 10000; ++t) {
    const Vec3 a{rng.uniform(0, 10), rng.uniform(0, 11), rng.uniform(0, 12.5)};
    const Vec3 b{rng.uniform(0, 10), rng.uniform(0, 11), rng.uniform(0, 12.5)};
    const Vec3 d = box.min_image(a - b), e = box.min_image(b - a);
    EXPECT_EQ(d.x, -e.x);
    EXPECT_EQ(d.y, -e.y);
    EXPECT_EQ(d.z, -e.z);
    EXPECT_LE(std::fabs(d.x), 5.0);
    EXPECT_LE(std::fabs(d.y), 5.5);
    EXPECT_LE(std::fabs(d.z), 6.25);
    const Vec3 ref = test::nearest_image(a - b, box.edges());
    EXPECT_NEAR(norm(d), norm(ref), 1e-12);
  }
  // wrap: one edge either side, and a tiny negative value that would round up to l.
  EXPECT_EQ(box.wrap({-1e-18, 10.5, 12.5}).x, 0.0);
  EXPECT_DOUBLE_EQ(box.wrap({-1e-18, 10.5, 12.5}).y, 10.5);
  EXPECT_EQ(box.wrap({-1e-18, 10.5, 12.5}).z, 0.0);
  EXPECT_DOUBLE_EQ(box.wrap({13.0, -3.0, 0.0}).x, 3.0);
  EXPECT_DOUBLE_EQ(box.wrap({13.0, -3.0, 0.0}).y, 8.0);
}

}  // namespace
}  // namespace vem::dem
