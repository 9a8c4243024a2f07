// pilcfd: one command for the local topology of a scenario (docs/launcher.md).
//
//   pilcfd run SCENARIO [--out DIR] [--ranks N] [--pace P] [--monitor] [--no-plots]
//
// Checks the whole scenario (flight and CFD sections) before it starts
// anything; then starts the CFD side (a coupled scenario: `mpirun -np 1
// pilcfd-cfd-bridge : -np N pilcfd-cfd-solver`), the flight model
// (pilcfd-sim run) and, with --monitor, pilcfd-monitor; waits for the
// scenario to end or for Ctrl-C / SIGTERM; stops and reaps every child in
// every case, also when one of them dies; and leaves the run folder: the
// sim's timeseries.csv, summary.json (with every process's CPU seconds and
// the CFD's figures merged in) and plots, the CFD's log, cfd_bridge.json and
// slices under cfd/, monitor.json, and one log per process.
//
// A one-way scenario ([coupling] mode = "oneway") starts no CFD: it flies
// on its airwake database, which the launcher first makes, when it is
// missing, by running the scenario's airwake_case with pilcfd-cfd-solver.
//
// A power sweep scenario ([power_sweep]) flies an OGE reference and the
// same ground-effect hover at several rotor heights, each a coupled run as
// above, and writes one summary.json with P_IGE / P_OGE at constant thrust.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "config/case_config.hpp"
#include "children.hpp"
#include "coupling/airwake_inflow.hpp"
#include "pace.hpp"
#include "pilcfd/common/config.hpp"
#include "scenario.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

namespace pilcfd::launcher {
namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) { g_signal.store(sig); }

void install_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

struct Options {
  std::string scenario;
  std::string out;
  std::optional<int> ranks;
  std::optional<std::string> pace;
  bool monitor = false;
  bool plots = true;
  std::string cfd_command;  // replaces the local mpirun line (a lab's cluster)
  double shutdown_grace_s = 20.0;
};

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return json();
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return json();
  }
}

void write_json_atomically(const fs::path& p, const json& j) {
  const fs::path tmp = p.string() + ".partial";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, p);
}

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> w;
  for (std::string x; is >> x;) w.push_back(x);
  return w;
}

// One coupled (or uncoupled) run of one scenario into `dir`.
struct RunResult {
  int sim_status = -1;
  int cfd_status = 0;
  json summary;
};

