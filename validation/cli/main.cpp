// vem: the Void Expansion Method, one binary with subcommands.
#include <string>
#include <vector>

#include "build_info.hpp"
#include "commands.hpp"
#include "validation_commands.hpp"

int main(int argc, char** argv) {
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App app{"vem: porous sphere packings by the Void Expansion Method (Schenker et al. 2009)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("vem ") + vem::build_version() + " (" +
                                        vem::build_commit() + ", " + vem::build_compiler() + ")");
  const std::vector<vem::cli::Command> commands = {
      vem::cli::register_run(app, command_line),
      vem::cli::register_study(app, command_line),
      vem::cli::register_campaign(app, command_line),
      vem::cli::register_bench(app, command_line),
      vem::cli::register_reproduce(app, command_line),
      vem::cli::register_crosscheck(app, command_line),
      vem::cli::register_error_vs_runtime(app, command_line),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (const auto& c : commands)
    if (c.sub->parsed()) return c.run();
  return 2;
}
