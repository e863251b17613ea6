// Subcommands of the `ringguard` CLI. Each add_* registers its options on `app` and the
// action that runs when the subcommand is chosen; the action returns the process exit code
// through `exit_code`.
#pragma once

#include <CLI/CLI.hpp>

namespace ringguard::cli {

void add_kinematics(CLI::App& app, int& exit_code);
void add_contact(CLI::App& app, int& exit_code);
void add_section(CLI::App& app, int& exit_code);
void add_cycle(CLI::App& app, int& exit_code);
void add_thermal(CLI::App& app, int& exit_code);
void add_plot(CLI::App& app, int& exit_code);
void add_tables(CLI::App& app, int& exit_code);
void add_inspect(CLI::App& app, int& exit_code);
void add_validate(CLI::App& app, int& exit_code);
void add_replay(CLI::App& app, int& exit_code);
void add_monitor(CLI::App& app, int& exit_code);
void add_sim(CLI::App& app, int& exit_code);

}  // namespace ringguard::cli