RunResult run_one(const fs::path& scenario_file, const scenario::Scenario& sc, const fs::path& dir,
                  const scenario::Pace& pace, int ranks, const Options& opt,
                  const std::vector<std::string>& sim_extra_args) {
  fs::create_directories(dir);
  const bool coupled = sc.coupling.mode == scenario::CouplingMode::full;
#ifndef PILCFD_BRIDGE_EXE
  if (coupled && opt.cfd_command.empty()) {
    throw std::runtime_error("this build has no pilcfd-cfd-bridge: a coupled run needs --cfd-command");
  }
#define PILCFD_BRIDGE_EXE ""
#endif
#ifndef PILCFD_MONITOR_EXE
  if (opt.monitor) throw std::runtime_error("this build has no pilcfd-monitor: --monitor is not available");
#define PILCFD_MONITOR_EXE ""
#endif
  std::unique_ptr<Child> cfd, sim, monitor;
  std::vector<std::string> root_env = {"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"};
  if (coupled) {
    fs::create_directories(dir / "cfd");
    std::vector<std::string> cmd;
    if (!opt.cfd_command.empty()) {
      cmd = split_words(opt.cfd_command);
      cmd.push_back("--case");
      cmd.push_back(scenario_file.string());
      cmd.push_back("--out");
      cmd.push_back((dir / "cfd").string());
    } else {
      cmd = {"mpirun", "--oversubscribe", "-np", "1", PILCFD_BRIDGE_EXE, "--case", scenario_file.string(), "--out",
             (dir / "cfd").string(), ":", "-np", std::to_string(ranks), PILCFD_SOLVER_EXE, "--case",
             scenario_file.string(), "--out", (dir / "cfd").string()};
    }
    cfd = std::make_unique<Child>("cfd", cmd, dir / "cfd" / "cfd.log", std::string("  [cfd] "), root_env);
  }
  // The monitor before the sim, so it sees the flight from its first state.
  if (opt.monitor) {
    monitor = std::make_unique<Child>(
        "monitor",
        std::vector<std::string>{PILCFD_MONITOR_EXE, "--quiet", "--exit-on-end", "--json-summary",
                                 (dir / "monitor.json").string(), "--cfd-slices", (dir / "cfd" / "slices").string()},
        dir / "monitor.log", std::nullopt);
  }
  std::vector<std::string> sim_cmd = {PILCFD_SIM_EXE, "run", scenario_file.string(), "--pace", pace.text, "--out",
                                      dir.string()};
  if (opt.plots) sim_cmd.push_back("--plots");
  for (const auto& a : sim_extra_args) sim_cmd.push_back(a);
  sim = std::make_unique<Child>("sim", sim_cmd, dir / "sim.log", std::string("  [sim] "));
  std::vector<Child*> all = {cfd.get(), sim.get(), monitor.get()};

  // Wait for the flight to end (or a signal); the CFD bridge ends on the
  // sim's CMD_STOP, the monitor on PHASE_ENDED; whoever is left after the
  // grace period is stopped: SIGTERM, then SIGKILL.
  bool forwarded = false;
  bool cfd_reported = false;
  std::optional<std::chrono::steady_clock::time_point> stop_at;
  for (;;) {
    pump_all(all, 200ms);
    if (g_signal.load() != 0 && !forwarded) {
      std::cerr << "pilcfd: signal " << g_signal.load() << ": stopping the run\n";
      sim->signal_group(SIGTERM);
      forwarded = true;
    }
    if (cfd && cfd->ended() && cfd->status() != 0 && !cfd_reported && !sim->ended()) {
      std::cerr << "pilcfd: the CFD side failed (" << cfd->status_text()
                << "); the flight model falls back to its own inflow after its timeout\n";
      cfd_reported = true;
    }
    const bool others_running = (cfd && !cfd->ended()) || (monitor && !monitor->ended());
    if (sim->ended() && !others_running) break;
    if (sim->ended() && !stop_at) stop_at = std::chrono::steady_clock::now();
    if (stop_at) {
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - *stop_at).count();
      const int sig = waited > opt.shutdown_grace_s + 10.0 ? SIGKILL : waited > opt.shutdown_grace_s ? SIGTERM : 0;
      if (sig != 0) {
        for (Child* c : all) {
          if (c != nullptr && !c->ended()) c->signal_group(sig);
        }
      }
    }
  }

  RunResult r;
  r.sim_status = sim->status();
  r.cfd_status = cfd ? cfd->status() : 0;
  json summary = read_json(dir / "summary.json");
  if (summary.is_null()) {
    summary = {{"scenario", {{"name", sc.name}, {"file", scenario_file.string()}}},
               {"passed", false},
               {"error", "pilcfd-sim ended (" + sim->status_text() + ") without a summary; see sim.log"}};
  }
  json cpu = summary.contains("process_cpu_s") ? summary["process_cpu_s"] : json::object();
  json launcher = {{"sim", {{"status", sim->status_text()}, {"cpu_s", sim->cpu_s()}}}};
  if (cfd) {
    const json bridge = read_json(dir / "cfd" / "cfd_bridge.json");
    if (bridge.is_object()) {
      if (bridge.contains("process_cpu_s") && bridge["process_cpu_s"].is_object()) {
        const json& bridge_cpu = bridge["process_cpu_s"];
        for (auto it = bridge_cpu.begin(); it != bridge_cpu.end(); ++it) cpu[it.key()] = it.value();
      }
      if (bridge.contains("cfd_real_time_factor")) summary["cfd_real_time_factor"] = bridge["cfd_real_time_factor"];
      summary["cfd_bridge"] = bridge;
    } else {
      summary["cfd_bridge"] = "no cfd_bridge.json (the CFD side did not end cleanly; see cfd/cfd.log)";
    }
    launcher["cfd"] = {{"status", cfd->status_text()}, {"cpu_s_with_ranks", cfd->cpu_s()}};
    if (cfd->status() != 0) summary["cfd_failed"] = "the CFD side ended with " + cfd->status_text();
  }
  if (monitor) {
    launcher["monitor"] = {{"status", monitor->status_text()}, {"cpu_s", monitor->cpu_s()}};
    cpu["pilcfd-monitor"] = monitor->cpu_s();
  }
  summary["process_cpu_s"] = cpu;
  summary["launcher"] = launcher;
  write_json_atomically(dir / "summary.json", summary);
  r.summary = summary;
  return r;
}

