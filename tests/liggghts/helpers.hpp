#pragma once
// Shared scaffolding of the LIGGGHTS tests: the skip rule, the cross-check scene, scratch folders.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "../support/read_file.hpp"
#include "crosscheck.hpp"
#include "runner.hpp"
#include "scene_json.hpp"

namespace vem::liggghts::test {

inline bool have_liggghts() { return !find_liggghts().empty(); }

// Every test that runs LIGGGHTS starts with this: CI installs LIGGGHTS (scripts/install-deps.sh),
// a machine without it skips these tests with a message instead of failing.
#define REQUIRE_LIGGGHTS()                                                                          \
  do {                                                                                              \
    if (!::vem::liggghts::test::have_liggghts())                                                    \
      GTEST_SKIP() << "liggghts is not on PATH: LIGGGHTS cross-check skipped (Debian package "      \
                      "`liggghts`, installed by scripts/install-deps.sh)";                          \
  } while (0)

// studies/scenes/crosscheck_small.json: N_S 300, N_V 150, viscous, fixed relaxation, q to 1.5.
inline vem::protocol::Scene crosscheck_scene() {
  return vem::protocol::load_scene(std::string(VEM_SOURCE_DIR) + "/studies/scenes/crosscheck_small.json").scene;
}

// A fresh scratch folder for one test (tests run in parallel: one name per test and process).
inline std::string scratch(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::path(::testing::TempDir()) / ("vem_liggghts_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

// Removes this process's scratch folders when every test passed (a failure keeps them, with the
// decks and logs, for inspection). Registered once, in test_deck.cpp.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Failed()) return;
    const std::string prefix = "vem_liggghts_" + std::to_string(::getpid()) + "_";
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(::testing::TempDir(), ec))
      if (e.path().filename().string().rfind(prefix, 0) == 0) std::filesystem::remove_all(e.path(), ec);
  }
};

using vem::test_support::read_file;

}  // namespace vem::liggghts::test
