// ringguard — the tribology engineer's command-line tool.
#include <cstdio>

#include "commands.hpp"
#include "ringguard/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "ringguard — piston-ring / bore tribology tools for the sapphire-bore optical "
      "engine guard.\nRun `ringguard <command> --help` for a command's options."};
  app.set_version_flag("--version", std::string("ringguard ") + ringguard::kVersion);
  app.require_subcommand(1);
  int exit_code = 0;
  ringguard::cli::add_kinematics(app, exit_code);
  ringguard::cli::add_contact(app, exit_code);
  ringguard::cli::add_section(app, exit_code);
  ringguard::cli::add_cycle(app, exit_code);
  ringguard::cli::add_thermal(app, exit_code);
  ringguard::cli::add_validate(app, exit_code);
  ringguard::cli::add_plot(app, exit_code);
  ringguard::cli::add_tables(app, exit_code);
  ringguard::cli::add_inspect(app, exit_code);
  ringguard::cli::add_replay(app, exit_code);
  ringguard::cli::add_monitor(app, exit_code);
  ringguard::cli::add_sim(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message; every command documents exit code 2 for bad options.
    return app.exit(e) == 0 ? 0 : 2;
  }
  return exit_code;
}
