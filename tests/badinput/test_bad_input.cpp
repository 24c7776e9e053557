// Bad input (issue 7, item 3): every broken scene or study file of cases/ (one file per case,
// LAMMPS style) with the exact error it must give, listed in manifest.json. Each case is read
// twice: through the library (load_scene, or load_study + expand_cases: an InputError with the
// message) and through the `vem` binary (exit code 2, stderr "error: MESSAGE").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../stability/run_child.hpp"
#include "scene_json.hpp"
#include "study.hpp"

namespace fs = std::filesystem;

namespace {

struct BadCase {
  std::string file, kind, preset, match, error, why;
};

const std::string kCases = BADINPUT_DIR "/cases";

std::vector<BadCase> manifest() {
  std::ifstream in(BADINPUT_DIR "/manifest.json");
  std::vector<BadCase> out;
  if (!in) return out;
  const nlohmann::json doc = nlohmann::json::parse(in);
  for (const auto& j : doc.at("cases"))
    out.push_back({j.at("file"), j.at("kind"), j.value("preset", "ci"), j.at("match"), j.at("error"), j.value("why", "")});
  return out;
}

// How gtest names a case in its output (ctest lists the test name with it).
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }

std::string path_of(const BadCase& c) { return kCases + "/" + c.file; }

std::string expected(const BadCase& c) {
  std::string m = c.error;
  const auto at = m.find("{file}");
  if (at != std::string::npos) m.replace(at, 6, path_of(c));
  return m;
}

void expect_message(const BadCase& c, const std::string& got) {
  const std::string want = expected(c);
  if (c.match == "exact") EXPECT_EQ(got, want) << c.file;
  else EXPECT_EQ(got.substr(0, want.size()), want) << c.file << "\n  got: " << got;
}

// What the library says about the case: the InputError's message, or a description of whatever
// else happened (which fails the comparison).
std::string library_error(const BadCase& c) {
  try {
    if (c.kind == "scene") {
      vem::protocol::load_scene(path_of(c));
    } else {
      const auto study = vem::studies::load_study(path_of(c));
      vem::studies::expand_cases(study, c.preset);
    }
  } catch (const vem::protocol::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("(not an InputError: ") + e.what() + ")";
  }
  return "(no error)";
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

std::string case_name(const ::testing::TestParamInfo<BadCase>& info) {
  std::string n = info.param.file == "." ? "a_folder" : info.param.file;
  if (n.size() > 5 && n.substr(n.size() - 5) == ".json") n.resize(n.size() - 5);
  for (auto& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

}  // namespace

TEST_P(BadInput, LibraryGivesTheExactError) {
  const BadCase& c = GetParam();
  if (!c.why.empty()) RecordProperty("why", c.why);
  expect_message(c, library_error(c));
}

TEST_P(BadInput, BinaryExitsWithTwoAndTheSameError) {
  const BadCase& c = GetParam();
  const std::string dir = vem::testing::scratch("badinput_" + case_name({c, 0}));
  std::vector<std::string> argv = {VEM_BINARY};
  if (c.kind == "scene") argv.insert(argv.end(), {"run", path_of(c), "-o", dir + "/run", "--quiet", "-j", "1"});
  else argv.insert(argv.end(), {"study", path_of(c), "--preset", c.preset, "--cache", dir + "/cache", "-J", "1"});
  const auto r = vem::testing::run_child(argv, dir + "/vem", 60);
  ASSERT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  std::string msg = r.err.substr(7);
  if (!msg.empty() && msg.back() == '\n') msg.pop_back();
  expect_message(c, msg);
  // Refused before any work: no run folder content, no cached case.
  EXPECT_FALSE(fs::exists(dir + "/run/curve.csv"));
  EXPECT_FALSE(fs::exists(dir + "/cache"));
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInput, ::testing::ValuesIn(manifest()), case_name);

// The manifest and the folder agree: every file of cases/ has its expected error, and every
// case but the missing-file ones has its file.
TEST(BadInputManifest, ListsEveryCaseFileOnce) {
  const auto cases = manifest();
  ASSERT_GE(cases.size(), 40u);
  std::set<std::string> listed;
  for (const auto& c : cases) {
    EXPECT_TRUE(listed.insert(c.file).second) << "listed twice: " << c.file;
    EXPECT_TRUE(c.kind == "scene" || c.kind == "study") << c.file;
    EXPECT_TRUE(c.match == "exact" || c.match == "prefix") << c.file;
    const bool missing = c.file.find("does_not_exist") != std::string::npos;
    EXPECT_EQ(fs::exists(path_of(c)), !missing) << c.file;
  }
  for (const auto& e : fs::directory_iterator(kCases))
    EXPECT_TRUE(listed.count(e.path().filename().string())) << "no expected error for " << e.path();
}
