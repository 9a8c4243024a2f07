#pragma once
// pilcfd-monitor's run: one loop on the main thread that moves DDS samples
// into the metrics and writes the views, while the dashboard's HTTP server
// (when --http is given) answers from the same metrics on its own thread,
// under the same lock.
//
// One pass of the loop, always in this order:
//   1 feed     sleep on the DDS WaitSet until a sample arrives or 50 ms pass,
//              then take every available sample into the metrics (DdsFeed),
//              each stamped with its receive time on this clock; then the
//              clock-probe exchanges completed meanwhile (net::ClockProber,
//              4 probes a second from its own thread) into the offsets
//   2 stop     a stop signal (SIGINT / SIGTERM), --duration-s reached, or
//              with --exit-on-end 0.5 s after the run's end (the processes'
//              final Telemetry and FlowSamples follow the last state)
//   3 sample   every 0.25 s: the monitor's own CPU and HTTP figures, then the
//              metrics' periodic sample (the time-history rows); after a
//              stall the next sample is 0.25 s on, not a burst of rows
//   4 view     the terminal view (every --refresh-s on a terminal, a status
//              line every 5 s otherwise; none with --quiet)
//   5 csv      one row of live figures every --csv-period-s
// Steps 3-5 read the clock of step 1, so one pass's figures share one time.
// At the stop: a last snapshot, its CSV row, and the summary JSON written
// into place (pilcfd::files), with the reason of step 2 as exit_reason.
// Every option is checked before the DDS participant starts: every output
// folder found, the summary's folder shown to take a new file, the --http
// address bound (a warning when it is not loopback).

#include <string>

namespace pilcfd::monitor_app {

struct RunOptions {
  std::string http;          // HOST:PORT of the dashboard ("" : none)
  bool quiet = false;        // no terminal view
  std::string csv;           // live figures, one row per csv_period_s ("" : none)
  double csv_period_s = 1.0;
  std::string json_summary;  // the run's summary at exit ("" : none)
  double duration_s = 0.0;   // 0: until a signal or the run's end
  bool exit_on_end = false;
  std::string cfd_slices;    // the CFD output's slices/ folder ("" : none)
  double fdm_period_ms = 10.0;
  std::string fdm_process = "pilcfd-sim";
  double refresh_s = 0.5;
};

// Runs the monitor until step 2 says stop; returns the exit status (0).
// Throws std::invalid_argument for a bad option (an --http address that
// cannot be listened on included), before any DDS entity exists; another
// exception for a failure while running (the summary not written at exit).
int run_monitor(const RunOptions& options);

}  // namespace pilcfd::monitor_app
