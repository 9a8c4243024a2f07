#pragma once
// Exact order statistics of a recorded series (the benchmarks keep every
// value: a 2-minute run at 50 Hz is 6,000 numbers), and the pilot-latency
// matcher of the replay benchmark.

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace pilcfd::cockpit {

class Series {
 public:
  void add(double v) { m_values.push_back(v); }
  std::size_t count() const { return m_values.size(); }
  // Nearest-rank q-quantile (0 < q <= 1), pilcfd::stats::percentile: the
  // smallest value with at least q * n values at or below it. 0 when empty.
  double percentile(double q) const;
  double max() const;
  double min() const;
  double mean() const;
  const std::vector<double>& values() const { return m_values; }

 private:
  std::vector<double> m_values;
};

// Pilot latency: from an inceptor sample to the first AircraftState that
// reflects it. A state reflects PilotInput n when its pilot_input_sequence is
// n or later (the sim uses the newest input; one it skipped is superseded,
// and the state that carries its successor is the first to reflect it).
// States with pilot_input_sequence 0 reflect no input (hold, or none yet).
// Times are ns on one clock (CLOCK_MONOTONIC on one host). The two streams
// may arrive in either order: an input whose reflecting state was already
// seen is matched at once against the recent states.
class PilotLatencyMatcher {
 public:
  void on_pilot_input(std::uint64_t sequence, std::int64_t sample_time_ns);
  void on_state(std::uint64_t pilot_input_sequence, std::int64_t state_time_ns);
  // Latencies found, s.
  const Series& latencies() const { return m_latencies; }
  // Inputs first reflected by a state carrying a later sequence.
  std::uint64_t superseded() const { return m_superseded; }
  // Inputs still waiting for a state.
  std::size_t pending() const { return m_pending.size(); }

 private:
  struct Pending {
    std::uint64_t sequence;
    std::int64_t sample_time_ns;
  };
  struct StateSeen {
    std::uint64_t sequence;
    std::int64_t time_ns;
  };
  static constexpr std::size_t k_recent = 256;  // 2.5 s of states
  std::deque<Pending> m_pending;
  std::deque<StateSeen> m_recent_states;
  Series m_latencies;
  std::uint64_t m_superseded = 0;
};

}  // namespace pilcfd::cockpit

namespace pilcfd::cockpit {

// The phase of a periodic event stream (the flight model's state writes,
// one every step) on a clock: the circular mean of t mod period over the
// last `window` events, with the mean resultant length R (1: every event at
// the same phase, 0: no phase at all) saying whether there is one.
class PeriodicPhase {
 public:
  PeriodicPhase(std::int64_t period_ns, std::size_t window = 200) : m_period_ns(period_ns), m_window(window) {}
  void add(std::int64_t t_ns);
  // The phase in [0, period), once the window is full and R >= min_r.
  std::optional<std::int64_t> phase_ns(double min_r = 0.9) const;
  double resultant_length() const;
  std::int64_t period_ns() const { return m_period_ns; }

 private:
  std::int64_t m_period_ns;
  std::size_t m_window;
  std::deque<double> m_angles;
  double m_sum_cos = 0.0;
  double m_sum_sin = 0.0;
};

// a - b on a circle of circumference `period`, in [-period/2, period/2).
std::int64_t circular_difference(std::int64_t a, std::int64_t b, std::int64_t period);

}  // namespace pilcfd::cockpit