// A one-way scenario's airwake database, when it is not there: runs the
// CFD case that writes it (airwake_case, standalone, `ranks` ranks) into a
// scratch folder next to it and renames the file into place only when the
// run succeeded, so a half-made database never takes its name. The CFD's
// log is left beside it (FILE.log).
void make_airwake(const scenario::Scenario& sc, int ranks) {
  const scenario::AirwakeSettings& a = sc.coupling.airwake;
  const cfd::CaseConfig c = cfd::load_case(a.make_case);
  if (!c.output.airwake.enabled) {
    throw std::runtime_error(a.make_case.string() + ": has no [cfd.output.airwake]; it cannot make " + a.file.string() +
                             " (coupling.airwake_case of " + sc.file.string() + ")");
  }
  const fs::path scratch = a.file.string() + ".making";
  const fs::path log = a.file.string() + ".log";
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  std::cout << "pilcfd: " << sc.name << ": " << a.file.string() << " is missing; making it with " << ranks
            << " solver rank(s) from " << a.make_case.string() << " (log " << log.string() << ")\n";
  Child cfd("airwake", {"mpirun", "--oversubscribe", "-np", std::to_string(ranks), PILCFD_SOLVER_EXE, "--case",
                        a.make_case.string(), "--out", scratch.string()},
            scratch / "cfd.log", std::string("  [airwake cfd] "),
            {"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"});
  bool forwarded = false;
  while (!cfd.ended()) {
    pump_all({&cfd}, 200ms);
    if (g_signal.load() != 0 && !forwarded) {
      cfd.signal_group(SIGTERM);
      forwarded = true;
    }
  }
  fs::rename(scratch / "cfd.log", log);
  const fs::path made = scratch / "airwake.h5";
  if (cfd.status() != 0 || !fs::is_regular_file(made)) {
    fs::remove_all(scratch);
    throw std::runtime_error("the CFD run that makes " + a.file.string() + " failed (" + cfd.status_text() +
                             "); see " + log.string());
  }
  fs::rename(made, a.file);
  fs::remove_all(scratch);
  std::cout << "pilcfd: " << sc.name << ": made " << a.file.string() << " (" << fs::file_size(a.file) << " bytes, CFD "
            << cfd.cpu_s() << " CPU s)\n";
}

void print_monitor(const fs::path& file) {
  const json m = read_json(file);
  if (!m.is_object()) return;
  auto ms = [&](const char* key, const char* q) {
    const json& v = m.contains(key) && m[key].contains(q) ? m[key][q] : json();
    return v.is_number() ? std::to_string(v.get<double>()).substr(0, 6) + " ms" : std::string("n/a");
  };
  std::cout << "pilcfd: monitor (" << file.string() << "): RotorSources -> FlowSamples round trip p50 "
            << ms("exchange_round_trip_ms", "p50") << ", p99 " << ms("exchange_round_trip_ms", "p99")
            << "; pilot latency p99 " << ms("pilot_latency_ms", "p99") << "; deadline misses "
            << m.value("fdm_deadline_misses", json()).dump() << "; sequence gaps " << m.value("sequence_gaps", json()).dump()
            << "; rejected samples " << m.value("rejected_samples", json()).dump() << "\n";
}

void print_cpu(const json& summary) {
  if (!summary.contains("process_cpu_s")) return;
  std::cout << "pilcfd: CPU seconds per process:";
  for (auto& [k, v] : summary["process_cpu_s"].items()) {
    if (v.is_number()) std::cout << "  " << k << " " << v.get<double>();
  }
  std::cout << "\n";
}

