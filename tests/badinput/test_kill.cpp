// Killed runs and studies (issue 7, item 3): SIGKILL at random moments (a seeded generator, so a
// failure can be replayed; the seed is printed) leaves a folder that resumes to the same answer
// as an uninterrupted run, bit for bit (wall time aside):
//   - during growth, before the first checkpoint: --resume finds no checkpoint and starts over;
//   - right after a checkpoint was written (checkpoint.bin replaced);
//   - at random times during expansion and at the end;
// and a study killed with all its case runs (the process group) reuses its finished cases and
// resumes the interrupted ones when rerun, giving the same results; a study killed alone takes its
// case runs with it. A second run on a folder in use is refused.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "../stability/run_child.hpp"
#include "physics_rows.hpp"

namespace fs = std::filesystem;
using vem::testing::run_child;
using vem::testing::physics_rows;
using vem::testing::read_file;
using Clock = std::chrono::steady_clock;

namespace {

const char* kScene = R"({
  "description": "kill test: N_S 250, n 0.5, Phi_S 0.4",
  "structural": {"count": 250, "volume_fraction": 0.4}, "voids": {"count": 125},
  "expansion": {"q_max": 1.3, "relaxation": {"mode": "adaptive"}}, "checkpoint_every": 5, "seed": 3
})";

pid_t spawn(const std::vector<std::string>& argv, const std::string& log, bool own_group) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (own_group) setpgid(0, 0);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  if (own_group) setpgid(pid, pid);
  return pid;
}

