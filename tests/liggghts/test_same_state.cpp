// The deterministic level: from one identical state (the same data file read by both codes),
// per-particle forces agree to 1e-10 relative and 50-step trajectories to 1e-8 r_S, for SS, SV and
// VV contacts separately and together, and for no damping, viscous damping and the local-damping
// emulation. And the check has teeth: a wrong stiffness (particle instead of series, types swapped),
// a wrong mass (a type's density) or a wrong damping coefficient in the LIGGGHTS deck is caught.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <unistd.h>

#include "crosscheck.hpp"
#include "deterministic.hpp"
#include "helpers.hpp"

using namespace vem::liggghts;
using vem::dem::DampingKind;
using vem::liggghts::test::crosscheck_scene;
using vem::liggghts::test::scratch;
using vem::liggghts::test::read_file;

namespace {

// A compressed VEM packing (the end of a short engine run, q 1.505): many contacts of every pair.
const std::vector<SameStateCase>& cases() {
  static const std::vector<SameStateCase> c = [] {
    const auto s = crosscheck_scene();
    const std::string dir = scratch("same_state_packing");
    run_engine(s, dir);
    const auto packing = vem::protocol::read_lammps_data(dir + "/snapshots/final.data");
    return same_state_cases(packing, 1e-3 * s.structural.radius / s.t0(), 12345);
  }();
  return c;
}

vem::dem::DampingSpec damping(DampingKind k) {
  const auto s = crosscheck_scene();
  return {k, k == DampingKind::local ? 0.7 : 0.5, s.t0(), {}};
}

void expect_agreement(DampingKind kind) {
  const auto s = crosscheck_scene();
  for (const auto& c : cases()) {
    const auto r = compare_same_state(s, c, damping(kind), 50,
                                      scratch("same_state_" + c.name + "_" + vem::dem::to_string(kind)));
    const std::string what = c.name + " / " + vem::dem::to_string(kind);
    // The case has the contacts it is named after, and only those.
    if (c.name == "SS") {
      EXPECT_TRUE(r.contacts[0] > 100 && r.contacts[1] == 0 && r.contacts[2] == 0) << what;
    }
    if (c.name == "SV") {
      EXPECT_TRUE(r.contacts[0] == 0 && r.contacts[1] > 50 && r.contacts[2] == 0) << what;
    }
    if (c.name == "VV") {
      EXPECT_TRUE(r.contacts[0] == 0 && r.contacts[1] == 0 && r.contacts[2] > 100) << what;
    }
    if (c.name == "all") {
      EXPECT_TRUE(r.contacts[0] > 0 && r.contacts[1] > 0 && r.contacts[2] > 0) << what;
    }
    EXPECT_LE(r.force_rel, kForceTolerance) << what;
    EXPECT_LE(r.force_rel_net, kForceTolerance) << what;
    EXPECT_LE(r.trajectory_rel, kTrajectoryTolerance) << what;
    EXPECT_GT(r.max_displacement, 0.01) << what << ": the particles hardly moved, the trajectory test says little";
    std::printf("  %-4s %-8s N %3zu contacts %4zu/%4zu/%4zu  force %.2e  net %.2e  trajectory %.2e  moved %.2f r_S\n",
                c.name.c_str(), vem::dem::to_string(kind).c_str(), r.particles, r.contacts[0], r.contacts[1],
                r.contacts[2], r.force_rel, r.force_rel_net, r.trajectory_rel, r.max_displacement);
  }
}

// Replaces the first match of `pattern` in the deck folder's file.
void edit(const std::string& path, const std::string& pattern, const std::string& replacement) {
  std::string text = read_file(path);
  const std::string edited = std::regex_replace(text, std::regex(pattern), replacement,
                                                std::regex_constants::format_first_only);
  ASSERT_NE(edited, text) << "tamper pattern not found in " << path << ": " << pattern;
  std::ofstream(path) << edited;
}

}  // namespace

TEST(SameState, NoDampingForcesAndTrajectoriesAgree) {
  REQUIRE_LIGGGHTS();
  expect_agreement(DampingKind::none);
}

TEST(SameState, ViscousForcesAndTrajectoriesAgree) {
  REQUIRE_LIGGGHTS();
  expect_agreement(DampingKind::viscous);
}

TEST(SameState, LocalDampingEmulationAgrees) {
  REQUIRE_LIGGGHTS();
  expect_agreement(DampingKind::local);
}

// `vem bench` times LIGGGHTS with `newton on` (each ghost pair once, its reaction sent back): the
// same forces and trajectories as the engine's, to round-off, on 1 and 2 ranks, as `newton off`.
TEST(SameState, NewtonOnGivesTheSameForcesAndTrajectories) {
  REQUIRE_LIGGGHTS();
  const auto s = crosscheck_scene();
  const auto& all = cases().back();
  ASSERT_EQ(all.name, "all");
  for (int ranks : {1, 2}) {
    if (ranks > 1 && find_mpirun().empty()) continue;
    std::string deck;
    const auto r = compare_same_state(s, all, damping(DampingKind::viscous), 50,
                                      scratch("same_state_newton_on_" + std::to_string(ranks)), ranks,
                                      [&](const std::string& d) {
                                        edit(d + "/in.same_state", "newton          off", "newton          on");
                                        deck = read_file(d + "/in.same_state");
                                      });
    EXPECT_NE(deck.find("newton          on\n"), std::string::npos);
    EXPECT_LE(r.force_rel, kForceTolerance) << ranks << " rank(s)";
    EXPECT_LE(r.force_rel_net, kForceTolerance) << ranks << " rank(s)";
    EXPECT_LE(r.trajectory_rel, kTrajectoryTolerance) << ranks << " rank(s)";
    EXPECT_GT(r.max_displacement, 0.01);
    std::printf("  newton on, %d rank(s): force %.2e  net %.2e  trajectory %.2e\n", ranks, r.force_rel, r.force_rel_net,
                r.trajectory_rel);
  }
}

