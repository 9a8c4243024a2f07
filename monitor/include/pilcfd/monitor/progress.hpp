#pragma once
// Progress of a stream against the monitor's receive clock: message rate and
// sim-time rate (the real-time factor), over a recent window and over the run.
//
//   rate_hz  = (n - 1) / (t_n - t_1) over the samples received in the last
//              window (exact for a periodic stream; no data: nullopt);
//   progress = (v_n - v_1) / (t_n - t_1): with v = sim time, sim seconds per
//              wall second, i.e. the real-time factor as a user sees it
//              (a paused or stalled source lowers it).
// Both are nullopt with fewer than two samples, or once the newest sample is
// older than the window (the stream stopped: "no data", not a stale figure).
// A value that goes backwards (a source reset its sim time) restarts the run figure.

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

namespace pilcfd::monitor {

class ProgressWindow {
 public:
  explicit ProgressWindow(std::int64_t window_ns) : m_window_ns(window_ns) {}
  void record(std::int64_t receive_ns, std::int64_t value_ns);
  std::optional<double> rate_hz(std::int64_t now_ns);
  std::optional<double> recent_progress(std::int64_t now_ns);
  std::optional<double> run_progress() const;
  std::optional<double> run_rate_hz() const;
  std::uint64_t count() const { return m_count; }
  std::optional<std::int64_t> last_receive_ns() const;

 private:
  void expire(std::int64_t now_ns);
  std::int64_t m_window_ns;
  std::deque<std::pair<std::int64_t, std::int64_t>> m_recent;
  std::pair<std::int64_t, std::int64_t> m_first{0, 0};
  std::pair<std::int64_t, std::int64_t> m_last{0, 0};
  std::uint64_t m_run_count = 0;  // samples since the run figure (re)started
  std::uint64_t m_count = 0;
};

}  // namespace pilcfd::monitor