// Returns true when the process was killed (false: it ended by itself first).
bool kill_and_reap(pid_t pid, bool group) {
  int status = 0;
  if (waitpid(pid, &status, WNOHANG) == pid) return false;
  kill(group ? -pid : pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

bool exited(pid_t pid, int& status) { return waitpid(pid, &status, WNOHANG) == pid; }

struct timespec mtime_of(const std::string& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return {0, 0};
  return st.st_mtim;
}

std::string files_equal(const std::string& a, const std::string& b) {
  return read_file(a) == read_file(b) ? "same" : "differ";
}

}  // namespace

TEST(Kill, RunKilledAtRandomMomentsResumesToTheSameCurve) {
  const std::string base = vem::testing::scratch("kill_run");
  const std::string scene = base + "/scene.json";
  std::ofstream(scene) << kScene;
  const auto started = Clock::now();
  const auto whole = run_child({VEM_BINARY, "run", scene, "-o", base + "/whole", "--quiet", "-j", "1"}, base + "/whole", 300);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  // The random kills wait at most an eighth of a whole run: a wait drawn from a fixed range
  // (it was 50 - 1500 ms) outlasted the rest of a run that takes under 1.5 s, which then
  // ended before its third kill.
  const int whole_ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - started).count());
  const int longest_wait_ms = std::max(20, whole_ms / 8);
  const auto reference = physics_rows(base + "/whole/curve.csv");
  ASSERT_GT(reference.size(), 100u);

  const unsigned seed = static_cast<unsigned>(std::chrono::system_clock::now().time_since_epoch().count() % 100000);
  std::printf("[kill] seed %u (set VEM_KILL_SEED to replay)\n", seed);
  std::mt19937 rng(std::getenv("VEM_KILL_SEED") ? static_cast<unsigned>(std::atoi(std::getenv("VEM_KILL_SEED"))) : seed);
  RecordProperty("seed", std::to_string(seed));

  const std::string dir = base + "/killed", log = base + "/killed.log";
  const std::vector<std::string> fresh = {VEM_BINARY, "run", scene, "-o", dir, "--quiet", "-j", "1"};
  const std::vector<std::string> resume = {VEM_BINARY, "run", "--resume", dir, "--quiet", "-j", "1"};

  // 1. During growth: once the folder is prepared (run.json), within the first growth steps.
  {
    const pid_t pid = spawn(fresh, log, false);
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (!fs::exists(dir + "/run.json") && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::microseconds(200));
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 150)(rng)));
    ASSERT_TRUE(kill_and_reap(pid, false)) << "the run ended before it could be killed";
    if (!fs::exists(dir + "/checkpoint.bin")) {
      std::printf("[kill] killed during growth (no checkpoint)\n");
      // Without --resume an unfinished folder without a checkpoint may start anew; with it, the
      // runner finds no checkpoint and starts over. Both must then reach the same curve.
    }
  }
  // 2-5. Resume, and kill again: right after a checkpoint, or at a random moment.
  int kills = 1, after_checkpoint = 0;
  for (int round = 0; round < 4; ++round) {
    const pid_t pid = spawn(resume, log, false);
    int status = 0;
    bool ended = false;
    if (round % 2 == 0) {
      // Right after the next checkpoint write (checkpoint.bin replaced by rename).
      const auto before = mtime_of(dir + "/checkpoint.bin");
      const int skip = std::uniform_int_distribution<int>(0, 3)(rng);  // this many checkpoints first
      int seen = 0;
      auto last = before;
      while (!(ended = exited(pid, status))) {
        const auto now = mtime_of(dir + "/checkpoint.bin");
        if (now.tv_sec != last.tv_sec || now.tv_nsec != last.tv_nsec) {
          last = now;
          if (seen++ >= skip) break;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
      if (!ended && kill_and_reap(pid, false)) {
        ++kills;
        ++after_checkpoint;
      }
    } else {
      const int ms = std::uniform_int_distribution<int>(10, longest_wait_ms)(rng);
      const auto until = Clock::now() + std::chrono::milliseconds(ms);
      while (!(ended = exited(pid, status)) && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      if (!ended && kill_and_reap(pid, false)) ++kills;
    }
    if (ended) {
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_file(log);
      break;
    }
    // A killed folder is never mistaken for a finished one, and is not overwritten by accident.
    if (fs::exists(dir + "/checkpoint.bin")) {
      const auto refused = run_child(fresh, base + "/refused", 30);
      EXPECT_EQ(refused.exit_code, 2) << refused.err;
      EXPECT_NE(refused.err.find("holds an unfinished run; use --resume"), std::string::npos) << refused.err;
    }
  }
  std::printf("[kill] %d kills (%d right after a checkpoint), then resumed to the end\n", kills, after_checkpoint);
  const auto last = run_child(resume, base + "/last", 300);
  if (last.exit_code == 2) {
    // The last resumed run ended by itself: the folder is finished; nothing to resume.
    EXPECT_NE(last.err.find("holds a finished run: nothing to resume"), std::string::npos) << last.err;
  } else {
    ASSERT_EQ(last.exit_code, 0) << last.err;
  }
  const auto got = physics_rows(dir + "/curve.csv");
  ASSERT_EQ(got.size(), reference.size());
  for (std::size_t k = 0; k < got.size(); ++k) ASSERT_EQ(got[k], reference[k]) << "row " << k;
  EXPECT_EQ(files_equal(dir + "/positions.bin", base + "/whole/positions.bin"), "same");
  EXPECT_EQ(files_equal(dir + "/snapshots/final.data", base + "/whole/snapshots/final.data"), "same");
  EXPECT_FALSE(fs::exists(dir + "/checkpoint.bin"));
  EXPECT_GE(kills, 3);
}

TEST(Kill, ResumeWithoutACheckpointStartsOver) {
  const std::string base = vem::testing::scratch("kill_growth");
  std::ofstream(base + "/scene.json") << kScene;
  const std::string dir = base + "/run";
  // Killed as soon as the folder is prepared: growth has begun, no checkpoint exists.
  const pid_t pid = spawn({VEM_BINARY, "run", base + "/scene.json", "-o", dir, "--quiet", "-j", "1"}, base + "/log", false);
  while (!fs::exists(dir + "/run.json")) std::this_thread::sleep_for(std::chrono::microseconds(100));
  ASSERT_TRUE(kill_and_reap(pid, false));
  ASSERT_FALSE(fs::exists(dir + "/checkpoint.bin"));
  const auto r = run_child({VEM_BINARY, "run", "--resume", dir, "-j", "1"}, base + "/resume", 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("resumed at cycle"), std::string::npos) << "there was nothing to resume from";
  const auto whole = run_child({VEM_BINARY, "run", base + "/scene.json", "-o", base + "/whole", "--quiet", "-j", "1"},
                               base + "/whole", 300);
  ASSERT_EQ(whole.exit_code, 0);
  EXPECT_EQ(physics_rows(dir + "/curve.csv"), physics_rows(base + "/whole/curve.csv"));
}

TEST(Kill, ASecondRunOnAFolderInUseIsRefused) {
  const std::string base = vem::testing::scratch("kill_lock");
  std::ofstream(base + "/scene.json") << kScene;
  const std::string dir = base + "/run";
  const pid_t pid = spawn({VEM_BINARY, "run", base + "/scene.json", "-o", dir, "--quiet", "-j", "1"}, base + "/log", false);
  while (!fs::exists(dir + "/run.json")) std::this_thread::sleep_for(std::chrono::microseconds(200));
  const auto second = run_child({VEM_BINARY, "run", "--resume", dir, "--quiet"}, base + "/second", 30);
  const bool killed = kill_and_reap(pid, false);
  ASSERT_TRUE(killed) << "the first run ended before the check";
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_EQ(second.err, "error: " + dir + ": in use by another vem run (it holds " + dir +
                            "/.lock); wait for it to end or stop it\n");
  // Once the first is gone (killed), the folder is free again.
  const auto third = run_child({VEM_BINARY, "run", "--resume", dir, "--quiet", "-j", "1"}, base + "/third", 300);
  EXPECT_EQ(third.exit_code, 0) << third.err;
}

namespace {
const char* kStudy = R"({
  "figure": "killtest",
  "caption": "kill test: three small cases",
  "scene": {"structural": {"count": 200, "volume_fraction": 0.4}, "expansion": {"q_max": 1.1, "relaxation": {"mode": "adaptive"}}, "checkpoint_every": 5},
  "presets": {"ci": {"cases": [{"voids": {"count": 100}}, {"voids": {"count": 60}}, {"voids": {"count": 140}}], "seeds": [1]}}
})";

// The case lines of `vem study`'s report without their times and the "cached, " mark.
std::vector<std::string> case_lines(const std::string& out) {
  std::vector<std::string> lines;
  std::stringstream s(out);
  std::string line;
  while (std::getline(s, line)) {
    if (line.rfind("  ", 0) != 0) continue;
    const auto paren = line.rfind(" (");
    lines.push_back(paren == std::string::npos ? line : line.substr(0, paren));
  }
  return lines;
}
}  // namespace