int run_command(const Options& opt) {
  // Everything is checked before anything starts.
  const fs::path file = fs::absolute(opt.scenario);
  const std::optional<PowerSweep> sweep = load_power_sweep(file);
  const fs::path flight_file = sweep ? sweep->ige_file : file;
  scenario::LoadOptions lenient;
  lenient.airwake_may_be_missing = true;  // made below, from its airwake_case
  scenario::Scenario sc = scenario::load_scenario(flight_file, lenient);
  std::optional<scenario::Scenario> oge;
  if (sweep) oge = scenario::load_scenario(sweep->oge_file);
  for (const scenario::Scenario* s : {&sc, oge ? &*oge : nullptr}) {
    if (s != nullptr && s->coupling.mode == scenario::CouplingMode::full) cfd::load_case(s->file);
  }
  const scenario::Pace pace = scenario::parse_pace(opt.pace ? *opt.pace : sc.coupling.pace);
  const int ranks = opt.ranks ? *opt.ranks : sc.coupling.ranks;
  const std::string name = sweep ? sweep->name : sc.name;
  install_signals();
  if (sc.coupling.mode == scenario::CouplingMode::oneway) {
    // One-way: no CFD during the flight; its database must be there (made
    // now if missing) and good before the sim starts.
    if (sc.coupling.airwake.missing) make_airwake(sc, ranks);
    if (g_signal.load() != 0) return 130;
    coupling::airwake_placement_for(sc, coupling::AirwakeDatabase::open(sc.coupling.airwake.file));
  }
  const fs::path dir = opt.out.empty() ? fs::path("runs") / name : fs::path(opt.out);
  if (!sweep) {
    const char* mode = sc.coupling.mode == scenario::CouplingMode::full     ? "coupled"
                       : sc.coupling.mode == scenario::CouplingMode::oneway ? "one-way on its airwake database"
                                                                            : "uncoupled";
    std::cout << "pilcfd: " << sc.name << ": " << mode
              << ", pace " << pace.text << (sc.coupling.mode == scenario::CouplingMode::full
                                                ? ", " + std::to_string(ranks) + " solver ranks"
                                                : std::string())
              << " -> " << dir.string() << "\n";
    const RunResult r = run_one(file, sc, dir, pace, ranks, opt, {});
    print_cpu(r.summary);
    if (opt.monitor) print_monitor(dir / "monitor.json");
    if (g_signal.load() != 0) return 130;
    if (r.sim_status == 0 && r.cfd_status != 0) return 6;
    return r.sim_status;
  }
  // Power sweep: the OGE reference first, then each height.
  std::cout << "pilcfd: " << name << ": OGE reference and " << sweep->rotor_heights_over_R.size()
            << " rotor heights, pace " << pace.text << " -> " << dir.string() << "\n";
  std::vector<SweepPoint> points;
  const RunResult ref = run_one(sweep->oge_file, *oge, dir / "oge", pace, ranks, opt, {});
  int rc = ref.sim_status;
  for (double z : sweep->rotor_heights_over_R) {
    if (g_signal.load() != 0) break;
    std::ostringstream tag;
    tag << "z_" << z << "R";
    std::ostringstream zs;
    zs << z;
    const RunResult r = run_one(flight_file, sc, dir / tag.str(), pace, ranks, opt, {"--rotor-height-over-R", zs.str()});
    rc = std::max(rc, r.sim_status);
    points.push_back(SweepPoint{z, r.summary});
  }
  const json summary = sweep_summary(*sweep, ref.summary, points, g_signal.load() != 0);
  write_json_atomically(dir / "summary.json", summary);
  print_sweep(summary);
  if (g_signal.load() != 0) return 130;
  return summary.value("passed", false) ? rc : std::max(rc, 1);
}

}  // namespace
}  // namespace pilcfd::launcher

int main(int argc, char** argv) {
  using namespace pilcfd::launcher;
  CLI::App app{"pilcfd: starts the local topology of a scenario (flight model, CFD bridge and solver ranks, monitor)"};
  app.require_subcommand(1);
  Options opt;
  auto* run = app.add_subcommand("run", "fly a scenario (coupled, uncoupled or a power sweep) into a run folder");
  run->add_option("scenario", opt.scenario, "scenario TOML")->required()->check(CLI::ExistingFile);
  run->add_option("--out", opt.out, "run folder (default runs/<scenario name>)");
  run->add_option("--ranks", opt.ranks, "CFD solver ranks (default coupling.ranks)")->check(CLI::Range(1, 1024));
  run->add_option("--pace", opt.pace, "lockstep | realtime | scaled:F (default coupling.pace)");
  run->add_flag("--monitor", opt.monitor, "start pilcfd-monitor too; its summary is monitor.json in the run folder");
  run->add_flag("!--no-plots", opt.plots, "do not render the PNG plots");
  run->add_option("--cfd-command", opt.cfd_command,
                  "command that starts the CFD side instead of the local mpirun line; it gets --case FILE --out DIR");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return run_command(opt);
  } catch (const std::exception& e) {
    std::cerr << "pilcfd: " << e.what() << "\n";
    return 2;
  }
}
