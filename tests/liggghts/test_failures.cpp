// LIGGGHTS failures surface as clear errors naming the deck and the log, and nothing is deleted:
// a broken deck (on 1 and on 2 MPI ranks, where the message is easily lost), lost atoms, a missing
// data file, a deck that ends early, missing row dumps, and no LIGGGHTS on PATH.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "crosscheck.hpp"
#include "helpers.hpp"

using namespace vem::liggghts;
using vem::liggghts::test::crosscheck_scene;
using vem::liggghts::test::scratch;

namespace fs = std::filesystem;

namespace {

std::string failure_of(const RunRequest& r) {
  try {
    run_liggghts(r);
  } catch (const LiggghtsError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// A valid start (the scene's placement) with a deck whose pair_style line has a typo.
std::string broken_deck(const std::string& dir) {
  const Deck d = make_deck(crosscheck_scene());
  write_deck(d, dir);
  std::string in = deck_input(d);
  const std::string good = "pair_style      gran";
  in.replace(in.find(good), good.size(), "pair_stlye      gran");
  std::ofstream(dir + "/in.vem") << in;
  return dir;
}

}  // namespace

TEST(Failures, BrokenDeckIsAClearError) {
  REQUIRE_LIGGGHTS();
  const std::string dir = broken_deck(scratch("fail_broken"));
  const std::string msg = failure_of({dir, "in.vem", 1, "VEM DECK COMPLETE"});
  ASSERT_FALSE(msg.empty()) << "a broken deck ran without error";
  EXPECT_TRUE(has(msg, "ERROR")) << msg;
  EXPECT_TRUE(has(msg, "pair_stlye")) << msg;  // LIGGGHTS names the unknown command
  EXPECT_TRUE(has(msg, dir + "/in.vem")) << msg;
  EXPECT_TRUE(has(msg, dir + "/log.liggghts")) << msg;
  EXPECT_TRUE(fs::exists(dir + "/in.vem") && fs::exists(dir + "/log.liggghts") && fs::exists(dir + "/stderr.txt"));
}

TEST(Failures, BrokenDeckOnTwoRanksKeepsItsMessage) {
  REQUIRE_LIGGGHTS();
  if (find_mpirun().empty()) GTEST_SKIP() << "mpirun is not on PATH (Debian package openmpi-bin)";
  const std::string dir = broken_deck(scratch("fail_broken_np2"));
  const std::string msg = failure_of({dir, "in.vem", 2, "VEM DECK COMPLETE"});
  ASSERT_FALSE(msg.empty());
  EXPECT_TRUE(has(msg, "ERROR")) << msg;
  EXPECT_TRUE(has(msg, "pair_stlye")) << msg;
  EXPECT_TRUE(has(msg, "2 ranks")) << msg;
}

// Void masses without the floor (physical density while dt comes from the floor masses) make the
// voids 10^6 times too light at the start: they fly off and LIGGGHTS, told `thermo_modify lost
// error`, stops instead of deleting them silently.
TEST(Failures, LostAtomsStopTheRun) {
  REQUIRE_LIGGGHTS();
  const auto no_floor = [](Deck& d) {
    for (auto* stages : {&d.growth, &d.expansion})
      for (auto& st : *stages) st.density[1] = d.scene.voids.material.density;
  };
  const std::string dir = scratch("fail_lost");
  try {
    run_liggghts_scene(crosscheck_scene(), dir, 1, no_floor);
    FAIL() << "LIGGGHTS ran a deck with 10^6 times too light voids without losing atoms";
  } catch (const LiggghtsError& e) {
    EXPECT_TRUE(has(e.what(), "Lost atoms")) << e.what();
    EXPECT_TRUE(has(e.what(), dir + "/in.vem")) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir + "/log.liggghts"));
}

TEST(Failures, MissingDataFile) {
  REQUIRE_LIGGGHTS();
  const std::string dir = scratch("fail_nodata");
  const Deck d = make_deck(crosscheck_scene());
  write_deck(d, dir);
  fs::remove(dir + "/start.data");
  const std::string msg = failure_of({dir, "in.vem", 1, "VEM DECK COMPLETE"});
  EXPECT_TRUE(has(msg, "ERROR")) << msg;
  EXPECT_TRUE(has(msg, "exit status")) << msg;
}

TEST(Failures, DeckThatEndsEarly) {
  REQUIRE_LIGGGHTS();
  const std::string dir = scratch("fail_early");
  std::ofstream(dir + "/in.vem") << "print \"nothing to do\"\n";
  const std::string msg = failure_of({dir, "in.vem", 1, "VEM DECK COMPLETE"});
  EXPECT_TRUE(has(msg, "did not reach its end")) << msg;
}

TEST(Failures, MissingRowDumps) {
  const std::string dir = scratch("fail_rows");
  const Deck d = make_deck(crosscheck_scene());
  write_deck(d, dir);
  try {
    read_liggghts_curve(d, dir);
    FAIL() << "no error for missing dumps";
  } catch (const LiggghtsError& e) {
    EXPECT_TRUE(has(e.what(), "row_0.dump")) << e.what();
  }
}

TEST(Failures, NoLiggghtsOnPath) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", "/nonexistent", 1);
  const std::string msg = failure_of({scratch("fail_path"), "in.vem", 1, ""});
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_TRUE(has(msg, "not on PATH")) << msg;
}
