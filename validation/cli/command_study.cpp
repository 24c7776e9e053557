// `vem study STUDY.json [--preset ci|paper]`: runs a study's cases (cached, across the cores) and
// prints each case's quick inflection estimate.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "build_info.hpp"
#include "case_runner.hpp"
#include "inflection_estimate.hpp"
#include "json_reader.hpp"
#include "cli_support.hpp"
#include "validation_commands.hpp"

namespace vem::cli {

namespace {

struct StudyArgs {
  std::string study;
  std::string preset = "ci";
  std::string cache = "runs/cases";
  int jobs = 0;
};


int run(const StudyArgs& a) {
  return guarded([&] {
    const auto study = vem::studies::load_study(a.study);
    const auto cases = vem::studies::expand_cases(study, a.preset);
    if (cases.empty()) {
      std::printf("%s reuses the runs of other figures; nothing to run on its own\n", study.figure.c_str());
      return 0;
    }
    const auto o = runner_options(a.cache, a.jobs, false);
    const auto results = vem::studies::run_cases(cases, o);
    std::printf("%s (%s preset): %s\n", study.figure.c_str(), a.preset.c_str(), study.caption.c_str());
    for (const auto& r : results) {
      std::vector<double> q, cn;
      for (const auto& row : r.curve) {
        q.push_back(row.q);
        cn.push_back(row.cn);
      }
      const auto inf = vem::protocol::estimate_inflection(q, cn);
      const auto& s = r.c.scene;
      const double n = static_cast<double>(s.voids.count) / static_cast<double>(s.structural.count);
      if (inf.found)
        std::printf("  %-48s q_i %.3f  q_i n^1/3 %.3f  CN_i %.2f  slope %.1f  Phi_T,i %.3f  (%s%.0fs)\n",
                    r.c.label.c_str(), inf.q_i, inf.q_i * std::cbrt(n), inf.cn_i, inf.slope,
                    s.structural.volume_fraction * (1 + std::pow(inf.q_i, 3) * n), r.cached ? "cached, " : "",
                    r.wall_time);
      else
        std::printf("  %-48s no inflection found (%zu rows)\n", r.c.label.c_str(), r.curve.size());
    }
    return 0;
  });
}

}  // namespace

Command register_study(CLI::App& app, const std::string& /*command_line*/) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* sub = app.add_subcommand("study", "Run a study's cases (cached by scene and engine build) across the cores");
  sub->add_option("study", args->study, "Study file (studies/figN.json)")->required();
  sub->add_option("--preset", args->preset, "Preset: ci or paper")->capture_default_str();
  sub->add_option("--cache", args->cache, "Folder of cached case runs")->capture_default_str();
  sub->add_option("-J,--jobs", args->jobs, "Cases at once (default: the number of cores)");
  return {sub, [args] { return run(*args); }};
}

}  // namespace vem::cli
