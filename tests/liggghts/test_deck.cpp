// The scene -> LIGGGHTS translation, checked on its text and its numbers (no LIGGGHTS needed):
// the deck carries the mapping (units, atom style, box, contact model with series stiffnesses,
// zero friction and damping coefficients, lost-atom check, skin, full-precision dumps, the stage
// loop that resets diameter and density), the schedule follows the engine's rules (masses, time
// step, step counts, viscous gamma), the start is the engine's placement, and what cannot be
// translated is refused with a message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "binary_io.hpp"
#include "deck.hpp"
#include "helpers.hpp"
#include "protocol.hpp"

using namespace vem::liggghts;
using vem::liggghts::test::crosscheck_scene;
using vem::liggghts::test::scratch;
using vem::liggghts::test::read_file;

namespace {

// Every test binary run cleans up its scratch folders when all tests passed.
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new vem::liggghts::test::ScratchCleanup);

double sphere_mass(double rho, double r) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

bool contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> v;
  std::string l;
  while (std::getline(in, l)) v.push_back(l);
  return v;
}

}  // namespace

TEST(Deck, CarriesTheMapping) {
  const auto scene = crosscheck_scene();
  const Deck d = make_deck(scene);
  const std::string in = deck_input(d);
  for (const char* line : {"units           si\n", "atom_style      granular\n", "boundary        p p p\n",
                           "communicate     single vel yes\n", "read_data       start.data\n",
                           "neigh_modify    delay 0 every 1 check yes\n",
                           "pair_style      gran model hooke/stiffness tangential no_history\n",
                           "fix             integrate all nve/sphere\n", "thermo_modify   lost error norm no\n",
                           "group           structural type 1\n",
                           "fix prop_gamman all property/global gamman peratomtypepair 2 0 0 0 0\n",
                           "fix prop_gammat all property/global gammat peratomtypepair 2 0 0 0 0\n",
                           "fix prop_coefficientFriction all property/global coefficientFriction peratomtypepair 2 0 0 0 0\n",
                           "print           \"VEM DECK COMPLETE\"\n"})
    EXPECT_TRUE(contains(in, line)) << "missing: " << line << "\n" << in;
  // The skin is always set (the si default, 0.001 m, is larger than the box).
  EXPECT_TRUE(contains(in, "neighbor        " + g17(0.1 * scene.structural.radius) + " bin\n"));
  // Series stiffnesses k_a k_b / (k_a + k_b): SS 500, SV 1e5/1100, VV 50 N/m; shear likewise.
  const double k_sv = 1e3 * 1e2 / (1e3 + 1e2);
  EXPECT_TRUE(contains(in, "fix prop_kn all property/global kn peratomtypepair 2 500 " + g17(k_sv) + " " + g17(k_sv) +
                               " 50\n"))
      << in;
  EXPECT_TRUE(contains(in, "fix prop_kt all property/global kt peratomtypepair 2 0.0050000000000000001 " +
                               g17(0.5 * 1e-2) + " " + g17(0.5 * 1e-2) + " 0.0050000000000000001\n"))
      << in;
  // The stage loops: diameter then density of both types, the time step, fix viscous, run.
  for (const char* p : {"g", "e"}) {
    const std::string P(p);
    const std::string block = "label           " + P + "loop\nset             type 1 diameter ${" + P +
                              "dS}\nset             type 1 density ${" + P + "rhoS}\nset             type 2 diameter ${" +
                              P + "dV}\nset             type 2 density ${" + P + "rhoV}\ntimestep        ${" + P +
                              "dt}\nfix             viscous all viscous 1.0 scale 1 ${" + P + "gS} scale 2 ${" + P +
                              "gV}\nrun             ${" + P + "n} post no\n";
    EXPECT_TRUE(contains(in, block)) << "missing the " << P << " loop block:\n" << block << "\nin:\n" << in;
    EXPECT_TRUE(contains(in, "variable        " + P + "dV file schedule/" + P + "dV.txt\n"));
    EXPECT_TRUE(contains(in, "jump            SELF " + P + "loop\n"));
  }
  // One full-precision dump of the structural positions per row.
  EXPECT_TRUE(contains(in, "write_dump      structural custom rows/row_0.dump id x y z modify format \"%d %.17g %.17g %.17g\"\n"));
  EXPECT_TRUE(contains(in, "write_dump      structural custom rows/row_${estage}.dump id x y z modify format \"%d %.17g %.17g %.17g\"\n"));
  EXPECT_FALSE(contains(in, "addforce"));  // viscous scene: no local-damping emulation
  EXPECT_FALSE(contains(in, "create_atoms"));
  EXPECT_FALSE(contains(in, "check/timestep"));
}

