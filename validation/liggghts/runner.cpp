#include "runner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace vem::liggghts {

namespace fs = std::filesystem;

namespace {

std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / name;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return p.string();
  }
  return "";
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<std::string> read_lines(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// The first line that looks like a LIGGGHTS error, with the line after it (often the reason).
std::string first_error(const std::vector<fs::path>& files) {
  for (const auto& f : files) {
    const auto lines = read_lines(f);
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].find("ERROR") != std::string::npos) return lines[i];
  }
  return "";
}

std::string tail(const fs::path& p, std::size_t n) {
  const auto lines = read_lines(p);
  std::string out;
  for (std::size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i)
    out += "    " + lines[i] + "\n";
  return out;
}

}  // namespace

std::string find_liggghts() { return on_path("liggghts"); }
std::string find_mpirun() { return on_path("mpirun"); }

RunOutcome run_liggghts(const RunRequest& r) {
  const fs::path dir(r.dir);
  const std::string exe = find_liggghts();
  if (exe.empty())
    throw LiggghtsError("liggghts is not on PATH (Debian package `liggghts`; scripts/install-deps.sh installs it)");
  if (!fs::exists(dir / r.input)) throw LiggghtsError((dir / r.input).string() + ": no such deck");
  std::string launcher;
  if (r.ranks > 1) {
    const std::string mpirun = find_mpirun();
    if (mpirun.empty()) throw LiggghtsError("mpirun is not on PATH (Debian package `openmpi-bin`)");
    // Yield when idle: on a shared or loaded machine busy-polling ranks run 3-4x slower.
    launcher = quote(mpirun) + " --allow-run-as-root --oversubscribe" +
               (r.yield_when_idle ? " --mca mpi_yield_when_idle 1" : "") + " -np " + std::to_string(r.ranks) + " ";
  }
  const std::string stdbuf = on_path("stdbuf");
  const std::string cmd = "cd " + quote(dir.string()) + " && " + (stdbuf.empty() ? "" : quote(stdbuf) + " -o0 -e0 ") +
                          launcher + quote(exe) + " -in " + quote(r.input) +
                          " -log log.liggghts -echo none > stdout.txt 2> stderr.txt";
  std::error_code ec;
  fs::remove(dir / "log.liggghts", ec);
  const auto t_start = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  RunOutcome out;
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out.log = (dir / "log.liggghts").string();
  const int code = status == -1 ? -1 : (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));

  const std::vector<fs::path> outputs = {dir / "stderr.txt", dir / "stdout.txt", dir / "log.liggghts"};
  const std::string error = first_error(outputs);
  bool complete = r.completion_marker.empty();
  if (!complete)
    for (const auto& line : read_lines(dir / "log.liggghts"))
      if (line.find(r.completion_marker) != std::string::npos && line.find("print") == std::string::npos)
        complete = true;
  if (code != 0 || !error.empty() || !complete) {
    std::ostringstream m;
    m << "LIGGGHTS failed in " << dir.string() << " (" << (r.ranks > 1 ? std::to_string(r.ranks) + " ranks, " : "")
      << "exit status " << code << ")";
    if (!error.empty()) m << ": " << error;
    else if (code == 0) m << ": the deck did not reach its end (no \"" << r.completion_marker << "\" in the log)";
    m << "\n  deck:   " << (dir / r.input).string() << "\n  log:    " << out.log
      << "\n  stdout: " << (dir / "stdout.txt").string() << "\n  stderr: " << (dir / "stderr.txt").string()
      << "\n  command: " << cmd << "\n  last lines of stderr:\n"
      << tail(dir / "stderr.txt", 6) << "  last lines of the log:\n"
      << tail(dir / "log.liggghts", 6);
    throw LiggghtsError(m.str());
  }
  out.runs = summarize_log(read_lines(dir / "log.liggghts")).runs;
  return out;
}

double RunOutcome::loop_time() const {
  double t = 0.0;
  for (const RunStats& r : runs) t += r.loop_time;
  return t;
}

std::uint64_t RunOutcome::steps() const {
  std::uint64_t n = 0;
  for (const RunStats& r : runs) n += r.steps;
  return n;
}

