#include "pilcfd/net/telemetry.hpp"

#include <vector>

namespace pilcfd::net {

TelemetryPublisher::TelemetryPublisher(Participant& p, const Clock& wall_clock, Nanoseconds period)
    : m_topic(p),
      m_writer(p, m_topic, wall_clock),
      m_clock(wall_clock),
      m_period(period),
      m_window_start(wall_clock.now()),
      m_process(p.process_name()) {}

void TelemetryPublisher::record_step(double step_wall_s, double sim_advanced_s) {
  m_histogram.record(step_wall_s);
  m_window_sim_s += sim_advanced_s;
}

bool TelemetryPublisher::tick(Nanoseconds sim_time) {
  if (m_clock.now() - m_window_start < m_period) {
    return false;
  }
  publish(sim_time);
  return true;
}

void TelemetryPublisher::publish(Nanoseconds sim_time) {
  Nanoseconds now = m_clock.now();
  double window_wall_s = std::chrono::duration<double>(now - m_window_start).count();
  msg::Telemetry t{};
  set_string(t.process, m_process);
  t.step_time_p50_s = m_histogram.percentile(0.50);
  t.step_time_p95_s = m_histogram.percentile(0.95);
  t.step_time_p99_s = m_histogram.percentile(0.99);
  t.step_time_max_s = m_histogram.max();
  t.steps = m_histogram.count();
  t.real_time_factor = window_wall_s > 0.0 ? m_window_sim_s / window_wall_s : 0.0;
  t.deadline_misses = m_deadline_misses;
  t.rejected_samples = m_rejected;
  t.queue_depth = m_queue_depth;
  std::vector<msg::Counter> counters;
  for (const auto& [name, value] : m_counters) {
    if (counters.size() == 32) {
      break;  // the IDL bound
    }
    msg::Counter c{};
    set_string(c.name, name);
    c.value = value;
    counters.push_back(c);
  }
  view_sequence(t.counters, counters);
  set_string(t.status_text, m_status);
  m_writer.write(t, sim_time);
  m_histogram.reset();
  m_window_sim_s = 0.0;
  m_queue_depth = 0;
  m_window_start = now;
}

}  // namespace pilcfd::net