TEST(Deck, LocalDampingIsEmulatedWithAddforce) {
  const Deck d = make_deck(with_damping(crosscheck_scene(), vem::dem::DampingKind::local, 0.7));
  const std::string in = deck_input(d);
  for (const char* c : {"x", "y", "z"}) {
    const std::string C(c);
    EXPECT_TRUE(contains(in, "variable        local_" + C + " atom -0.69999999999999996*abs(f" + C + ")*(v" + C +
                                 "/(abs(v" + C + ")+1e-30))\n"))
        << in;
  }
  EXPECT_TRUE(contains(in, "fix             local_damping all addforce v_local_x v_local_y v_local_z\n"));
  EXPECT_FALSE(contains(in, "viscous all viscous"));
}

TEST(Deck, ScheduleFollowsTheEngine) {
  const auto s = crosscheck_scene();
  const Deck d = make_deck(s);
  const double r_s = s.structural.radius, t0 = s.t0();
  const double m_s = sphere_mass(3690, r_s);
  ASSERT_EQ(d.growth.size(), 10u);
  ASSERT_EQ(d.expansion.size(), 150u);  // q 0.015 .. 1.505: the engine stops once q >= q_max
  // Every pair has the same time scale with the paper's stiffnesses and the floor rule:
  // dt = sqrt(m_eff / (12 k)) = sqrt((m_S / 2) / (12 * 500)).
  const double dt = std::sqrt(m_s / 2 / (12 * 500.0));
  for (const auto* stages : {&d.growth, &d.expansion})
    for (const auto& st : *stages) {
      // Floor rule: S never lighter than at r_S, V never lighter than rho_V at r_S.
      const double m_v = sphere_mass(369, std::max(st.radius[1], r_s));
      EXPECT_NEAR(st.mass[0] / m_s, 1.0, 1e-14);
      EXPECT_NEAR(st.mass[1] / m_v, 1.0, 1e-14);
      for (int a = 0; a < 2; ++a) {
        // The density LIGGGHTS gets reproduces the engine's mass at the stage's radius.
        EXPECT_NEAR(sphere_mass(st.density[a], st.radius[a]) / st.mass[a], 1.0, 1e-14);
        EXPECT_NEAR(st.gamma[a] / (2 * 0.5 / t0 * st.mass[a]), 1.0, 1e-14);
      }
      EXPECT_NEAR(st.dt / dt, 1.0, 1e-14);
      const double length = st.growth ? 100.0 : 30.0;
      EXPECT_EQ(st.steps, static_cast<std::uint64_t>(std::ceil(length * t0 / st.dt - 1e-9)));
    }
  for (int k = 1; k <= 10; ++k) EXPECT_DOUBLE_EQ(d.growth[k - 1].radius[0], r_s / 11 * (k + 1));
  for (int c = 1; c <= 150; ++c) EXPECT_DOUBLE_EQ(d.expansion[c - 1].radius[1], (0.005 + c * 0.01) * r_s);
}

TEST(Deck, UniformDtAndPhysicalMasses) {
  auto s = crosscheck_scene();
  s.inertia = vem::dem::InertiaKind::uniform_dt;
  const Deck u = make_deck(s);
  const double m_s = sphere_mass(3690, s.structural.radius);
  EXPECT_NEAR(u.expansion.front().mass[1] / (m_s * 100 / 1000), 1.0, 1e-14);  // m_V = m_S k_nV / k_nS
  s.inertia = vem::dem::InertiaKind::physical;
  const Deck p = make_deck(s);
  const double r_v = 0.015 * s.structural.radius;
  EXPECT_NEAR(p.expansion.front().mass[1] / sphere_mass(369, r_v), 1.0, 1e-14);
  EXPECT_NEAR(p.expansion.front().density[1] / 369, 1.0, 1e-14);
  // Tiny voids with physical masses need a time step thousands of times below the floor rule's.
  const Deck f = make_deck(crosscheck_scene());
  EXPECT_LT(p.growth.front().dt, 1e-3 * f.growth.front().dt);
}