RunOutcome summarize_log(const std::vector<std::string>& lines) {
  RunOutcome out;
  // The value after `key` on a line that starts with it, or nothing.
  auto after = [](const std::string& line, const std::string& key) -> std::optional<double> {
    if (line.rfind(key, 0) != 0) return std::nullopt;
    std::istringstream ls(line.substr(key.size()));
    double v = 0;
    if (ls >> v) return v;
    return std::nullopt;
  };
  bool timed = false;  // the open block has its loop time
  auto block = [&]() -> RunStats& {
    if (out.runs.empty()) out.runs.emplace_back();
    return out.runs.back();
  };
  for (const auto& line : lines) {
    if (const auto v = after(line, "Memory usage per processor =")) {
      out.runs.emplace_back().memory_mbytes_per_rank = *v;
      timed = false;
    }
    if (const auto v = after(line, "Neighbor list builds =")) block().neighbor_builds = static_cast<std::uint64_t>(*v);
    if (const auto v = after(line, "Dangerous builds =")) block().dangerous_builds = static_cast<std::uint64_t>(*v);
    if (const auto v = after(line, "Ave neighs/atom =")) block().neighbors_per_atom = *v;
    // "Loop time of 2.1e-05 on 1 procs for 5 steps with 3 atoms"
    if (line.rfind("Loop time of ", 0) != 0) continue;
    std::istringstream ls(line.substr(13));
    double t = 0;
    std::string on, procs_word;
    long procs = 0;
    std::uint64_t steps = 0;
    ls >> t >> on >> procs >> procs_word;
    if (procs_word != "procs") continue;
    // "for N steps" (the MPI x OpenMP variant has a parenthesis before it)
    std::string w;
    while (ls >> w && w != "for") {}
    if (ls >> steps) {
      if (timed) out.runs.emplace_back();
      block().loop_time = t;
      block().steps = steps;
      timed = true;
    }
  }
  return out;
}

int Dump::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

std::vector<double> Dump::values(const std::string& name) const {
  const int c = column(name);
  if (c < 0) throw LiggghtsError("dump has no column " + name);
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[static_cast<std::size_t>(c)]);
  return v;
}

std::vector<Dump> read_dumps(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LiggghtsError(path + ": cannot open the LIGGGHTS dump");
  std::vector<Dump> dumps;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      dumps.emplace_back();
      if (!std::getline(in, line)) throw LiggghtsError(path + ": truncated dump");
      dumps.back().timestep = std::stoull(line);
      continue;
    }
    if (dumps.empty()) throw LiggghtsError(path + ": not a LIGGGHTS dump (no ITEM: TIMESTEP)");
    Dump& d = dumps.back();
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      std::getline(in, line);
      d.rows.reserve(std::stoull(line));
      continue;
    }
    if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      for (int k = 0; k < 3; ++k) std::getline(in, line);
      continue;
    }
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream ls(line.substr(11));
      std::string c;
      while (ls >> c) d.columns.push_back(c);
      continue;
    }
    std::istringstream ls(line);
    std::vector<double> row;
    row.reserve(d.columns.size());
    double x;
    while (ls >> x) row.push_back(x);
    if (row.empty()) continue;
    if (row.size() != d.columns.size())
      throw LiggghtsError(path + ": a dump line has " + std::to_string(row.size()) + " values for " +
                          std::to_string(d.columns.size()) + " columns: " + line);
    d.rows.push_back(std::move(row));
  }
  for (auto& d : dumps) {
    const int id = d.column("id");
    if (id >= 0)
      std::sort(d.rows.begin(), d.rows.end(), [id](const auto& a, const auto& b) { return a[id] < b[id]; });
  }
  if (dumps.empty()) throw LiggghtsError(path + ": empty LIGGGHTS dump");
  return dumps;
}

Dump read_dump(const std::string& path) { return read_dumps(path).front(); }

std::vector<vem::dem::Vec3> dump_positions(const Dump& d, const vem::dem::PeriodicBox& box) {
  const auto x = d.values("x"), y = d.values("y"), z = d.values("z");
  const auto l = box.edges();
  auto wrap = [](double v, double e) {
    double w = std::fmod(v, e);
    if (w < 0) w += e;
    if (w >= e) w = 0.0;
    return w;
  };
  std::vector<vem::dem::Vec3> p(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) p[i] = {wrap(x[i], l.x), wrap(y[i], l.y), wrap(z[i], l.z)};
  return p;
}

}  // namespace vem::liggghts
