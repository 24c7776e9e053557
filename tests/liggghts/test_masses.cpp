// Masses as LIGGGHTS 3.8.0 has them, printed by LIGGGHTS itself (write_dump of the mass column):
//   - `set type T diameter D` recomputes the mass from the per-atom density (its documentation says
//     the mass is kept; this build does not keep it);
//   - our per-stage reset (`set ... diameter`, then `set ... density m_T / (4/3 pi r_T^3)`) gives
//     exactly the engine's masses, for the floor, uniform_dt and physical inertia rules.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "deck.hpp"
#include "helpers.hpp"

using namespace vem::liggghts;
using vem::liggghts::test::crosscheck_scene;
using vem::liggghts::test::scratch;

namespace {

double sphere_mass(double rho, double r) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Two structural and two void particles far apart, at the given radii and physical densities.
vem::protocol::Snapshot four_particles(const vem::protocol::Scene& s, double r_v) {
  vem::protocol::Snapshot snap;
  snap.box = vem::dem::PeriodicBox::cube(s.box_edge());
  const double l = s.box_edge();
  snap.position = {{0.1 * l, 0.1 * l, 0.1 * l}, {0.6 * l, 0.1 * l, 0.1 * l}, {0.1 * l, 0.6 * l, 0.6 * l},
                   {0.6 * l, 0.6 * l, 0.6 * l}};
  snap.radius = {s.structural.radius, s.structural.radius, r_v, r_v};
  snap.species = {0, 0, 1, 1};
  snap.species_names = {"S", "V"};
  snap.species_density = {s.structural.material.density, s.voids.material.density};
  snap.comment = "mass test";
  return snap;
}

const char* kMassDump = " id type radius mass modify format \"%d %d %.17g %.17g\"\n";

std::vector<double> masses(const std::string& path) { return read_dump(path).values("mass"); }

}  // namespace

TEST(Masses, SetDiameterRecomputesMassFromDensity) {
  REQUIRE_LIGGGHTS();
  const auto s = crosscheck_scene();
  const std::string dir = scratch("masses_set_diameter");
  const double r_v0 = 0.005 * s.structural.radius, r_v1 = 0.4 * s.structural.radius;
  vem::protocol::write_lammps_data(dir + "/start.data", four_particles(s, r_v0));
  const auto cfg = engine_config(s);
  std::ofstream in(dir + "/in.masses");
  in << deck_header("start.data", vem::dem::PairTable(cfg.species), cfg.skin) << "run 0\n"
     << "write_dump all custom m0.dump" << kMassDump << "set type 2 diameter " << g17(2 * r_v1) << "\n"
     << "write_dump all custom m1.dump" << kMassDump << "set type 2 density 1000\n"
     << "write_dump all custom m2.dump" << kMassDump << "print \"VEM DECK COMPLETE\"\n";
  in.close();
  run_liggghts({dir, "in.masses", 1, "VEM DECK COMPLETE"});
  const auto m0 = masses(dir + "/m0.dump"), m1 = masses(dir + "/m1.dump"), m2 = masses(dir + "/m2.dump");
  ASSERT_EQ(m0.size(), 4u);
  const double ms = sphere_mass(3690, s.structural.radius);
  // read_data: m = rho 4/3 pi r^3 from the data file's density.
  EXPECT_NEAR(m0[0] / ms, 1.0, 1e-14);
  EXPECT_NEAR(m0[2] / sphere_mass(369, r_v0), 1.0, 1e-14);
  // set diameter: the mass follows the new radius at the old density (not kept).
  EXPECT_NEAR(m1[2] / sphere_mass(369, r_v1), 1.0, 1e-14)
      << "LIGGGHTS 3.8.0 no longer recomputes the mass on `set diameter`: the deck's density reset still "
         "gives the right masses, but docs/liggghts.md should say so";
  EXPECT_GT(m1[2] / m0[2], 1e5);
  EXPECT_NEAR(m1[0] / ms, 1.0, 1e-14);  // the other type is untouched
  // set density: m = rho_new 4/3 pi r^3 at the current radius.
  EXPECT_NEAR(m2[2] / sphere_mass(1000, r_v1), 1.0, 1e-14);
}

TEST(Masses, DensityResetGivesTheEnginesMasses) {
  REQUIRE_LIGGGHTS();
  using K = vem::dem::InertiaKind;
  const double r_s = crosscheck_scene().structural.radius;
  for (K rule : {K::floor, K::uniform_dt, K::physical}) {
    auto s = crosscheck_scene();
    s.inertia = rule;
    const Deck d = make_deck(s);
    const std::string dir = scratch("masses_rule_" + vem::dem::to_string(rule));
    vem::protocol::write_lammps_data(dir + "/start.data", four_particles(s, 0.005 * r_s));
    const auto cfg = engine_config(s);
    // Stages: growth step 1 (small S, tiny V), expansion cycles 1 (q 0.015) and 120 (q 1.205 > floor).
    const std::vector<Stage> stages = {d.growth.front(), d.expansion.front(), d.expansion[119]};
    std::ofstream in(dir + "/in.masses");
    in << deck_header("start.data", vem::dem::PairTable(cfg.species), cfg.skin) << "run 0\n";
    for (std::size_t k = 0; k < stages.size(); ++k) {
      const auto& st = stages[k];
      in << "set type 1 diameter " << g17(2 * st.radius[0]) << "\nset type 1 density " << g17(st.density[0])
         << "\nset type 2 diameter " << g17(2 * st.radius[1]) << "\nset type 2 density " << g17(st.density[1])
         << "\nwrite_dump all custom m" << k << ".dump" << kMassDump;
    }
    in << "print \"VEM DECK COMPLETE\"\n";
    in.close();
    run_liggghts({dir, "in.masses", 1, "VEM DECK COMPLETE"});
    for (std::size_t k = 0; k < stages.size(); ++k) {
      const auto& st = stages[k];
      // The engine's masses, from its own code, for particles at these radii.
      vem::dem::ParticleState ps;
      ps.resize(2, false);
      ps.radius = {st.radius[0], st.radius[1]};
      ps.species = {0, 1};
      vem::dem::assign_masses(ps, cfg.species, cfg.inertia);
      const auto m = masses(dir + "/m" + std::to_string(k) + ".dump");
      ASSERT_EQ(m.size(), 4u);
      for (int i = 0; i < 4; ++i) {
        const double engine = 1.0 / ps.inv_mass[i < 2 ? 0 : 1];
        EXPECT_NEAR(m[i] / engine, 1.0, 1e-14) << vem::dem::to_string(rule) << " stage " << k << " atom " << i;
      }
      // And by hand, independently of both codes.
      double mv = 0;
      const double ms = sphere_mass(3690, st.radius[0]);
      if (rule == K::floor) mv = sphere_mass(369, std::max(st.radius[1], r_s));
      if (rule == K::uniform_dt) mv = ms * 100 / 1000;
      if (rule == K::physical) mv = sphere_mass(369, st.radius[1]);
      EXPECT_NEAR(m[2] / mv, 1.0, 1e-14) << vem::dem::to_string(rule) << " stage " << k;
      if (rule != K::floor) {
        EXPECT_NEAR(m[0] / ms, 1.0, 1e-14);
      }
    }
  }
}
