// pilcfd-sim run: the command line. Flies scenarios headless (autopilot),
// piloted or coupled to the CFD, each through the flight executive of
// flight_node.hpp (its step order, pacing, DDS links and outputs), then
// renders the plots (plots.hpp). Everything is checked before anything is flown.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "flight_node.hpp"
#include "plots.hpp"
#include "pilcfd/common/config.hpp"
#include "pilcfd/common/units.hpp"
#include "pilcfd/net/clock.hpp"
#include "trim_sweep_output.hpp"

namespace pilcfd::sim_app {

namespace u = pilcfd::units;

namespace {

struct RunOptions {
  std::vector<std::string> scenarios;
  std::string out;
  std::string pace = "lockstep";
  bool plots = false;
  std::optional<double> rotor_height_over_R;
  FlyOptions fly;
};

int sweep(const scenario::Scenario& sc, const std::filesystem::path& dir) {
  net::SteadyClock wall;
  auto t0 = wall.now();
  auto points = scenario::run_trim_sweep(sc);
  auto j = scenario::write_trim_sweep(sc, points, dir, std::chrono::duration<double>(wall.now() - t0).count());
  std::cout << "pilcfd-sim: " << sc.name << ": " << (j["passed"].get<bool>() ? "PASSED" : "FAILED") << "  "
            << points.size() << " trims, power bucket at " << j["power_bucket_speed_kt"].get<double>() << " kt  -> "
            << dir.string() << "\n";
  for (const auto& p : points) {
    std::printf("    %5.1f kt  %s  collective %5.1f %%  pitch %5.2f deg  roll %5.2f deg  power %6.0f hp\n", p.speed_kt,
                p.trim.converged ? "trimmed" : "NOT CONVERGED", p.trim.controls.collective,
                u::rad_to_deg(p.trim.pitch_rad), u::rad_to_deg(p.trim.roll_rad), u::W_to_hp(p.trim.total_power_W));
  }
  return j["passed"].get<bool>() ? 0 : 1;
}

}  // namespace

CommandAction add_run_command(CLI::App& app) {
  auto* sub = app.add_subcommand("run", "fly scenarios (autopilot or piloted) and write timeseries.csv and summary.json");
  auto opt = std::make_shared<RunOptions>();
  sub->add_option("scenario", opt->scenarios, "scenario TOML file(s); several are flown in turn and overlaid in the plots")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", opt->out, "run folder (default runs/<scenario name>; with several scenarios, a parent folder)");
  sub->add_option("--pace", opt->pace, "lockstep | realtime | scaled:F");
  sub->add_flag("--plots", opt->plots,
                "render PNG plots (positions, attitudes, controls, thrust) with /usr/bin/python3 and matplotlib "
                "(skipped, with the reason, where they are missing)");
  sub->add_option("--pilot-timeout-s", opt->fly.pilot_timeout_s, "PilotInput older than this is a lost inceptor")
      ->check(CLI::Range(0.02, 5.0));
  sub->add_option("--rotor-height-over-R", opt->rotor_height_over_R,
                  "start with the main-rotor hub this many radii above the ground (overrides initial.height_ft; "
                  "the scenario needs a ground)")
      ->check(CLI::Range(0.3, 20.0));
  sub->add_option("--cfd-startup-timeout-s", opt->fly.cfd_startup_timeout_s,
                  "coupled: the CFD bridge must match and answer the first exchange within this")
      ->check(CLI::Range(1.0, 3600.0));
  return [opt]() {
    // Everything is checked before anything is flown or written.
    scenario::Pace pace;
    try {
      pace = scenario::parse_pace(opt->pace);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--pace: ") + e.what());
    }
    std::vector<scenario::Scenario> scenarios;
    for (const auto& f : opt->scenarios) {
      scenarios.push_back(scenario::load_scenario(f));
      scenario::apply_run_choices(scenarios.back(), {pace.paced(), opt->rotor_height_over_R});
    }
    std::vector<std::filesystem::path> dirs;
    for (const auto& sc : scenarios) {
      std::filesystem::path base = opt->out.empty() ? std::filesystem::path("runs") : std::filesystem::path(opt->out);
      dirs.push_back(scenarios.size() == 1 && !opt->out.empty() ? base : base / sc.name);
    }
    int rc = 0;
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      rc = std::max(rc, scenarios[i].sweep_speeds_mps.empty() ? fly(scenarios[i], dirs[i], pace, opt->fly)
                                                              : sweep(scenarios[i], dirs[i]));
    }
    bool flights = std::any_of(scenarios.begin(), scenarios.end(),
                               [](const scenario::Scenario& s) { return s.sweep_speeds_mps.empty(); });
    if (opt->plots && flights) {
      std::vector<std::filesystem::path> runs;
      for (std::size_t i = 0; i < dirs.size(); ++i) {
        if (scenarios[i].sweep_speeds_mps.empty()) runs.push_back(dirs[i]);
      }
      const PlotOutcome plots = render_plots(scenarios.size() == 1 ? dirs[0] : dirs[0].parent_path(), runs);
      if (plots.kind == PlotOutcome::skipped) {
        std::cout << "pilcfd-sim: plots skipped: " << plots.detail << "\n";
      } else if (plots.kind == PlotOutcome::failed) {
        std::cerr << "pilcfd-sim: plotting failed: " << plots.detail << "\n";
        rc = std::max(rc, 5);
      }
    }
    return rc;
  };
}

}  // namespace pilcfd::sim_app
