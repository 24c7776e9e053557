// `vem run SCENE.json -o DIR`: one VEM run from a scene file; `vem run --resume DIR` continues one.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "build_info.hpp"
#include "commands.hpp"
#include "protocol.hpp"
#include "scene_json.hpp"

namespace vem::cli {

namespace {

struct RunArgs {
  std::string scene;
  std::string out;
  std::string resume;
  bool force = false;
  bool quiet = false;
  int threads = 0;
};

std::string duration(double s) {
  char b[32];
  if (s < 0) return "?";
  // Rounded once, then split: 179.6 s is 3m00s, not 2m60s.
  const long t = std::lround(s), m = std::lround(s / 60);
  if (t < 120) std::snprintf(b, sizeof b, "%lds", t);
  else if (t < 7200) std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(b, sizeof b, "%ldh%02ldm", m / 60, m % 60);
  return b;
}

int run(const RunArgs& a, const std::string& command_line) {
  try {
    std::string dir = a.out, scene_file = a.scene;
    const bool resume = !a.resume.empty();
    if (resume) {
      if (!dir.empty() && dir != a.resume) throw vem::protocol::InputError("--resume DIR and -o DIR name different folders");
      dir = a.resume;
      if (scene_file.empty()) scene_file = (std::filesystem::path(dir) / "scene.json").string();
    }
    if (scene_file.empty()) throw vem::protocol::InputError("vem run: a scene file is required (or --resume DIR)");
    if (dir.empty()) throw vem::protocol::InputError("vem run: an output folder is required (-o DIR)");
    const auto parsed = vem::protocol::load_scene(scene_file);
    for (const auto& w : parsed.warnings) std::cerr << "warning: " << w << "\n";

    int threads = a.threads;
#ifdef _OPENMP
    if (threads <= 0) threads = omp_get_max_threads();
    omp_set_num_threads(threads);
#else
    threads = 1;
#endif
    const bool tty = ::isatty(STDERR_FILENO);
    vem::protocol::RunOptions opt;
    opt.dir = dir;
    opt.resume = resume;
    opt.force = a.force;
    opt.threads = threads;
    opt.scene_file = scene_file;
    opt.command_line = command_line;
    opt.build = {build_commit(), build_version(), build_compiler()};
    opt.warnings = parsed.warnings;
    if (!a.quiet) {
      opt.log = [tty](const std::string& m) { std::cerr << (tty ? "\r\033[K" : "") << m << "\n"; };
      opt.progress = [tty](const vem::protocol::Progress& p) {
        char line[200];
        if (p.phase == "growth")
          std::snprintf(line, sizeof line, "growth step %d%s", p.step, p.cap_hit ? " (cap hit)" : "");
        else
          std::snprintf(line, sizeof line, "cycle %4d  q %.4f  CN %.3f  %.3g particle-steps/s  ETA %s%s", p.step,
                        p.q, p.cn, p.steps_per_second, duration(p.eta_seconds).c_str(),
                        p.cap_hit ? "  (cap hit)" : "");
        if (tty) std::cerr << "\r\033[K" << line << std::flush;
        else if (p.phase == "growth" || p.step % 10 == 0) std::cerr << line << "\n";
      };
    }
    const auto res = vem::protocol::run_scene(parsed.scene, opt);
    if (tty && !a.quiet) std::cerr << "\r\033[K";
    const auto& s = parsed.scene;
    const double n = static_cast<double>(s.voids.count) / static_cast<double>(s.structural.count);
    std::printf("vem run: %s\n", dir.c_str());
    std::printf("  %zu cycles, q %.4f .. %.4f, stop: %s\n", res.curve.size(), res.curve.front().q,
                res.curve.back().q, res.stop_reason.c_str());
    std::size_t capped = 0;
    for (const auto& r : res.curve) capped += r.cap_hit ? 1 : 0;
    if (capped) std::printf("  %zu cycles hit the relaxation cap (flagged in curve.csv)\n", capped);
    if (res.inflection.found) {
      const double q = res.inflection.q_i;
      std::printf("  inflection (quick estimate): q_i %.3f, q_i n^(1/3) %.3f, CN_i %.2f, dCN/dq|_i %.1f, Phi_T,i %.3f\n",
                  q, q * std::cbrt(n), res.inflection.cn_i, res.inflection.slope,
                  s.structural.volume_fraction * (1 + q * q * q * n));
    } else {
      std::printf("  inflection: not found (curve too short)\n");
    }
    std::printf("  %llu steps, wall time %s, %d thread%s%s\n", static_cast<unsigned long long>(res.total_steps),
                duration(res.wall_time).c_str(), threads, threads == 1 ? "" : "s", res.resumed ? ", resumed" : "");
    if (res.list_builds > 0)
      std::printf("  %llu neighbour-list builds in %llu steps (one per %.1f steps)\n",
                  static_cast<unsigned long long>(res.list_builds), static_cast<unsigned long long>(res.invocation_steps),
                  static_cast<double>(res.invocation_steps) / static_cast<double>(res.list_builds));
    return 0;
  } catch (const vem::protocol::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const vem::protocol::RunFailure& e) {
    std::cerr << "\nrun stopped: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "\nerror: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

Command register_run(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand("run", "Run one VEM scene: growth, void expansion, CN(q)");
  sub->add_option("scene", args->scene, "Scene file (JSON)");
  sub->add_option("-o,--out", args->out, "Run folder (curve.csv, run.json, snapshots/, checkpoint.bin)");
  sub->add_option("--resume", args->resume, "Continue the unfinished run in this folder from its checkpoint");
  sub->add_flag("--force", args->force, "Overwrite a finished or unfinished run in the folder");
  sub->add_option("-j,--threads", args->threads, "OpenMP threads (default: all)")->check(CLI::NonNegativeNumber);
  sub->add_flag("-q,--quiet", args->quiet, "No progress output");
  return {sub, [args, command_line] { return run(*args, command_line); }};
}

}  // namespace vem::cli
