#pragma once
// Matching of the two end-to-end latencies the monitor measures. Both are
// pure functions of the header times they are given (no clock read here), so
// arrival order at the monitor does not change a result: either message of a
// pair may arrive first.
//
// Pilot latency. PilotInput j carries its inceptor sample time t_j (the
// cockpit's CLOCK_MONOTONIC) and its header sequence s_j. AircraftState
// carries pilot_input_sequence: the sequence of the newest PilotInput the
// flight model had taken when it computed that state (0 when it flew without
// one). The latency of input j is
//     L_j = w_k - t_j,  k = the first AircraftState (in the sim's write order)
//                           with pilot_input_sequence >= s_j,
// where w_k is that state's header.source_wall_time_ns: from the moment the
// stick was sampled to the moment the sim wrote the first state that reflects
// that sample or a later one (a sample the sim skipped because a newer one
// had arrived is reflected by that newer one's state). It includes the
// cockpit's publish, the transport, the sim's wait for its next 10 ms step
// and the step itself; not the image generator. One cockpit is assumed (the
// state does not say which cockpit's sequence it carries).
//   - A match counts only when the monitor also saw the state just before
//     the reflecting one (consecutive header sequence numbers): that proves
//     no earlier state reflected the input. After a lost state (or for the
//     first state the monitor sees) the input is counted as unmatched
//     instead of being given a latency one step too long.
//   - An input not reflected within `match_window` of its sample time (the
//     sim was holding, or stopped) is dropped and counted as unmatched.
//   - A state that arrived before its input is found in a history of the
//     last k_state_history states.
//   - L_j < 0 (clocks not shared) is counted as clock_inconsistent; the match
//     is still handed on, flagged, for the figure corrected by the clock
//     offsets (clock_offsets.hpp), and never recorded as a latency itself.
//
// Exchange round trip. RotorSources k (header sequence q) and the FlowSamples
// with answers_sequence = q:
//     R_source  = FlowSamples source wall time - RotorSources source wall time
//                 (sim writes the sources -> bridge writes the answer; the
//                 figure that matters, free of the monitor's own delays),
//     R_receive = the same difference of the monitor's receive times (valid
//                 across hosts without synchronised clocks; it includes the
//                 monitor's delay in taking a 270 kB sample).
// A RotorSources unanswered after `answer_timeout` (on the receive clock) is
// counted as unanswered; a FlowSamples whose RotorSources never came, as
// unmatched. R_source < 0 is counted as clock_inconsistent and handed on
// flagged, as for the pilot latency.

#include <cstdint>
#include <deque>
#include <map>
#include <vector>

namespace pilcfd::monitor {

struct PilotLatencyMatch {
  std::uint64_t pilot_sequence = 0;
  std::int64_t sample_wall_ns = 0;
  std::int64_t state_wall_ns = 0;
  double latency_ms = 0;     // may be negative when !consistent
  bool consistent = true;    // latency_ms >= 0
};

class PilotLatencyMatcher {
 public:
  static constexpr std::size_t k_state_history = 1024;  // about 10 s of 100 Hz states
  static constexpr std::size_t k_max_pending = 4096;
  explicit PilotLatencyMatcher(std::int64_t match_window_ns) : m_window_ns(match_window_ns) {}

  // A PilotInput (one not flagged inceptor-lost); appends any match to `out`.
  void on_pilot(std::uint64_t sequence, std::int64_t sample_wall_ns, std::vector<PilotLatencyMatch>& out);
  // An AircraftState (its header sequence, its pilot_input_sequence, its
  // source wall time), in the sim's write order; appends the inputs it is
  // the first to reflect.
  void on_state(std::uint64_t state_sequence, std::uint64_t pilot_input_sequence, std::int64_t state_wall_ns,
                std::vector<PilotLatencyMatch>& out);
  // The cockpit restarted (its sequence started again at 1): forget everything.
  void restart();

  std::uint64_t unmatched() const { return m_unmatched; }
  std::uint64_t clock_inconsistent() const { return m_clock_inconsistent; }
  std::size_t pending() const { return m_pending.size(); }

 private:
  struct Pending {
    std::uint64_t sequence;
    std::int64_t sample_wall_ns;
  };
  struct State {
    std::uint64_t sequence;
    std::uint64_t pilot_input_sequence;
    std::int64_t wall_ns;
  };
  void emit(const Pending& p, std::int64_t state_wall_ns, std::vector<PilotLatencyMatch>& out);
  std::int64_t m_window_ns;
  std::deque<Pending> m_pending;  // ascending sequence
  std::deque<State> m_states;     // write order
  std::uint64_t m_unmatched = 0;
  std::uint64_t m_clock_inconsistent = 0;
};

struct ExchangeMatch {
  std::uint64_t sequence = 0;
  double source_ms = 0;    // may be negative when !consistent
  double receive_ms = 0;
  bool consistent = true;  // source_ms >= 0
};

class ExchangeMatcher {
 public:
  explicit ExchangeMatcher(std::int64_t answer_timeout_ns) : m_timeout_ns(answer_timeout_ns) {}
  void on_sources(std::uint64_t sequence, std::int64_t source_wall_ns, std::int64_t receive_ns,
                  std::vector<ExchangeMatch>& out);
  void on_flow(std::uint64_t answers_sequence, std::int64_t source_wall_ns, std::int64_t receive_ns,
               std::vector<ExchangeMatch>& out);
  // The sim restarted: pending sources can no longer be answered.
  void restart();

  std::uint64_t unanswered() const { return m_unanswered; }
  std::uint64_t unmatched_flows() const { return m_unmatched_flows; }
  std::uint64_t clock_inconsistent() const { return m_clock_inconsistent; }
  std::size_t pending() const { return m_sources.size(); }

 private:
  struct Times {
    std::int64_t source_wall_ns;
    std::int64_t receive_ns;
  };
  void expire(std::int64_t now_receive_ns);
  void emit(std::uint64_t sequence, const Times& sources, const Times& flow, std::vector<ExchangeMatch>& out);
  std::int64_t m_timeout_ns;
  std::map<std::uint64_t, Times> m_sources;  // waiting for their answer
  std::map<std::uint64_t, Times> m_flows;    // answers that came before their sources
  std::uint64_t m_unanswered = 0;
  std::uint64_t m_unmatched_flows = 0;
  std::uint64_t m_clock_inconsistent = 0;
};

}  // namespace pilcfd::monitor
