// pilcfd: one command for the local topology of a scenario (docs/launcher.md).
//
//   pilcfd run SCENARIO [--out DIR] [--ranks N] [--pace P] [--monitor] [--no-plots] [--cfd-command CMD]
//
// The steps of `pilcfd run` (run_command):
//   1 checks: the whole scenario before anything starts: the flight half
//     and the run's choices (the check pilcfd-sim run makes,
//     scenario::apply_run_choices), the CFD half of a coupled scenario
//     (cfd::load_case), what this build can start;
//   2 stop signals: Ctrl-C / SIGTERM from here on stop the run, not the
//     launcher;
//   3 a one-way scenario's airwake database, when it is missing: made by
//     running its airwake_case with pilcfd-cfd-solver (make_airwake);
//   4 the run(s): one scenario (run_one), or a power sweep's OGE reference
//     and each rotor height.
// The steps of one run (run_one):
//   1 the CFD side of a coupled scenario (`mpirun -np 1 pilcfd-cfd-bridge :
//     -np N pilcfd-cfd-solver`, or --cfd-command);
//   2 with --monitor, pilcfd-monitor, before the sim so that it sees the
//     flight from its first state;
//   3 the flight model (pilcfd-sim run);
//   4 waiting for the flight to end or for a stop signal; every child is
//     stopped and reaped in every case, also when one of them dies;
//   5 the run folder's summary.json: the sim's, with every process's CPU
//     seconds and the CFD's figures merged in.
// The run folder also holds the sim's timeseries.csv and plots, the CFD's
// log, cfd_bridge.json and slices under cfd/, monitor.json, and one log per
// process.
//
// A one-way scenario ([coupling] mode = "oneway") starts no CFD: it flies
// on its airwake database, which pilcfd-sim opens and places itself before
// it writes anything (so the launcher links no HDF5).
//
// A power sweep scenario ([power_sweep]) flies an OGE reference and the
// same ground-effect hover at several rotor heights, each a run as above,
// and writes one summary.json with P_IGE / P_OGE at constant thrust.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "children.hpp"
#include "config/case_config.hpp"
#include "pace.hpp"
#include "pilcfd/common/files.hpp"
#include "pilcfd/common/process.hpp"
#include "scenario.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

