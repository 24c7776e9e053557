// `vem campaign save|restore` carries a study's runs to another machine: a case killed half-way,
// saved, and restored into a fresh cache (its original folder gone) resumes there to the curve of
// an uninterrupted run, bit for bit; a finished case carried the same way is reused, not rerun;
// restore never overwrites a finished or further-advanced run; a run that records per-cycle
// positions beyond the carry limit is refused naming the file and the setting that avoids it; the
// carried provenance names no folder of the machine it ran on.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "../stability/run_child.hpp"
#include "physics_rows.hpp"

namespace fs = std::filesystem;
using vem::testing::run_child;
using vem::testing::read_file;

namespace {

// One case: N_S 250, n 0.5, checkpoints every 5 cycles, a snapshot at q 0.03 (cycle 6, before the
// first checkpoint that a kill after 12 rows leaves); `positions` toggles per-cycle positions.
std::string write_study(const std::string& dir, bool positions) {
  const std::string path = dir + "/tiny.json";
  std::ofstream(path) << R"({"figure": "tiny", "caption": "campaign test", "derive": "cn_curve",
    "scene": {"structural": {"count": 250, "volume_fraction": 0.4}, "voids": {"count": 125},
              "expansion": {"q_max": 1.3, "relaxation": {"mode": "fixed", "length": 20}},
              "checkpoint_every": 5, "record": {"snapshots": {"q": [0.03]}, "positions": )"
                      << (positions ? "true" : "false") << R"(}},
    "presets": {"paper": {"seeds": [4]}}})";
  return path;
}

std::vector<std::string> vem_argv(const std::vector<std::string>& args) {
  std::vector<std::string> a{VEM_BINARY};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}

std::vector<std::string> study(const std::string& s, const std::string& cache) {
  return vem_argv({"study", s, "--preset", "paper", "--cache", cache, "-J", "1"});
}

fs::path only_case(const std::string& cache) {
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(cache))
    if (e.is_directory() && e.path().filename().string()[0] != '.') dirs.push_back(e.path());
  EXPECT_EQ(dirs.size(), 1u) << cache;
  return dirs.empty() ? fs::path() : dirs.front();
}

std::vector<std::string> physics_rows(const fs::path& csv) { return vem::testing::physics_rows(csv.string()); }

std::size_t lines(const fs::path& p) { return physics_rows(p).size(); }

// Starts the study, kills it (with its case run) once the case has a checkpoint of `rows` cycles.
void run_until(const std::string& s, const std::string& cache, std::size_t rows) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const auto argv = study(s, cache);
    std::vector<char*> a;
    for (const auto& x : argv) a.push_back(const_cast<char*>(x.c_str()));
    a.push_back(nullptr);
    const int fd = ::open((cache + ".log").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execv(a[0], a.data());
    _exit(127);
  }
  setpgid(pid, pid);
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (fs::is_directory(cache)) {
      bool ready = false;
      for (const auto& e : fs::directory_iterator(cache))
        if (fs::exists(e.path() / "checkpoint.bin") && lines(e.path() / "curve.csv") > rows) ready = true;
      if (ready) break;
    }
    int status = 0;
    ASSERT_NE(waitpid(pid, &status, WNOHANG), pid) << "the study ended before it was killed";
    ASSERT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 120.0);
  }
  kill(-pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  // The case run is the study's child, reaped by init: wait until its lock is released.
  for (const auto& e : fs::directory_iterator(cache)) {
    const int fd = ::open((e.path() / ".lock").c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) continue;
    for (int k = 0; k < 500 && ::flock(fd, LOCK_EX | LOCK_NB) != 0; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::close(fd);
  }
}

}  // namespace

