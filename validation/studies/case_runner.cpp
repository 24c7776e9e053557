#include "case_runner.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

namespace vem::studies {

namespace fs = std::filesystem;

std::string case_dir(const Case& c, const RunnerOptions& o) {
  return (fs::path(o.cache_dir) / (c.scene_hash + "-" + o.engine_id)).string();
}

std::vector<vem::protocol::CycleRecord> read_curve_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<vem::protocol::CycleRecord> out;
  for (const auto& j : nlohmann::json::parse(in)) out.push_back(vem::protocol::record_from_json(j));
  return out;
}

namespace {

bool finished(const std::string& dir) {
  std::ifstream in(dir + "/run.json");
  if (!in) return false;
  try {
    const auto j = nlohmann::json::parse(in);
    return j.value("status", "") == "finished" && fs::exists(dir + "/curve.json");
  } catch (...) {
    return false;
  }
}

double run_wall(const std::string& dir) {
  std::ifstream in(dir + "/run.json");
  try {
    return nlohmann::json::parse(in).value("wall_time_s", 0.0);
  } catch (...) {
    return 0.0;
  }
}

// Rough cost of a case for scheduling the largest first and for the ETA: particles x cycles x
// steps per cycle (a fixed relaxation's length, else a typical adaptive one of 50 t0) / safety.
double cost(const Case& c) {
  const auto& s = c.scene;
  const auto& r = s.expansion.relaxation;
  const double length = r.mode == vem::protocol::RelaxationSpec::Mode::fixed ? r.length : std::min(50.0, r.cap);
  return static_cast<double>(s.structural.count + s.voids.count) *
         ((s.expansion.q_max - s.voids.start_q) / s.increment()) * (10.0 + length) / s.dt_safety;
}

// argv[0] of a case run, which its run.json records: the binary relative to the working folder,
// as a user would type it (its absolute path names the machine's folders, and run.json files are
// committed when a campaign is carried).
std::string shown_binary(const std::string& binary) {
  std::error_code ec;
  const fs::path rel = fs::relative(binary, fs::current_path(), ec);
  if (ec || rel.empty() || *rel.begin() == "..") return fs::path(binary).filename().string();
  return "./" + rel.string();
}

pid_t start(const Case& c, const std::string& dir, const RunnerOptions& o) {
  fs::create_directories(dir);
  const bool resume = fs::exists(dir + "/checkpoint.bin");
  if (!resume) {
    std::ofstream(dir + "/scene.in.json") << c.scene_json.dump(2) << "\n";
  }
  const std::string threads = std::to_string(o.threads_per_case);
  const std::string log = dir + "/vem.log";
  const std::string scene = dir + "/scene.in.json";
  const std::string argv0 = shown_binary(o.vem_binary);
  const pid_t study = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // A case run ends with the study that started it, however the study ends (SIGKILL of it
    // alone included): an orphan would go on computing and holding its folder's lock, so a
    // rerun of the study would be refused. Its folder resumes from its last checkpoint.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != study) _exit(1);  // the study was gone before the request took hold
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    if (resume)
      execl(o.vem_binary.c_str(), argv0.c_str(), "run", "--resume", dir.c_str(), "-j", threads.c_str(),
            (char*)nullptr);
    else
      execl(o.vem_binary.c_str(), argv0.c_str(), "run", scene.c_str(), "-o", dir.c_str(), "--force", "-j",
            threads.c_str(), (char*)nullptr);
    _exit(127);
  }
  return pid;
}

std::string duration(double s) {
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.0fm", s / 60);
  else std::snprintf(b, sizeof b, "%.1fh", s / 3600);
  return b;
}

// The last non-empty line of a run's log: why it stopped.
std::string last_message(const std::string& log) {
  std::ifstream in(log);
  std::string line, last = "(no log)";
  while (std::getline(in, line))
    if (line.find_first_not_of(" \r") != std::string::npos) last = line;
  return last;
}

std::string progress(std::size_t done, std::size_t total) {
  char b[48];
  std::snprintf(b, sizeof b, "[%zu/%zu] ", done, total);
  return b;
}

}  // namespace

bool folder_holds_finished_run(const std::string& dir) { return finished(dir); }

RunProgress run_progress(const std::string& dir) {
  RunProgress p;
  p.started = fs::is_directory(dir);
  p.checkpoint = fs::exists(dir + "/checkpoint.bin");
  std::ifstream in(dir + "/curve.csv");
  std::string line, last;
  std::getline(in, line);  // the header
  while (std::getline(in, line))
    if (!line.empty()) {
      ++p.cycles;
      last = line;
    }
  if (!last.empty()) {
    const auto comma = last.find(',');
    p.last_cycle = std::strtoull(last.c_str(), nullptr, 10);  // cycle,q,...
    p.q = std::strtod(last.c_str() + comma + 1, nullptr);
  }
  return p;
}

