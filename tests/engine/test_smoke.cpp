#include <gtest/gtest.h>

#include "dem/system.hpp"
#include "dem/observables.hpp"

using namespace vem::dem;

TEST(Smoke, TwoSpheresRepel) {
  EngineConfig cfg;
  cfg.species = {{"s", 1000.0, 1.0, 0.0, 0.0}};
  cfg.box = PeriodicBox::cube(10.0);
  cfg.skin = 0.1;
  cfg.damping.kind = DampingKind::none;
  ParticleState st;
  st.position = {{4.05, 5, 5}, {5.95, 5, 5}};
  st.radius = {1.0, 1.0};
  st.species = {0, 0};
  System sys(cfg, st);
  sys.advance(1);
  EXPECT_LT(sys.state().velocity[0].x, 0.0);
  EXPECT_GT(sys.state().velocity[1].x, 0.0);
}