TEST(Campaign, AKilledCaseCarriedToAFreshCacheResumesToTheUninterruptedCurve) {
  const std::string dir = vem::testing::scratch("campaign_resume");
  const std::string s = write_study(dir, false);
  ASSERT_EQ(run_child(study(s, dir + "/full"), dir + "/full", 300).exit_code, 0);
  const auto reference = physics_rows(only_case(dir + "/full") / "curve.csv");
  ASSERT_GT(reference.size(), 30u);

  run_until(s, dir + "/part", 12);
  auto r = run_child(vem_argv({"campaign", "save", s, "--cache", dir + "/part", "--into", dir + "/carried"}), dir + "/save",
                     60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("to resume"), std::string::npos) << r.out;
  const fs::path carried = only_case(dir + "/carried");
  EXPECT_TRUE(fs::exists(carried / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(carried / "positions.bin"));
  EXPECT_FALSE(fs::exists(carried / ".lock"));
  // Committed files must not name the machine's folders: the case run's command shows the binary
  // relative to the working folder, or by its name.
  const std::string run_json = read_file((carried / "run.json").string());
  EXPECT_EQ(run_json.find("\"command\": \"/"), std::string::npos) << run_json;
  EXPECT_NE(run_json.find("vem run "), std::string::npos) << run_json;
  fs::remove_all(dir + "/part");  // the machine it ran on is gone

  r = run_child(vem_argv({"campaign", "restore", s, "--from", dir + "/carried", "--cache", dir + "/fresh"}),
                dir + "/restore", 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 case(s) restored"), std::string::npos) << r.out;
  r = run_child(study(s, dir + "/fresh"), dir + "/resume", 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path resumed = only_case(dir + "/fresh");
  EXPECT_NE(read_file((resumed / "vem.log").string()).find("resumed at cycle"), std::string::npos);
  EXPECT_EQ(physics_rows(resumed / "curve.csv"), reference);
  // The structure written before the kill was carried: the resumed run had passed its q.
  EXPECT_EQ(read_file((resumed / "snapshots/q_0.0300.data").string()),
            read_file((only_case(dir + "/full") / "snapshots/q_0.0300.data").string()));
  EXPECT_FALSE(read_file((resumed / "snapshots/q_0.0300.data").string()).empty());

  // The case, now finished, saved again replaces its checkpoint by its curve; restored into an
  // empty cache it is reused, not run.
  r = run_child(vem_argv({"campaign", "save", s, "--cache", dir + "/fresh", "--into", dir + "/carried"}), dir + "/save2", 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("finished"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(carried / "checkpoint.bin"));
  EXPECT_TRUE(fs::exists(carried / "curve.json"));
  r = run_child(vem_argv({"campaign", "restore", s, "--from", dir + "/carried", "--cache", dir + "/again"}),
                dir + "/restore2", 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_child(study(s, dir + "/again"), dir + "/reuse", 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 cached, 0 to run"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("cached, "), std::string::npos) << r.out;
}

TEST(Campaign, RestoreKeepsAFinishedOrFurtherRunInTheCache) {
  const std::string dir = vem::testing::scratch("campaign_keep");
  const std::string s = write_study(dir, false);
  run_until(s, dir + "/early", 6);
  ASSERT_EQ(run_child(vem_argv({"campaign", "save", s, "--cache", dir + "/early", "--into", dir + "/carried"}),
                      dir + "/save", 60).exit_code, 0);
  // The cache got further than what was carried: restoring must not move it back.
  fs::copy(dir + "/early", dir + "/later", fs::copy_options::recursive);
  ASSERT_EQ(run_child(study(s, dir + "/later"), dir + "/later-run", 300).exit_code, 0);  // now finished
  auto r = run_child(vem_argv({"campaign", "restore", s, "--from", dir + "/carried", "--cache", dir + "/later"}),
                     dir + "/restore", 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("already finished in the cache"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(only_case(dir + "/later") / "curve.json"));

  run_until(s, dir + "/further", 20);
  r = run_child(vem_argv({"campaign", "restore", s, "--from", dir + "/carried", "--cache", dir + "/further"}),
                dir + "/restore2", 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the cache's run is as far or further"), std::string::npos) << r.out;
  EXPECT_GT(lines(only_case(dir + "/further") / "curve.csv"), 20u);
}

TEST(Campaign, PositionsOverTheCarryLimitAreRefusedNamingTheSetting) {
  const std::string dir = vem::testing::scratch("campaign_limit");
  const std::string s = write_study(dir, true);
  run_until(s, dir + "/cache", 12);
  const auto r = run_child(vem_argv({"campaign", "save", s, "--cache", dir + "/cache", "--into", dir + "/carried",
                                "--max-mb", "0.05"}),
                           dir + "/save", 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("positions.bin"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("over the carry limit of 0.05 MB"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/record/positions to false"), std::string::npos) << r.err;
  // Nothing half-written is left where the next save or a commit would pick it up.
  for (const auto& e : fs::directory_iterator(dir + "/carried"))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  EXPECT_TRUE(fs::is_empty(dir + "/carried"));
}
