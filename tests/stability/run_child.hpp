#pragma once
// Runs the `vem` binary as a child process with a wall-clock limit (SIGKILL past it): exit code,
// stderr, wall time and the child's peak resident memory. Shared by the stability and bad-input
// suites.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../support/read_file.hpp"

namespace vem::testing {

struct ChildResult {
  int exit_code = -1;      // -1 when killed by a signal
  bool timed_out = false;  // killed at the limit
  double wall_s = 0.0;
  long max_rss_kb = 0;
  std::string err;         // stderr
  std::string out;         // stdout
};

// A scratch folder of this test process: TempDir()/vem-tests.PID/NAME, fresh (several test runs
// may share a machine and its /tmp). The whole vem-tests.PID folder is removed when the process
// ends, unless VEM_KEEP_TEST_FILES is set.
inline std::string scratch(const std::string& name) {
  static const std::string root = [] {
    const std::string r = ::testing::TempDir() + "/vem-tests." + std::to_string(::getpid());
    std::atexit([] {
      if (!std::getenv("VEM_KEEP_TEST_FILES")) {
        std::error_code ec;
        std::filesystem::remove_all(::testing::TempDir() + "/vem-tests." + std::to_string(::getpid()), ec);
      }
    });
    return r;
  }();
  const std::string dir = root + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

using vem::test_support::read_file;

// argv[0] is the program; stdout/stderr go to files next to `log_base`.
inline ChildResult run_child(const std::vector<std::string>& argv, const std::string& log_base,
                             double limit_s) {
  ChildResult r;
  const std::string out = log_base + ".stdout", err = log_base + ".stderr";
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) return r;
  if (pid == 0) {
    const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fo >= 0) dup2(fo, 1);
    if (fe >= 0) dup2(fe, 2);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  for (;;) {
    const pid_t w = wait4(pid, &status, WNOHANG, &ru);
    if (w == pid) break;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (el > limit_s && !r.timed_out) {
      kill(pid, SIGKILL);
      r.timed_out = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.max_rss_kb = ru.ru_maxrss;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

}  // namespace vem::testing
