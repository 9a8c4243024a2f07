// pilcfd-sim: the flight-dynamics host. Thin: parses the command line and
// calls the fdm library; every subcommand validates its inputs before work
// (a refused command line exits 2: pilcfd::cli).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "pilcfd/common/cli.hpp"
#include "pilcfd/net/clock.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pilcfd-sim: UH-60A flight-dynamics host (trim, linearisation, benchmark, scenario runs)"};
  app.require_subcommand(1);
  // The explicit command table.
  std::vector<std::pair<CLI::App*, pilcfd::sim_app::CommandAction>> commands;
  const auto add = [&](pilcfd::sim_app::CommandAction (*adder)(CLI::App&)) {
    const auto before = app.get_subcommands({}).size();
    auto action = adder(app);
    commands.emplace_back(app.get_subcommands({}).at(before), std::move(action));
  };
  add(&pilcfd::sim_app::add_trim_command);
  add(&pilcfd::sim_app::add_linearize_command);
  add(&pilcfd::sim_app::add_bench_command);
  add(&pilcfd::sim_app::add_run_command);
  int rc = 0;
  if (!pilcfd::cli::parse(app, argc, argv, rc)) return rc;  // a refused command line: 2; --help: 0
  try {
    pilcfd::net::injected_clock_offset();  // a bad PILCFD_CLOCK_OFFSET_NS is refused before any work
    for (auto& [sub, action] : commands) {
      if (sub->parsed()) {
        return action();
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "pilcfd-sim: " << e.what() << "\n";
    return pilcfd::cli::k_bad_input;
  }
  return 1;
}
