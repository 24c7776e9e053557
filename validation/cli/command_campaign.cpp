// `vem campaign save|restore STUDY.json... [--preset paper]`: carries a campaign's case runs
// between machines as a folder that can be committed (finished runs' curves, unfinished runs'
// checkpoints), so a multi-session study survives the machine it ran on.
#include <cstdio>
#include <memory>

#include "campaign.hpp"
#include "cli_support.hpp"
#include "validation_commands.hpp"

namespace vem::cli {

namespace {

struct CampaignArgs {
  std::vector<std::string> studies;
  std::string preset = "paper";
  std::string cache = "runs/cases";
  std::string folder = "results/paper/campaign";
  double max_mb = 8.0;
};

std::vector<vem::studies::Case> all_cases(const CampaignArgs& a) {
  std::vector<vem::studies::Case> cases;
  for (const auto& s : a.studies) {
    auto c = vem::studies::expand_cases(vem::studies::load_study(s), a.preset);
    cases.insert(cases.end(), c.begin(), c.end());
  }
  return cases;
}

void print(const vem::studies::CarryResult& r, const char* verb, const std::string& where) {
  double mb = 0.0;
  for (const auto& c : r.carried) {
    const bool done = c.state == vem::studies::CarriedCase::State::finished;
    std::printf("  %s %-44s %s, %llu cycles, %.2f MB\n", verb, c.label.c_str(), done ? "finished" : "to resume",
                static_cast<unsigned long long>(c.curve_rows), c.bytes / 1e6);
    mb += c.bytes / 1e6;
  }
  for (const auto& c : r.skipped) std::printf("  skipped %-41s %s\n", c.label.c_str(), c.note.c_str());
  for (const auto& l : r.absent) std::printf("  absent  %-41s no case folder in %s\n", l.c_str(), where.c_str());
  std::printf("%zu case(s) %s (%.2f MB), %zu skipped, %zu absent\n", r.carried.size(), verb, mb, r.skipped.size(),
              r.absent.size());
}

}  // namespace

Command register_campaign(CLI::App& app, const std::string& /*command_line*/) {
  auto args = std::make_shared<CampaignArgs>();
  CLI::App* sub = app.add_subcommand(
      "campaign", "Carry a long campaign's case runs between machines (a folder that can be committed)");
  sub->require_subcommand(1);
  auto common = [&](CLI::App* s) {
    s->add_option("studies", args->studies, "Study files (studies/figN.json)")->required();
    s->add_option("--preset", args->preset, "Preset: ci or paper")->capture_default_str();
    s->add_option("--cache", args->cache, "Folder of cached case runs")->capture_default_str();
  };
  CLI::App* save = sub->add_subcommand(
      "save", "Copy the studies' finished runs (curves) and unfinished ones (checkpoints) out of the cache");
  common(save);
  save->add_option("--into", args->folder, "Folder to carry them in")->capture_default_str();
  save->add_option("--max-mb", args->max_mb, "Largest file carried, MB")->capture_default_str()->check(
      CLI::PositiveNumber);
  CLI::App* restore = sub->add_subcommand(
      "restore", "Copy carried runs into the cache, unless it holds them finished or further along");
  common(restore);
  restore->add_option("--from", args->folder, "Folder they were carried in")->capture_default_str();
  return {sub, [args, save] {
            return guarded([&] {
              const auto cases = all_cases(*args);
              if (save->parsed()) {
                const auto r = vem::studies::save_campaign(cases, args->cache, args->folder,
                                                           static_cast<std::uintmax_t>(args->max_mb * 1e6));
                print(r, "saved", args->cache);
              } else {
                print(vem::studies::restore_campaign(cases, args->folder, args->cache), "restored", args->folder);
              }
              return 0;
            });
          }};
}

}  // namespace vem::cli
