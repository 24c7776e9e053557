#pragma once
// Each subcommand of `vem` registers itself on the app; main runs the one that was chosen.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace vem::cli {

struct Command {
  CLI::App* sub = nullptr;
  std::function<int()> run;  // exit code
};

Command register_run(CLI::App& app, const std::string& command_line);

}  // namespace vem::cli
