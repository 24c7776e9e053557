// Guards: the minimum-image condition 2 r_max + skin < min(l)/2 is enforced at construction and on
// every radius change, before anything changes; the kinetic-energy bound stops a blow-up.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "dem/errors.hpp"
#include "dem/system.hpp"
#include "helpers.hpp"

namespace vem::dem {
namespace {

using test::make_config;

ParticleState two_particles(double r0, double r1) {
  ParticleState st;
  st.position = {{1, 1, 1}, {4, 4, 4}};
  st.radius = {r0, r1};
  st.species = {0, 1};
  return st;
}

std::vector<Species> two_species() {
  return {{"s", 1000.0, 1e5, 0.0, 0.0}, {"v", 1000.0, 1e5, 0.0, 0.0}};
}

// Runs f, expects MinimumImageViolation, and returns its message.
template <class F>
std::string violation_message(F&& f) {
  try {
    f();
  } catch (const MinimumImageViolation& e) {
    return e.what();
  } catch (...) {
    ADD_FAILURE() << "threw something other than MinimumImageViolation";
    return {};
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

void expect_names_quantity(const std::string& msg) {
  EXPECT_NE(msg.find("2 r_max + skin"), std::string::npos) << msg;
  EXPECT_NE(msg.find("half the smallest box edge"), std::string::npos) << msg;
}

TEST(Guard, ConstructionRefusesTooSmallBox) {
  // l = 8: l/2 = 4. 2 * 1.5 + 1 = 4 exactly is refused (the condition is strict).
  const auto cfg = make_config(two_species(), PeriodicBox::cube(8.0), 1.0, DampingKind::none, 0, 0.5);
  const std::string msg = violation_message([&] { System s(cfg, two_particles(1.5, 0.5)); });
  expect_names_quantity(msg);
  EXPECT_NE(msg.find("= 4 m"), std::string::npos) << msg;  // the value 2 r_max + skin
  // Just below the limit is accepted.
  EXPECT_NO_THROW({ System s(cfg, two_particles(1.49, 0.5)); });
  // The skin counts: r = 1.46 passes with skin 1 (3.92 < 4) and is refused with skin 1.1 (4.02).
  EXPECT_NO_THROW({ System s(cfg, two_particles(1.46, 0.5)); });
  auto cfg2 = cfg;
  cfg2.skin = 1.1;
  expect_names_quantity(violation_message([&] { System s(cfg2, two_particles(1.46, 0.5)); }));
  // A non-cubic box is limited by its smallest edge (8 here; 40 elsewhere).
  auto cfg3 = cfg;
  cfg3.box = PeriodicBox({40.0, 8.0, 40.0});
  expect_names_quantity(violation_message([&] { System s(cfg3, two_particles(1.5, 0.5)); }));
  cfg3.box = PeriodicBox({40.0, 40.0, 40.0});
  EXPECT_NO_THROW({ System s(cfg3, two_particles(1.5, 0.5)); });
}

TEST(Guard, SetSpeciesRadiusRefusesAndLeavesStateUnchanged) {
  const auto cfg = make_config(two_species(), PeriodicBox::cube(8.0), 1.0, DampingKind::none, 0, 0.5);
  System sys(cfg, two_particles(1.0, 0.5));
  sys.advance(3);
  const ParticleState before = sys.state();
  const double dt = sys.dt();
  const std::size_t builds = sys.neighbors().builds();
  // Species 1 (the smaller) grown to 1.5: r_max becomes 1.5, 2 * 1.5 + 1 = 4 is refused.
  expect_names_quantity(violation_message([&] { sys.set_species_radius(1, 1.5); }));
  EXPECT_EQ(sys.state().radius, before.radius);
  EXPECT_EQ(sys.state().inv_mass, before.inv_mass);
  EXPECT_EQ(sys.dt(), dt);
  // Growing species 0 beyond the limit is refused too.
  expect_names_quantity(violation_message([&] { sys.set_species_radius(0, 1.6); }));
  EXPECT_EQ(sys.state().radius, before.radius);
  EXPECT_EQ(sys.state().inv_mass, before.inv_mass);
  // No rebuild was forced by the refused calls: the next step reuses the list.
  sys.advance(1);
  EXPECT_EQ(sys.neighbors().builds(), builds);
  // An allowed change goes through and updates masses and dt.
  sys.set_species_radius(1, 1.2);
  EXPECT_EQ(sys.state().radius[1], 1.2);
  EXPECT_NEAR(1.0 / sys.state().inv_mass[1], test::sphere_mass(1000.0, 1.2), 1e-12 * 7238.0);
  // Other guards on the same call.
  EXPECT_THROW(sys.set_species_radius(2, 1.0), EngineError);
  EXPECT_THROW(sys.set_species_radius(1, 0.0), EngineError);
  EXPECT_THROW(sys.set_species_radius(1, -1.0), EngineError);
  EXPECT_EQ(sys.state().radius[1], 1.2);
}

// Two overlapping spheres released from rest reach KE = k U^2 / 2 (all strain energy, U the
// overlap, k the pair's stiffness); the bound is `fraction` of that.
struct Rebound {
  static constexpr double kOverlap = 0.1, kPairStiffness = 5e4;
  EngineConfig cfg;
  ParticleState st;
  explicit Rebound(double fraction)
      : cfg(make_config({{"s", 1000.0, 1e5, 0.0, 0.0}}, PeriodicBox::cube(10.0), 0.2, DampingKind::none, 0, 0.2)) {
    cfg.max_kinetic_energy = fraction * 0.5 * kPairStiffness * kOverlap * kOverlap;
    st.position = {{5, 5, 5}, {5 + 2 - kOverlap, 5, 5}};
    st.radius = {1, 1};
    st.species = {0, 0};
  }
};

TEST(Guard, KineticEnergyBoundStopsABlowUp) {
  // A bound of half the rebound's energy is passed during the rebound.
  const Rebound half(0.5);
  System sys(half.cfg, half.st);
  try {
    sys.advance(100000);
    ADD_FAILURE() << "no NumericalBlowUp";
  } catch (const NumericalBlowUp& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the bound"), std::string::npos) << e.what();
    // The clock stays with the state: the steps taken, the one that blew up included, count.
    EXPECT_GT(sys.step_count(), 0u);
    EXPECT_LT(sys.step_count(), 100000u);
    EXPECT_DOUBLE_EQ(sys.time(), static_cast<double>(sys.step_count()) * sys.dt());
  }
  // A bound above the total energy is never passed.
  const Rebound above(1.02);
  System ok(above.cfg, above.st);
  EXPECT_NO_THROW(ok.advance(2000));
  EXPECT_GT(ok.kinetic_energy(), 0.0);
}

// The energy is summed at every kEnergyEvery-th step of an advance() and at its last (stepper.hpp):
// one step at a time sees the bound passed at the very step, one long advance() at its next check,
// kEnergyEvery - 1 steps later at most. Either way the trajectory is the same, bit for bit.
TEST(Guard, TheBoundIsCheckedEveryKEnergyEveryStepsAndAtTheLast) {
  Rebound half(0.5);
  auto& cfg = half.cfg;
  const auto& st = half.st;
  System one_by_one(cfg, st);
  std::uint64_t passed = 0;  // the first step whose energy is above the bound
  try {
    for (int n = 0; n < 100000; ++n) one_by_one.advance(1);
  } catch (const NumericalBlowUp&) {
    passed = one_by_one.step_count();
  }
  ASSERT_GT(passed, 1u);
  ASSERT_NE(passed % kEnergyEvery, 0u) << "choose a bound passed between two checks";
  System at_once(cfg, st);
  EXPECT_THROW(at_once.advance(100000), NumericalBlowUp);
  EXPECT_EQ(at_once.step_count(), (passed / kEnergyEvery + 1) * kEnergyEvery);

  // No bound: the same steps whole or one at a time give the same state and the same last energy.
  cfg.max_kinetic_energy = std::numeric_limits<double>::infinity();
  System whole(cfg, st), steps(cfg, st);
  whole.advance(3 * kEnergyEvery + 5);
  for (std::uint64_t n = 0; n < 3 * kEnergyEvery + 5; ++n) steps.advance(1);
  EXPECT_EQ(whole.state().position[1].x, steps.state().position[1].x);
  EXPECT_EQ(whole.state().velocity[1].x, steps.state().velocity[1].x);
  EXPECT_EQ(whole.kinetic_energy(), steps.kinetic_energy());
  EXPECT_GT(whole.kinetic_energy(), 0.0);
}

}  // namespace
}  // namespace vem::dem
