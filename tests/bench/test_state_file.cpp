// vem bench --save-states / --states: the saved states come back bit for bit, so both binaries of
// an A/B time the same trajectory; a file that is not one, is cut short or disagrees with its own
// scene is refused with its name and what is wrong.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "../stability/run_child.hpp"
#include "bench_state.hpp"
#include "dem/system.hpp"
#include "state_file.hpp"

namespace vem::bench {
namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

std::string temp_path(const std::string& name) { return vem::testing::scratch("state-file-" + name) + "/" + name; }

BenchStates small_states() {
  BenchStates s;
  s.scene = {200, 100, 0.4, 3, 0.0};
  s.prepared_by = "test";
  s.states["dense q 1.0"] = prepare_state(bench_scene(s.scene), 1.0);
  return s;
}

std::string message_of(const std::string& path) {
  try {
    load_bench_states(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(BenchStateFile, SavedStatesComeBackBitForBitAndRunTheSameSteps) {
  const BenchStates saved = small_states();
  const std::string path = temp_path("round-trip.bin");
  save_bench_states(path, saved);
  const BenchStates back = load_bench_states(path);
  EXPECT_EQ(back.scene.structural, 200);
  EXPECT_EQ(back.scene.voids, 100);
  EXPECT_EQ(back.scene.seed, 3u);
  EXPECT_EQ(back.prepared_by, "test");
  ASSERT_EQ(back.states.size(), 1u);
  const auto& a = saved.states.at("dense q 1.0");
  const auto& b = back.states.at("dense q 1.0");
  EXPECT_TRUE(same_bits(a.position, b.position));
  EXPECT_TRUE(same_bits(a.velocity, b.velocity));
  EXPECT_TRUE(same_bits(a.radius, b.radius));
  EXPECT_TRUE(same_bits(a.species, b.species));
  // What the bench times: the same steps from either.
  const auto cfg = bench_config(bench_scene(saved.scene), vem::dem::DampingKind::viscous);
  vem::dem::System from_saved(cfg, a), from_file(cfg, b);
  from_saved.advance(300);
  from_file.advance(300);
  EXPECT_GT(from_saved.neighbors().builds(), 0u);
  EXPECT_EQ(from_saved.neighbors().builds(), from_file.neighbors().builds());
  EXPECT_TRUE(same_bits(from_saved.state().position, from_file.state().position));
  EXPECT_TRUE(same_bits(from_saved.state().velocity, from_file.state().velocity));
}

TEST(BenchStateFile, AFileOfAnotherKindIsRefusedByName) {
  const std::string path = temp_path("other.bin");
  std::ofstream(path) << "id type diameter density x y z\n";
  const std::string m = message_of(path);
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("not a bench state file"), std::string::npos) << m;
  EXPECT_NE(message_of(temp_path("absent.bin")).find("cannot open"), std::string::npos);
}

TEST(BenchStateFile, ATruncatedFileIsRefused) {
  const std::string path = temp_path("cut.bin");
  save_bench_states(path, small_states());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  const std::string m = message_of(path);
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
}

TEST(BenchStateFile, StatesThatDisagreeWithTheirSceneAreRefused) {
  BenchStates s = small_states();
  s.scene.structural = 201;
  const std::string counts = temp_path("counts.bin");
  save_bench_states(counts, s);
  std::string m = message_of(counts);
  EXPECT_NE(m.find("expected the scene's N_S 201 and N_V 100"), std::string::npos) << m;

  s = small_states();
  s.states.at("dense q 1.0").species[7] = 2;
  const std::string species = temp_path("species.bin");
  save_bench_states(species, s);
  m = message_of(species);
  EXPECT_NE(m.find("species 2, expected 0 (structural) or 1 (void)"), std::string::npos) << m;

  s = small_states();
  s.states.at("dense q 1.0").radius.pop_back();
  const std::string lengths = temp_path("lengths.bin");
  save_bench_states(lengths, s);
  m = message_of(lengths);
  EXPECT_NE(m.find("unequal lengths"), std::string::npos) << m;
}

// Through the binary: saved states are timed as they are, and options that contradict the file's
// scene are refused (exit 2) with the file named, before anything is timed.
TEST(BenchStateFile, TheBinaryTimesTheSavedStatesAndRefusesAContradictingScene) {
  const std::string dir = vem::testing::scratch("state-file-binary");
  const std::string file = dir + "/states.bin";
  auto r = vem::testing::run_child({VEM_BINARY, "bench", "--structural", "200", "--voids", "100", "--save-states", file},
                                   dir + "/save", 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(file));
  EXPECT_FALSE(std::filesystem::exists(dir + "/bench")) << "--save-states times nothing";

  r = vem::testing::run_child({VEM_BINARY, "bench", "--states", file, "--voids", "101", "-o", dir + "/bench"},
                              dir + "/contradict", 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: vem bench: --voids 101 disagrees with " + file +
                       ", whose states were prepared with --voids 100"),
            std::string::npos)
      << r.err;

  std::ofstream(dir + "/other.bin") << "not states\n";
  r = vem::testing::run_child({VEM_BINARY, "bench", "--states", dir + "/other.bin", "-o", dir + "/bench"},
                              dir + "/other", 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: --states: " + dir + "/other.bin: not a bench state file"), std::string::npos) << r.err;

  r = vem::testing::run_child({VEM_BINARY, "bench", "--states", file, "--voids", "100", "--threads", "1", "--reps", "1",
                               "--ranks", "0", "--steps", "20", "-o", dir + "/bench"},
                              dir + "/timed", 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = vem::testing::read_file(dir + "/bench/engine.md");
  EXPECT_NE(md.find("- states: read from `" + file + "`, prepared by vem "), std::string::npos) << md;
  EXPECT_NE(md.find("- scene: N_S 200, N_V 100,"), std::string::npos) << md;
}

}  // namespace
}  // namespace vem::bench
