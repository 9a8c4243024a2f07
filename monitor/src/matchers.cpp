#include "pilcfd/monitor/matchers.hpp"

#include <algorithm>
#include <iterator>

namespace pilcfd::monitor {

void PilotLatencyMatcher::emit(const Pending& p, std::int64_t state_wall_ns, std::vector<PilotLatencyMatch>& out) {
  const bool consistent = state_wall_ns >= p.sample_wall_ns;
  m_clock_inconsistent += consistent ? 0 : 1;
  out.push_back({p.sequence, p.sample_wall_ns, state_wall_ns,
                 static_cast<double>(state_wall_ns - p.sample_wall_ns) * 1e-6, consistent});
}

void PilotLatencyMatcher::on_pilot(std::uint64_t sequence, std::int64_t sample_wall_ns,
                                   std::vector<PilotLatencyMatch>& out) {
  // Already reflected by a state that arrived first?
  auto first = std::find_if(m_states.begin(), m_states.end(),
                            [&](const State& s) { return s.pilot_input_sequence >= sequence; });
  if (first != m_states.end()) {
    if (first != m_states.begin() && std::prev(first)->sequence + 1 == first->sequence) {
      emit({sequence, sample_wall_ns}, first->wall_ns, out);
    } else {
      ++m_unmatched;  // the state before it was not seen: it may have been the first
    }
    return;
  }
  auto at = std::lower_bound(m_pending.begin(), m_pending.end(), sequence,
                             [](const Pending& p, std::uint64_t s) { return p.sequence < s; });
  if (at != m_pending.end() && at->sequence == sequence) {
    return;  // a duplicate
  }
  m_pending.insert(at, {sequence, sample_wall_ns});
  if (m_pending.size() > k_max_pending) {
    m_pending.pop_front();
    ++m_unmatched;
  }
}

void PilotLatencyMatcher::on_state(std::uint64_t state_sequence, std::uint64_t pilot_input_sequence,
                                   std::int64_t state_wall_ns, std::vector<PilotLatencyMatch>& out) {
  bool follows_previous = !m_states.empty() && m_states.back().sequence + 1 == state_sequence;
  m_states.push_back({state_sequence, pilot_input_sequence, state_wall_ns});
  if (m_states.size() > k_state_history) {
    m_states.pop_front();
  }
  // Inputs sampled too long before this state will never be matched fairly.
  // They are dropped first, so a state cannot match an input older than the window.
  std::erase_if(m_pending, [&](const Pending& p) {
    bool old = p.sample_wall_ns < state_wall_ns - m_window_ns;
    m_unmatched += old ? 1 : 0;
    return old;
  });
  // A pending input was reflected by no earlier state the monitor saw; this
  // one is the first if the state before it was seen too.
  while (!m_pending.empty() && m_pending.front().sequence <= pilot_input_sequence) {
    if (follows_previous) {
      emit(m_pending.front(), state_wall_ns, out);
    } else {
      ++m_unmatched;
    }
    m_pending.pop_front();
  }
}

void PilotLatencyMatcher::restart() {
  m_pending.clear();
  m_states.clear();
}

void ExchangeMatcher::emit(std::uint64_t sequence, const Times& s, const Times& f, std::vector<ExchangeMatch>& out) {
  const bool consistent = f.source_wall_ns >= s.source_wall_ns;
  m_clock_inconsistent += consistent ? 0 : 1;
  out.push_back({sequence, static_cast<double>(f.source_wall_ns - s.source_wall_ns) * 1e-6,
                 static_cast<double>(f.receive_ns - s.receive_ns) * 1e-6, consistent});
}

void ExchangeMatcher::expire(std::int64_t now_receive_ns) {
  auto drop_old = [&](std::map<std::uint64_t, Times>& m, std::uint64_t& counter) {
    std::erase_if(m, [&](const auto& kv) {
      bool old = kv.second.receive_ns < now_receive_ns - m_timeout_ns;
      counter += old ? 1 : 0;
      return old;
    });
  };
  drop_old(m_sources, m_unanswered);
  drop_old(m_flows, m_unmatched_flows);
}

void ExchangeMatcher::on_sources(std::uint64_t sequence, std::int64_t source_wall_ns, std::int64_t receive_ns,
                                 std::vector<ExchangeMatch>& out) {
  expire(receive_ns);
  Times t{source_wall_ns, receive_ns};
  if (auto f = m_flows.find(sequence); f != m_flows.end()) {
    // The answer arrived first: R_receive is then negative; report it as 0
    // (the monitor took the sources late, the pair itself was fine).
    Times flow = f->second;
    flow.receive_ns = std::max(flow.receive_ns, receive_ns);
    emit(sequence, t, flow, out);
    m_flows.erase(f);
    return;
  }
  m_sources[sequence] = t;
}

void ExchangeMatcher::on_flow(std::uint64_t answers_sequence, std::int64_t source_wall_ns, std::int64_t receive_ns,
                              std::vector<ExchangeMatch>& out) {
  expire(receive_ns);
  Times t{source_wall_ns, receive_ns};
  if (auto s = m_sources.find(answers_sequence); s != m_sources.end()) {
    emit(answers_sequence, s->second, t, out);
    m_sources.erase(s);
    return;
  }
  m_flows[answers_sequence] = t;
}

void ExchangeMatcher::restart() {
  m_sources.clear();
  m_flows.clear();
}

}  // namespace pilcfd::monitor
