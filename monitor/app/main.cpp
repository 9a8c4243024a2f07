// pilcfd-monitor: subscribes to every pilcfd topic and shows, live, whether
// the loop keeps real time and how long the pilot waits (docs/monitor.md).
// The figures are computed by the pilcfd_monitor library; this program only
// moves samples into it (DdsFeed), serves the dashboard (Dashboard over
// HttpServer) and writes the terminal view, the CSV and the summary. The
// command line is here; the loop and its step order in monitor_run.hpp.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "monitor_run.hpp"
#include "pilcfd/common/cli.hpp"

int main(int argc, char** argv) {
  namespace cli = pilcfd::cli;
  CLI::App app{"pilcfd-monitor: real-time factor, pilot latency, exchange round trip, step jitter, CFD staleness, "
               "message rates and losses of a running pilcfd topology (docs/monitor.md)"};
  pilcfd::monitor_app::RunOptions o;
  app.add_option("--http", o.http, "serve the dashboard and /metrics on HOST:PORT (IPv4; 127.0.0.1:8080; port 0: any)");
  app.add_flag("--quiet", o.quiet, "no terminal view");
  app.add_option("--csv", o.csv, "write one row of live figures per --csv-period-s to FILE");
  app.add_option("--csv-period-s", o.csv_period_s, "CSV row period, s")->check(cli::finite_range(0.05, 3600.0));
  app.add_option("--json-summary", o.json_summary, "write the run's summary to FILE at exit (atomically)");
  app.add_option("--duration-s", o.duration_s, "stop after T seconds")->check(cli::finite_range(0.001, 1e7));
  app.add_flag("--exit-on-end", o.exit_on_end,
               "stop 0.5 s after the run ends (an AircraftState says PHASE_ENDED, or SimCommand CMD_STOP for \"*\" "
               "or pilcfd-monitor)");
  app.add_option("--cfd-slices", o.cfd_slices, "the CFD output's slices/ folder: the dashboard shows the newest slice");
  app.add_option("--fdm-period-ms", o.fdm_period_ms, "the flight model's nominal step (AircraftState period), ms")
      ->check(cli::finite_range(0.1, 1000.0));
  app.add_option("--fdm-process", o.fdm_process, "the process whose Telemetry deadline misses are the flight model's");
  app.add_option("--refresh-s", o.refresh_s, "terminal view refresh period, s")->check(cli::finite_range(0.1, 60.0));
  if (int rc = 0; !cli::parse(app, argc, argv, rc)) return rc;
  try {
    return pilcfd::monitor_app::run_monitor(o);
  } catch (const std::invalid_argument& e) {
    std::cerr << "pilcfd-monitor: " << e.what() << "\n";
    return cli::k_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "pilcfd-monitor: " << e.what() << "\n";
    return 3;
  }
}
