#pragma once
// The validation-level subcommands of `vem` (they see the studies, the analysis and LIGGGHTS).
#include "commands.hpp"

namespace vem::cli {

Command register_study(CLI::App& app, const std::string& command_line);
Command register_campaign(CLI::App& app, const std::string& command_line);
Command register_bench(CLI::App& app, const std::string& command_line);
Command register_reproduce(CLI::App& app, const std::string& command_line);
Command register_crosscheck(CLI::App& app, const std::string& command_line);
Command register_error_vs_runtime(CLI::App& app, const std::string& command_line);

}  // namespace vem::cli