namespace pilcfd::launcher {
namespace {

// What this build can start (a build without the DDS components has no
// bridge and no monitor).
#ifdef PILCFD_BRIDGE_EXE
constexpr const char* k_bridge_exe = PILCFD_BRIDGE_EXE;
#else
constexpr const char* k_bridge_exe = nullptr;
#endif
#ifdef PILCFD_MONITOR_EXE
constexpr const char* k_monitor_exe = PILCFD_MONITOR_EXE;
#else
constexpr const char* k_monitor_exe = nullptr;
#endif

// Open MPI refuses to run as root without these (containers, the CI).
const std::vector<std::string> k_mpi_env = {"OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"};

// After the flight has ended, the CFD and the monitor get this long to end
// on their own (the sim's CMD_STOP, PHASE_ENDED), then SIGTERM, and 10 s
// later SIGKILL.
constexpr double k_shutdown_grace_s = 20.0;

struct Options {
  std::string scenario;
  std::string out;
  std::optional<int> ranks;
  std::optional<std::string> pace;
  bool monitor = false;
  bool plots = true;
  std::string cfd_command;  // replaces the local mpirun line (a lab's cluster)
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

void write_json(const fs::path& p, const json& j) { files::write_text_atomically(p, j.dump(2) + "\n"); }

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> w;
  for (std::string x; is >> x;) w.push_back(x);
  return w;
}

// Step 1 of `pilcfd run`: everything a run needs, checked before anything starts.
struct Plan {
  fs::path file;                  // the file given, absolute
  std::optional<PowerSweep> sweep;
  fs::path flight_file;           // the scenario flown (a sweep's IGE hover)
  scenario::Scenario sc;          // of flight_file
  std::optional<scenario::Scenario> oge;  // a sweep's OGE reference
  scenario::Pace pace;
  int ranks = 0;
  std::string name;
  fs::path dir;                   // the run folder
};

Plan check_run(const Options& opt) {
  Plan p;
  p.file = fs::absolute(opt.scenario);
  p.sweep = load_power_sweep(p.file);
  p.flight_file = p.sweep ? p.sweep->ige_file : p.file;
  scenario::LoadOptions lenient;
  lenient.airwake_may_be_missing = true;  // made in step 3, from its airwake_case
  p.sc = scenario::load_scenario(p.flight_file, lenient);
  if (p.sweep) p.oge = scenario::load_scenario(p.sweep->oge_file);
  const std::vector<const scenario::Scenario*> flown = {&p.sc, p.oge ? &*p.oge : nullptr};
  for (const scenario::Scenario* s : flown) {
    if (s != nullptr && s->coupling.mode == scenario::CouplingMode::full) cfd::load_case(s->file);
  }
  p.pace = scenario::parse_pace(opt.pace ? *opt.pace : p.sc.coupling.pace);
  p.ranks = opt.ranks ? *opt.ranks : p.sc.coupling.ranks;
  // The run's choices, as pilcfd-sim will check them: each height of a
  // sweep, or the scenario as it is.
  if (p.sweep) {
    for (double z : p.sweep->rotor_heights_over_R) {
      scenario::Scenario at_z = p.sc;
      scenario::apply_run_choices(at_z, {p.pace.paced(), z});
    }
    scenario::apply_run_choices(*p.oge, {p.pace.paced(), std::nullopt});
  } else {
    scenario::apply_run_choices(p.sc, {p.pace.paced(), std::nullopt});
  }
  for (const scenario::Scenario* s : flown) {
    if (s != nullptr && s->coupling.mode == scenario::CouplingMode::full && opt.cfd_command.empty() &&
        k_bridge_exe == nullptr) {
      throw std::runtime_error("this build has no pilcfd-cfd-bridge: a coupled run needs --cfd-command");
    }
  }
  if (opt.monitor && k_monitor_exe == nullptr) {
    throw std::runtime_error("this build has no pilcfd-monitor: --monitor is not available");
  }
  p.name = p.sweep ? p.sweep->name : p.sc.name;
  p.dir = opt.out.empty() ? fs::path("runs") / p.name : fs::path(opt.out);
  return p;
}

// One run of one scenario into `dir`.
struct RunResult {
  int sim_status = -1;
  int cfd_status = 0;
  json summary;
};

// Step 1 of a run: the CFD side of a coupled scenario, its log in cfd/.
std::unique_ptr<Child> start_cfd(const fs::path& scenario_file, const fs::path& dir, int ranks, const Options& opt) {
  fs::create_directories(dir / "cfd");
  const std::string out = (dir / "cfd").string();
  std::vector<std::string> cmd;
  if (!opt.cfd_command.empty()) {
    cmd = split_words(opt.cfd_command);
    for (const std::string& a : {std::string("--case"), scenario_file.string(), std::string("--out"), out}) cmd.push_back(a);
  } else {
    cmd = {"mpirun", "--oversubscribe", "-np", "1", k_bridge_exe, "--case", scenario_file.string(), "--out", out, ":",
           "-np", std::to_string(ranks), PILCFD_SOLVER_EXE, "--case", scenario_file.string(), "--out", out};
  }
  return std::make_unique<Child>("cfd", cmd, dir / "cfd" / "cfd.log", std::string("  [cfd] "), k_mpi_env);
}

// Step 2 of a run: the monitor, its summary monitor.json.
std::unique_ptr<Child> start_monitor(const fs::path& dir) {
  return std::make_unique<Child>(
      "monitor",
      std::vector<std::string>{k_monitor_exe, "--quiet", "--exit-on-end", "--json-summary", (dir / "monitor.json").string(),
                               "--cfd-slices", (dir / "cfd" / "slices").string()},
      dir / "monitor.log", std::nullopt);
}

// Step 3 of a run: the flight model.
std::unique_ptr<Child> start_sim(const fs::path& scenario_file, const fs::path& dir, const scenario::Pace& pace,
                                 const Options& opt, const std::vector<std::string>& sim_extra_args) {
  // --shared-out: the run folder is the launcher's (cfd/, sim.log), made for this run.
  std::vector<std::string> cmd = {PILCFD_SIM_EXE, "run", scenario_file.string(), "--pace", pace.text, "--out",
                                  dir.string(), "--shared-out"};
  if (opt.plots) cmd.push_back("--plots");
  for (const auto& a : sim_extra_args) cmd.push_back(a);
  return std::make_unique<Child>("sim", cmd, dir / "sim.log", std::string("  [sim] "));
}

// Step 4 of a run: waits for the flight to end (or a stop signal, passed
// on to the sim); the CFD bridge ends on the sim's CMD_STOP, the monitor on
// PHASE_ENDED; whoever is left after the grace period is stopped: SIGTERM,
// then SIGKILL.
void wait_for_the_flight(Child& sim, Child* cfd, Child* monitor) {
  const std::vector<Child*> all = {cfd, &sim, monitor};
  bool forwarded = false;
  bool cfd_reported = false;
  std::optional<std::chrono::steady_clock::time_point> stop_at;
  for (;;) {
    pump_all(all, 200ms);
    if (process::stop_requested() && !forwarded) {
      std::cerr << "pilcfd: signal " << process::stop_signal() << ": stopping the run\n";
      sim.signal_group(SIGTERM);
      forwarded = true;
    }
    if (cfd != nullptr && cfd->ended() && cfd->status() != 0 && !cfd_reported && !sim.ended()) {
      std::cerr << "pilcfd: the CFD side failed (" << cfd->status_text()
                << "); the flight model falls back to its own inflow after its timeout\n";
      cfd_reported = true;
    }
    const bool others_running = (cfd != nullptr && !cfd->ended()) || (monitor != nullptr && !monitor->ended());
    if (sim.ended() && !others_running) return;
    if (sim.ended() && !stop_at) stop_at = std::chrono::steady_clock::now();
    if (stop_at) {
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - *stop_at).count();
      const int sig = waited > k_shutdown_grace_s + 10.0 ? SIGKILL : waited > k_shutdown_grace_s ? SIGTERM : 0;
      if (sig != 0) {
        for (Child* c : all) {
          if (c != nullptr && !c->ended()) c->signal_group(sig);
        }
      }
    }
  }
}

// Step 5 of a run: the sim's summary.json (or one saying it has none) with
// the CFD bridge's figures and every process's CPU seconds merged in.
json merged_summary(const fs::path& scenario_file, const scenario::Scenario& sc, const fs::path& dir, const Child& sim,
                    const Child* cfd, const Child* monitor) {
  json summary = read_json(dir / "summary.json");
  if (summary.is_null()) {
    summary = {{"scenario", {{"name", sc.name}, {"file", scenario_file.string()}}},
               {"passed", false},
               {"error", "pilcfd-sim ended (" + sim.status_text() + ") without a summary; see sim.log"}};
  }
  json cpu = summary.contains("process_cpu_s") ? summary["process_cpu_s"] : json::object();
  json launcher = {{"sim", {{"status", sim.status_text()}, {"cpu_s", sim.cpu_s()}}}};
  if (cfd != nullptr) {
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
  if (monitor != nullptr) {
    launcher["monitor"] = {{"status", monitor->status_text()}, {"cpu_s", monitor->cpu_s()}};
    cpu["pilcfd-monitor"] = monitor->cpu_s();
  }
  summary["process_cpu_s"] = cpu;
  summary["launcher"] = launcher;
  return summary;
}

RunResult run_one(const fs::path& scenario_file, const scenario::Scenario& sc, const fs::path& dir,
                  const scenario::Pace& pace, int ranks, const Options& opt,
                  const std::vector<std::string>& sim_extra_args) {
  fs::create_directories(dir);
  std::unique_ptr<Child> cfd;
  if (sc.coupling.mode == scenario::CouplingMode::full) cfd = start_cfd(scenario_file, dir, ranks, opt);  // 1
  std::unique_ptr<Child> monitor;
  if (opt.monitor) monitor = start_monitor(dir);                                                           // 2
  const std::unique_ptr<Child> sim = start_sim(scenario_file, dir, pace, opt, sim_extra_args);              // 3
  wait_for_the_flight(*sim, cfd.get(), monitor.get());                                                     // 4
  RunResult r;                                                                                             // 5
  r.sim_status = sim->status();
  r.cfd_status = cfd ? cfd->status() : 0;
  r.summary = merged_summary(scenario_file, sc, dir, *sim, cfd.get(), monitor.get());
  write_json(dir / "summary.json", r.summary);
  return r;
}

// Step 3 of `pilcfd run`: a one-way scenario's airwake database, when it is
// not there: runs the CFD case that writes it (airwake_case, standalone,
// `ranks` ranks) into a scratch folder next to it and renames the file into
// place only when the run succeeded, so a half-made database never takes
// its name. The CFD's log is left beside it (FILE.log).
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
            scratch / "cfd.log", std::string("  [airwake cfd] "), k_mpi_env);
  bool forwarded = false;
  while (!cfd.ended()) {
    pump_all({&cfd}, 200ms);
    if (process::stop_requested() && !forwarded) {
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
  files::commit(made, a.file);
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

// Step 4 of `pilcfd run` for one scenario.
int fly_scenario(const Plan& p, const Options& opt) {
  const scenario::Scenario& sc = p.sc;
  const char* mode = sc.coupling.mode == scenario::CouplingMode::full     ? "coupled"
                     : sc.coupling.mode == scenario::CouplingMode::oneway ? "one-way on its airwake database"
                                                                          : "uncoupled";
  std::cout << "pilcfd: " << sc.name << ": " << mode << ", pace " << p.pace.text
            << (sc.coupling.mode == scenario::CouplingMode::full ? ", " + std::to_string(p.ranks) + " solver ranks"
                                                                 : std::string())
            << " -> " << p.dir.string() << "\n";
  const RunResult r = run_one(p.file, sc, p.dir, p.pace, p.ranks, opt, {});
  print_cpu(r.summary);
  if (opt.monitor) print_monitor(p.dir / "monitor.json");
  if (process::stop_requested()) return 130;
  if (r.sim_status == 0 && r.cfd_status != 0) return 6;
  return r.sim_status;
}

// Step 4 of `pilcfd run` for a power sweep: the OGE reference first, then each height.
int fly_sweep(const Plan& p, const Options& opt) {
  const PowerSweep& sweep = *p.sweep;
  std::cout << "pilcfd: " << p.name << ": OGE reference and " << sweep.rotor_heights_over_R.size()
            << " rotor heights, pace " << p.pace.text << " -> " << p.dir.string() << "\n";
  std::vector<SweepPoint> points;
  const RunResult ref = run_one(sweep.oge_file, *p.oge, p.dir / "oge", p.pace, p.ranks, opt, {});
  int rc = ref.sim_status;
  for (double z : sweep.rotor_heights_over_R) {
    if (process::stop_requested()) break;
    std::ostringstream tag;
    tag << "z_" << z << "R";
    std::ostringstream zs;
    zs << z;
    const RunResult r =
        run_one(p.flight_file, p.sc, p.dir / tag.str(), p.pace, p.ranks, opt, {"--rotor-height-over-R", zs.str()});
    rc = std::max(rc, r.sim_status);
    points.push_back(SweepPoint{z, r.summary});
  }
  const json summary = sweep_summary(sweep, ref.summary, points, process::stop_requested());
  write_json(p.dir / "summary.json", summary);
  print_sweep(summary);
  if (process::stop_requested()) return 130;
  return summary.value("passed", false) ? rc : std::max(rc, 1);
}

int run_command(const Options& opt) {
  const Plan plan = check_run(opt);  // 1
  process::install_stop_signals();   // 2
  if (plan.sc.coupling.mode == scenario::CouplingMode::oneway && plan.sc.coupling.airwake.missing) {
    make_airwake(plan.sc, plan.ranks);  // 3
  }
  if (process::stop_requested()) return 130;
  return plan.sweep ? fly_sweep(plan, opt) : fly_scenario(plan, opt);  // 4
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
