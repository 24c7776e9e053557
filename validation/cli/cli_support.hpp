#pragma once
// What the validation subcommands share: the running `vem` executable (cases start as `vem run`
// processes), the case runner's options, the UTC date of a report, and the mapping of errors to
// exit codes (2: bad input, 1: anything else).
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "build_info.hpp"
#include "case_runner.hpp"
#include "json_reader.hpp"

namespace vem::cli {

inline std::string self_binary() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot locate the vem binary (/proc/self/exe)");
  buf[n] = 0;
  return buf;
}

// The runner for this binary: cases as `vem run` processes of this build, `jobs` at once (0: one
// per core), progress on stderr.
inline vem::studies::RunnerOptions runner_options(const std::string& cache, int jobs, bool keep_going) {
  vem::studies::RunnerOptions o;
  o.cache_dir = cache;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.jobs = jobs > 0 ? jobs : cores;
  // Cores left over by fewer jobs go to each run's threads (a run is bit-identical on any number
  // of threads, so this changes the speed, not the cached results).
  o.threads_per_case = std::max(1, cores / o.jobs);
  o.vem_binary = self_binary();
  o.engine_id = build_engine_id();
  o.keep_going = keep_going;
  o.log = [](const std::string& m) { std::cerr << m << "\n"; };
  return o;
}

inline std::string utc_minute() {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return date;
}

// Runs a command's body: bad input (InputError) exits 2, any other failure 1, each with its message.
template <class Body>
int guarded(Body&& body) {
  try {
    return body();
  } catch (const vem::protocol::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace vem::cli