double remaining_cost(const Case& c, const std::string& dir) {
  const double full = cost(c);
  const RunProgress p = run_progress(dir);
  const double span = c.scene.expansion.q_max - c.scene.voids.start_q;
  if (!p.checkpoint || p.cycles == 0 || !(span > 0)) return full;
  return full * std::clamp((c.scene.expansion.q_max - p.q) / span, 0.0, 1.0);
}

std::vector<std::size_t> schedule(const std::vector<Case>& cases, const RunnerOptions& o) {
  std::vector<std::size_t> todo;
  std::vector<double> left(cases.size(), 0.0);
  std::set<std::string> seen;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string dir = case_dir(cases[k], o);
    if (!seen.insert(dir).second || finished(dir)) continue;
    todo.push_back(k);
    left[k] = remaining_cost(cases[k], dir);
  }
  // Longest remaining first (LPT): a long fresh case does not wait behind short resumed ones,
  // which would leave one core idle at the end; equal costs keep the study's order.
  std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) { return left[a] > left[b]; });
  return todo;
}

bool case_finished(const Case& c, const RunnerOptions& o) { return finished(case_dir(c, o)); }

CaseResult cached_result(const Case& c, const RunnerOptions& o) {
  CaseResult r;
  r.c = c;
  r.dir = case_dir(c, o);
  r.cached = true;
  if (finished(r.dir)) {
    r.wall_time = run_wall(r.dir);
    r.curve = read_curve_json(r.dir + "/curve.json");
  } else {
    r.failed = true;
    r.failure = "not run yet";
  }
  return r;
}

std::vector<CaseResult> run_cases(const std::vector<Case>& cases, const RunnerOptions& o) {
  auto log = [&](const std::string& m) {
    if (o.log) o.log(m);
  };
  // One run per distinct scene: figures sharing a case share its folder.
  std::vector<std::size_t> todo;
  std::set<std::string> seen;
  for (std::size_t k = 0; k < cases.size(); ++k) seen.insert(case_dir(cases[k], o));
  const std::size_t distinct = seen.size();
  todo = schedule(cases, o);
  log(std::to_string(distinct) + " distinct cases, " + std::to_string(distinct - todo.size()) + " cached, " +
      std::to_string(todo.size()) + " to run on " + std::to_string(o.jobs) + " job(s)");

  const auto t_start = std::chrono::steady_clock::now();
  std::map<pid_t, std::size_t> running;
  std::vector<std::string> failures;
  std::size_t next = 0, done = 0;
  std::map<std::size_t, double> left;  // cost still to run, by case, as scheduled
  double cost_done = 0, cost_total = 0;
  for (std::size_t k : todo) cost_total += left[k] = remaining_cost(cases[k], case_dir(cases[k], o));
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < o.jobs) {
      const std::size_t k = todo[next++];
      running[start(cases[k], case_dir(cases[k], o), o)] = k;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t k = it->second;
    running.erase(it);
    ++done;
    cost_done += left[k];
    const std::string dir = case_dir(cases[k], o);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    const double eta = cost_done > 0 ? elapsed * (cost_total - cost_done) / cost_done : 0.0;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && finished(dir)) {
      log(progress(done, todo.size()) + cases[k].figure + " " + cases[k].label + ": done in " +
          duration(run_wall(dir)) + ", ETA " + duration(eta));
    } else {
      failures.push_back(cases[k].figure + " " + cases[k].label + " (" + dir + "/vem.log)");
      log(progress(done, todo.size()) + cases[k].figure + " " + cases[k].label + ": FAILED, see " + dir +
          "/vem.log");
    }
  }
  if (!failures.empty() && !o.keep_going) {
    std::string m = std::to_string(failures.size()) + " case(s) failed:";
    for (const auto& f : failures) m += "\n  " + f;
    throw std::runtime_error(m);
  }
  std::vector<CaseResult> out;
  for (const auto& c : cases) {
    CaseResult r;
    r.c = c;
    r.dir = case_dir(c, o);
    r.cached = std::find_if(todo.begin(), todo.end(), [&](std::size_t k) { return case_dir(cases[k], o) == r.dir; }) == todo.end();
    r.wall_time = run_wall(r.dir);
    if (finished(r.dir)) {
      r.curve = read_curve_json(r.dir + "/curve.json");
    } else {
      r.failed = true;
      r.failure = last_message(r.dir + "/vem.log");
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace vem::studies