TEST(Deck, WritesTheFilesTheLoopReads) {
  const auto s = crosscheck_scene();
  const Deck d = make_deck(s);
  const std::string dir = scratch("deck_files");
  write_deck(d, dir);
  EXPECT_EQ(read_file(dir + "/in.vem"), deck_input(d));
  for (const char* p : {"g", "e"})
    for (const char* v : {"dS", "rhoS", "dV", "rhoV", "dt", "n", "gS", "gV"}) {
      const auto lines = lines_of(dir + "/schedule/" + p + v + ".txt");
      EXPECT_EQ(lines.size(), std::string(p) == "g" ? 10u : 150u) << p << v;
    }
  const auto dv = lines_of(dir + "/schedule/edV.txt");
  for (std::size_t c = 0; c < dv.size(); ++c) EXPECT_EQ(std::stod(dv[c]), 2 * d.expansion[c].radius[1]);  // round trip
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/rows"));
  const auto start = vem::protocol::read_lammps_data(dir + "/start.data");
  ASSERT_EQ(start.position.size(), 450u);
  for (std::size_t i = 0; i < 450; ++i) {
    EXPECT_EQ(start.position[i].x, d.start.position[i].x);
    EXPECT_EQ(start.radius[i], d.start.radius[i]);
    EXPECT_EQ(start.species[i], i < 300 ? 0 : 1);
  }
}

// With no growth, row 0 of positions.bin is the placement itself: the deck's start.data must be
// bit-identical to what the engine placed (same generator, same code, same seed).
TEST(Deck, StartIsTheEnginesPlacement) {
  auto s = crosscheck_scene();
  s.growth.steps = 0;
  s.structural.volume_fraction = 0.2;
  s.expansion.q_max = 0.03;
  s.record.positions = true;
  s.seed = 7;
  const Deck d = make_deck(s);
  vem::protocol::RunOptions o;
  o.dir = scratch("placement");
  o.force = true;
  vem::protocol::run_scene(s, o);
  vem::protocol::BinaryReader r(vem::protocol::read_file_bytes(o.dir + "/positions.bin"), "positions.bin");
  r.u64();
  const auto ns = r.u64();
  ASSERT_EQ(ns, 300u);
  r.f64(); r.f64(); r.f64();
  ASSERT_EQ(r.u64(), 0u);  // row 0
  r.f64();
  for (std::size_t i = 0; i < ns; ++i) {
    const double x = r.f64(), y = r.f64(), z = r.f64();
    EXPECT_EQ(x, d.start.position[i].x);
    EXPECT_EQ(y, d.start.position[i].y);
    EXPECT_EQ(z, d.start.position[i].z);
  }
}

TEST(Deck, RefusesWhatLiggghtsCannotRunTheSameWay) {
  auto expect_refusal = [](const vem::protocol::Scene& s, const std::string& word) {
    try {
      make_deck(s);
      ADD_FAILURE() << "no refusal, expected one about " << word;
    } catch (const TranslationError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  auto s = crosscheck_scene();
  auto a = s;
  a.expansion.relaxation.mode = vem::protocol::RelaxationSpec::Mode::adaptive;
  expect_refusal(a, "adaptive");
  auto g = s;
  g.growth.relaxation.mode = vem::protocol::RelaxationSpec::Mode::adaptive;
  expect_refusal(g, "/growth/relaxation/mode");
  auto f = s;
  f.voids.material.mu = 0.3;
  expect_refusal(f, "friction");
  auto v = s;
  v.voids.insert = vem::protocol::VoidInsertion::after_growth;
  expect_refusal(v, "after_growth");
}

TEST(Deck, CommandRefusesAnAdaptiveScene) {
  const std::string cmd = std::string(VEM_BINARY) + " crosscheck " + VEM_SOURCE_DIR +
                          "/studies/scenes/small.json -o " + scratch("cli_refusal") + " --work " +
                          scratch("cli_refusal_work") + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_NE(out.find("adaptive"), std::string::npos) << out;
}
