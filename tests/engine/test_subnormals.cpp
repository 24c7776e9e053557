// Subnormals are flushed to zero while the engine steps (dem/subnormals.hpp), on every thread
// that steps, and the caller's floating-point mode is left as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/parallel.hpp"
#include "dem/subnormals.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

#if defined(__SSE2__)
constexpr bool kFlushes = true;
#else
constexpr bool kFlushes = false;
#endif

// Number of threads of a team of `threads` whose mode flushes subnormals.
int flushing_threads(int threads) {
  int count = 0;
#ifdef _OPENMP
#pragma omp parallel num_threads(threads) reduction(+ : count)
  count += FlushSubnormals::active_here() ? 1 : 0;
#else
  (void)threads;
  count = FlushSubnormals::active_here() ? 1 : 0;
#endif
  return count;
}

TEST(Subnormals, ScopeSetsEveryThreadOfTheTeamAndRestoresThem) {
  if (!kFlushes) GTEST_SKIP() << "no SSE control register on this target";
#ifdef _OPENMP
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  const int team = 2;
#else
  const int team = 1;
#endif
  ASSERT_EQ(flushing_threads(team), 0) << "the test process starts with subnormals on";
  {
    const FlushSubnormals flush(true);
    EXPECT_TRUE(FlushSubnormals::active_here());
    EXPECT_EQ(flushing_threads(team), team);
    volatile double tiny = DBL_MIN;
    EXPECT_EQ(tiny / 4.0, 0.0);  // flushed: the exact quotient is subnormal
  }
  EXPECT_FALSE(FlushSubnormals::active_here());
  EXPECT_EQ(flushing_threads(team), 0);
  volatile double tiny = DBL_MIN;
  EXPECT_EQ(tiny / 4.0, DBL_MIN / 4.0);
  EXPECT_GT(tiny / 4.0, 0.0);
  {
    const FlushSubnormals flush(false);  // caller only: the small scenes' serial kernels
    EXPECT_TRUE(FlushSubnormals::active_here());
  }
  EXPECT_FALSE(FlushSubnormals::active_here());
#ifdef _OPENMP
  omp_set_num_threads(saved);
#endif
}

// 5324 free spheres (no contact) under viscous damping: each velocity component falls by the
// factor 1 - rate dt = 0.7 per step from 1e-3 m/s, and would pass through the subnormal range
// (about 100 steps from 2.2e-308 to 4.9e-324) after about 1970 steps. Sampled every 5 steps
// for 2500, no component is ever subnormal, on one thread or two, and the two runs agree to the
// last bit. (Flushed, a component stops just above 2.2e-308 instead: its decrement dt rate v
// underflows to zero.)
struct Decay {
  ParticleState state;
  bool saw_subnormal = false;
  double largest = 0.0;  // m/s, largest velocity component at the end
};

Decay decay(int threads) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
  // Start the team now: a thread started inside the engine's scope would copy the caller's
  // flushing mode and hide a scope that sets the caller only.
  EXPECT_EQ(flushing_threads(threads), 0);
  const std::vector<Species> sp = {{"a", 1000.0, 1e5, 0.0, 0.0}};
  auto cfg = test::make_config(sp, PeriodicBox::cube(22.0), 0.1, DampingKind::none, 0, 0.3);
  ParticleState st = test::fcc_lattice(11, 2.0, 0.3);  // nearest neighbours 1.41 apart: no contact
  Random rng(99);
  for (std::size_t i = 0; i < st.size(); ++i)
    st.velocity.push_back({rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)});
  const double dt = System(cfg, st).dt();
  cfg.damping.kind = DampingKind::viscous;
  cfg.damping.t0 = 1.0;
  cfg.damping.coefficient = 0.3 * cfg.damping.t0 / (2 * dt);  // rate dt = 0.3
  System sys(cfg, st);
  Decay out;
  auto subnormal = [](double v) { return v != 0.0 && std::fabs(v) < DBL_MIN; };
  for (int chunk = 0; chunk < 500; ++chunk) {
    sys.advance(5);
    for (const Vec3& v : sys.state().velocity)
      out.saw_subnormal |= subnormal(v.x) | subnormal(v.y) | subnormal(v.z);
  }
  for (const Vec3& v : sys.state().velocity)
    out.largest = std::max({out.largest, std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  out.state = sys.state();
  return out;
}

TEST(Subnormals, ViscousDecayOfFreeSpheresNeverLeavesASubnormalOnOneOrTwoThreads) {
  if (!kFlushes) GTEST_SKIP() << "no SSE control register on this target";
#ifdef _OPENMP
  const int saved = omp_get_max_threads();
#endif
  const Decay one = decay(1);
  const Decay two = decay(2);
#ifdef _OPENMP
  omp_set_num_threads(saved);
#endif
  ASSERT_GT(one.state.size(), static_cast<std::size_t>(kParallelMin));  // the threaded path
  EXPECT_LT(one.largest, 1e-300);  // the decay went down to the subnormal range
  EXPECT_LT(two.largest, 1e-300);
  EXPECT_FALSE(one.saw_subnormal);
  EXPECT_FALSE(two.saw_subnormal);
  EXPECT_EQ(std::memcmp(one.state.position.data(), two.state.position.data(),
                        one.state.size() * sizeof(Vec3)), 0);
  EXPECT_FALSE(FlushSubnormals::active_here());  // the caller's mode is back
}

}  // namespace
}  // namespace vem::dem
