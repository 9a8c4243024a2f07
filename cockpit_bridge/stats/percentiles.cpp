#include "stats/percentiles.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pilcfd/common/percentile.hpp"

namespace pilcfd::cockpit {

double Series::percentile(double q) const { return stats::percentile(m_values, q); }

double Series::max() const { return m_values.empty() ? 0.0 : *std::max_element(m_values.begin(), m_values.end()); }
double Series::min() const { return m_values.empty() ? 0.0 : *std::min_element(m_values.begin(), m_values.end()); }
double Series::mean() const {
  return m_values.empty() ? 0.0
                          : std::accumulate(m_values.begin(), m_values.end(), 0.0) / static_cast<double>(m_values.size());
}

void PilotLatencyMatcher::on_pilot_input(std::uint64_t sequence, std::int64_t sample_time_ns) {
  // The two topics are delivered independently: a state reflecting this
  // input may have arrived first.
  for (const auto& s : m_recent_states) {
    if (s.sequence >= sequence) {
      m_latencies.add(static_cast<double>(s.time_ns - sample_time_ns) * 1e-9);
      if (s.sequence > sequence) ++m_superseded;
      return;
    }
  }
  m_pending.push_back({sequence, sample_time_ns});
}

void PilotLatencyMatcher::on_state(std::uint64_t pilot_input_sequence, std::int64_t state_time_ns) {
  if (pilot_input_sequence == 0) return;
  m_recent_states.push_back({pilot_input_sequence, state_time_ns});
  if (m_recent_states.size() > k_recent) m_recent_states.pop_front();
  while (!m_pending.empty() && m_pending.front().sequence <= pilot_input_sequence) {
    const Pending& p = m_pending.front();
    m_latencies.add(static_cast<double>(state_time_ns - p.sample_time_ns) * 1e-9);
    if (p.sequence < pilot_input_sequence) ++m_superseded;
    m_pending.pop_front();
  }
}

}  // namespace pilcfd::cockpit

namespace pilcfd::cockpit {

namespace {
constexpr double k_two_pi = 6.283185307179586;
}

void PeriodicPhase::add(std::int64_t t_ns) {
  std::int64_t m = ((t_ns % m_period_ns) + m_period_ns) % m_period_ns;
  double a = k_two_pi * static_cast<double>(m) / static_cast<double>(m_period_ns);
  m_angles.push_back(a);
  m_sum_cos += std::cos(a);
  m_sum_sin += std::sin(a);
  if (m_angles.size() > m_window) {
    m_sum_cos -= std::cos(m_angles.front());
    m_sum_sin -= std::sin(m_angles.front());
    m_angles.pop_front();
  }
}

double PeriodicPhase::resultant_length() const {
  if (m_angles.empty()) return 0.0;
  return std::hypot(m_sum_cos, m_sum_sin) / static_cast<double>(m_angles.size());
}

std::optional<std::int64_t> PeriodicPhase::phase_ns(double min_r) const {
  if (m_angles.size() < m_window || resultant_length() < min_r) return std::nullopt;
  double a = std::atan2(m_sum_sin, m_sum_cos);
  if (a < 0) a += k_two_pi;
  auto p = static_cast<std::int64_t>(std::llround(a / k_two_pi * static_cast<double>(m_period_ns)));
  return p % m_period_ns;
}

std::int64_t circular_difference(std::int64_t a, std::int64_t b, std::int64_t period) {
  std::int64_t d = ((a - b) % period + period) % period;
  return d >= period / 2 ? d - period : d;
}

}  // namespace pilcfd::cockpit
