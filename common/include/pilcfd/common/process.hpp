#pragma once
// Facts about the running process that the executables report: its CPU
// seconds (every figure of "CPU per simulated second" in the docs comes from
// here), its peak memory and its stop signals.

#include <initializer_list>
#include <string>

namespace pilcfd::process {

// CPU seconds (user + system, all threads) this process has used, from
// getrusage(RUSAGE_SELF). Separate parts for reports that show both.
struct CpuTimes {
  double user_s = 0.0;
  double system_s = 0.0;
  double total_s() const { return user_s + system_s; }
};
CpuTimes cpu_times();
inline double cpu_seconds() { return cpu_times().total_s(); }

// Peak resident memory of this process so far, MB (getrusage's ru_maxrss).
double peak_rss_mb();

// Stop signals: install() makes each listed signal (SIGINT and SIGTERM by
// default) set a flag instead of ending the process, so that a run loop can
// finish its step, write its outputs and stop its children. The flag holds
// the number of the last such signal (0: none); the handler only stores it
// (async-signal-safe). One set of flags per process: signals are process-wide.
void install_stop_signals();
void install_stop_signals(std::initializer_list<int> signals);
// The last stop signal received, 0 if none.
int stop_signal();
inline bool stop_requested() { return stop_signal() != 0; }
// Clears the flag (a loop that has acted on one signal and waits for the next).
void clear_stop_signal();
// Reads and clears the flag in one step (0: none): a loop that counts
// signals (a second SIGINT escalates) loses none that lands between a read
// and a clear.
int take_stop_signal();
// "SIGINT", "SIGTERM", "SIGHUP", "SIGKILL", or "signal N".
std::string signal_name(int signal);
// Raises the flag as a signal would (tests, and a loop that stops itself).
void request_stop(int signal);

}  // namespace pilcfd::process