// The same comparison with a deliberately wrong LIGGGHTS deck or data file must fail loudly.
TEST(SameState, WrongMappingsAreCaught) {
  REQUIRE_LIGGGHTS();
  const auto s = crosscheck_scene();
  const auto& all = cases().back();
  ASSERT_EQ(all.name, "all");
  struct Tamper {
    std::string name;
    DampingKind kind;
    std::function<void(const std::string&)> apply;
  };
  const std::vector<Tamper> tampers = {
      // Particle stiffnesses instead of the series combination.
      {"particle stiffness", DampingKind::none,
       [](const std::string& d) {
         edit(d + "/in.same_state", "kn peratomtypepair 2 [^\n]*", "kn peratomtypepair 2 1000 100 100 100");
       }},
      // The per-type-pair table with the types swapped (structural <-> void).
      {"types swapped", DampingKind::none,
       [](const std::string& d) {
         edit(d + "/in.same_state", "kn peratomtypepair 2 ([^ ]+) ([^ ]+) ([^ ]+) ([^ \n]+)",
              "kn peratomtypepair 2 $4 $2 $3 $1");
       }},
      // The structural density given to the voids as well (a per-type mapping error: voids 10x heavy).
      {"void density", DampingKind::none,
       [](const std::string& d) {
         std::string text = read_file(d + "/state.data");
         const std::string edited = std::regex_replace(text, std::regex("\n(\\d+) 2 ([^ ]+) [^ ]+ "), "\n$1 2 $2 3690 ");
         ASSERT_NE(edited, text);
         std::ofstream(d + "/state.data") << edited;
       }},
      // Viscous damping rate zeta / t0 instead of 2 zeta / t0 (gamma factor 0.5 on every type).
      {"viscous gamma halved", DampingKind::viscous,
       [](const std::string& d) { edit(d + "/in.same_state", "viscous 1\\.0 scale", "viscous 0.5 scale"); }},
      // Local damping with d 0.5 instead of 0.7.
      {"local coefficient", DampingKind::local,
       [](const std::string& d) {
         std::string text = read_file(d + "/in.same_state");
         std::ofstream(d + "/in.same_state") << std::regex_replace(text, std::regex("-0\\.69999999999999996\\*"), "-0.5*");
       }},
  };
  for (const auto& t : tampers) {
    const auto r = compare_same_state(s, all, damping(t.kind), 50,
                                      scratch("same_state_tamper_" + std::to_string(&t - &tampers[0])), 1, t.apply);
    EXPECT_TRUE(r.force_rel > 1e-3 || r.trajectory_rel > 1e-3)
        << t.name << ": not caught (force " << r.force_rel << ", trajectory " << r.trajectory_rel << ")";
    std::printf("  %-22s force %.2e  trajectory %.2e\n", t.name.c_str(), r.force_rel, r.trajectory_rel);
  }
}

// The engine's half-step start velocity solves u + dt A(F, u) = v0 + dt/2 A(F, v0) per component.
TEST(SameState, LeapfrogStartVelocitySolvesTheHalfKick) {
  const double dt = 1e-10, im = 1e15;
  const std::vector<vem::dem::Vec3> v0 = {{0.3, -0.2, 0.0}, {0.0, 0.0, 0.0}}, f = {{-4e-6, 1e-6, 2e-6}, {1e-6, -3e-6, 0}};
  const std::vector<double> ims = {im, im};
  for (DampingKind k : {DampingKind::none, DampingKind::viscous, DampingKind::local}) {
    const vem::dem::DampingSpec d{k, k == DampingKind::local ? 0.7 : 0.5, 4.9e-10, {}};
    const auto u = leapfrog_start_velocity(v0, f, ims, dt, d);
    auto accel = [&](double fc, double v) {
      const double sgn = v > 0 ? 1 : (v < 0 ? -1 : 0);
      if (k == DampingKind::local) return (fc - 0.7 * std::abs(fc) * sgn) * im;
      if (k == DampingKind::viscous) return fc * im - 2 * 0.5 / 4.9e-10 * v;
      return fc * im;
    };
    for (std::size_t i = 0; i < 2; ++i) {
      const double uv[3] = {u[i].x, u[i].y, u[i].z}, vv[3] = {v0[i].x, v0[i].y, v0[i].z}, fv[3] = {f[i].x, f[i].y, f[i].z};
      for (int c = 0; c < 3; ++c) {
        const double target = vv[c] + 0.5 * dt * accel(fv[c], vv[c]);
        EXPECT_NEAR(uv[c] + dt * accel(fv[c], uv[c]), target, 1e-14 * (std::abs(target) + 1e-3))
            << vem::dem::to_string(k) << " particle " << i << " component " << c;
      }
    }
  }
}