TEST(Kill, StudyKilledMidWayReusesItsCachedCasesAndGivesTheSameResults) {
  const std::string base = vem::testing::scratch("kill_study");
  const std::string study = base + "/killtest.json";
  std::ofstream(study) << kStudy;
  const auto whole = run_child({VEM_BINARY, "study", study, "--preset", "ci", "--cache", base + "/cache1", "-J", "2"},
                               base + "/whole", 600);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const auto reference = case_lines(whole.out);
  ASSERT_EQ(reference.size(), 3u) << whole.out;

  // Kill the study and its case runs (its process group) once one case has finished, at a random
  // moment after that.
  std::mt19937 rng(static_cast<unsigned>(std::chrono::system_clock::now().time_since_epoch().count() % 100000));
  const std::string cache = base + "/cache2";
  const pid_t pid = spawn({VEM_BINARY, "study", study, "--preset", "ci", "--cache", cache, "-J", "2"}, base + "/killed.log", true);
  int status = 0;
  bool ended = false;
  const auto deadline = Clock::now() + std::chrono::seconds(300);
  while (!(ended = exited(pid, status)) && read_file(base + "/killed.log").find(": done in") == std::string::npos &&
         Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 300)(rng)));
  ASSERT_FALSE(ended) << "the study finished before it could be killed";
  ASSERT_TRUE(kill_and_reap(pid, true));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the group's members are gone

  const auto rerun = run_child({VEM_BINARY, "study", study, "--preset", "ci", "--cache", cache, "-J", "2"}, base + "/rerun", 600);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.err.find("3 distinct cases, "), std::string::npos) << rerun.err;
  EXPECT_EQ(rerun.err.find("3 distinct cases, 0 cached"), std::string::npos) << "the finished case was not reused: " << rerun.err;
  EXPECT_NE(rerun.out.find("(cached, "), std::string::npos) << rerun.out;
  EXPECT_EQ(case_lines(rerun.out), reference) << rerun.out;
  // And each case's curve is the uninterrupted one.
  for (const auto& e : fs::directory_iterator(base + "/cache1")) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(physics_rows(e.path().string() + "/curve.csv"), physics_rows(cache + "/" + name + "/curve.csv")) << name;
  }
}

namespace {

// The processes whose parent is `parent` (from /proc/PID/stat: "pid (comm) state ppid ...").
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_file(e.path().string() + "/stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    if (rest >> state >> ppid && ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

// Gone: no such process, or a zombie nobody has reaped yet (it computes nothing, holds no lock).
bool gone(pid_t pid) {
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  return close == std::string::npos || stat.compare(close + 2, 1, "Z") == 0;
}

}  // namespace

// Two cases of several minutes each: long enough that a case run outliving its study is seen.
const char* kLongStudy = R"({
  "figure": "killtest",
  "caption": "kill test: two long cases",
  "scene": {"structural": {"count": 1500, "volume_fraction": 0.4}, "voids": {"count": 750},
            "expansion": {"q_max": 2.5, "relaxation": {"mode": "fixed", "length": 200}}, "checkpoint_every": 5},
  "presets": {"ci": {"seeds": [1, 2]}}
})";

// Killing the study process alone (not its group, as `kill PID` does) takes its case runs with it,
// so nothing goes on computing and their folders are free for a rerun.
TEST(Kill, AStudyKilledAloneTakesItsCaseRunsWithIt) {
  const std::string base = vem::testing::scratch("kill_study_alone");
  const std::string study = base + "/killtest.json";
  std::ofstream(study) << kLongStudy;
  const std::string cache = base + "/cache";
  const pid_t pid = spawn({VEM_BINARY, "study", study, "--preset", "ci", "--cache", cache, "-J", "2"}, base + "/killed.log", true);
  std::vector<pid_t> runs;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while ((runs = children_of(pid)).size() < 2 && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(runs.size(), 2u) << "the study did not start its two case runs";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // both are computing
  ASSERT_TRUE(kill_and_reap(pid, false)) << "the study ended before it could be killed";
  const auto until = Clock::now() + std::chrono::seconds(10);
  while (!(gone(runs[0]) && gone(runs[1])) && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  for (pid_t r : runs) {
    EXPECT_TRUE(gone(r)) << "case run " << r << " outlived its study";
    if (!gone(r)) kill(r, SIGKILL);
  }
  std::size_t folders = 0;
  for (const auto& e : fs::directory_iterator(cache)) {
    if (!e.is_directory()) continue;
    ++folders;
    const int fd = ::open((e.path() / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
    EXPECT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0) << e.path() << " is still locked";
    ::close(fd);
  }
  EXPECT_EQ(folders, 2u);
}
