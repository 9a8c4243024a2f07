#pragma once
// pilcfd-sim subcommands. Each registers itself on the CLI11 app in main.cpp
// through an explicit table (no static self-registration); a later `run`
// subcommand adds one more entry.

#include <CLI/CLI.hpp>
#include <functional>

namespace pilcfd::sim_app {

// Adds the subcommand and returns the action to run when it was chosen.
using CommandAction = std::function<int()>;
CommandAction add_trim_command(CLI::App& app);
CommandAction add_linearize_command(CLI::App& app);
CommandAction add_bench_command(CLI::App& app);
CommandAction add_run_command(CLI::App& app);  // run_command.cpp

}  // namespace pilcfd::sim_app
