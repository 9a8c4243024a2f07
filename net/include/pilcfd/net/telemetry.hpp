#pragma once
// Telemetry publisher: any process adds one, records its steps and counters,
// and calls tick() from its loop; a Telemetry sample goes out every 0.5 s of
// wall time (2 Hz) with the window's step-time percentiles and real-time factor.
//
//   net::TelemetryPublisher telemetry(participant, clock);
//   ... each step:  telemetry.record_step(step_wall_s, dt_sim_s);
//   ...             telemetry.tick(sim_time);

#include <map>
#include <string>

#include "pilcfd/net/entities.hpp"
#include "pilcfd/net/histogram.hpp"

namespace pilcfd::net {

class TelemetryPublisher {
 public:
  TelemetryPublisher(Participant& p, const Clock& wall_clock,
                     Nanoseconds period = std::chrono::milliseconds(500));

  // One step: its wall time and the sim time it advanced, s.
  void record_step(double step_wall_s, double sim_advanced_s);
  void count_deadline_miss(std::uint64_t n = 1) { m_deadline_misses += n; }
  // Sets a named counter (cumulative since start; at most 32 are sent).
  void set_counter(const std::string& name, std::uint64_t value) { m_counters[name] = value; }
  void set_rejected(std::uint64_t n) { m_rejected = n; }
  // Sets the counters <prefix><reason> (reject_reason_name: rejected_stale,
  // ...) of the reasons seen so far; a reason never seen sends no counter.
  void set_rejections(const RejectionCounts& by_reason, const std::string& prefix = "rejected_") {
    for (std::size_t i = 0; i < by_reason.size(); ++i)
      if (by_reason[i] > 0) m_counters[prefix + reject_reason_name(static_cast<RejectReason>(i))] = by_reason[i];
  }
  void observe_queue_depth(std::uint32_t depth) { m_queue_depth = std::max(m_queue_depth, depth); }
  void set_status(std::string text) { m_status = std::move(text); }

  // Publishes if a period has passed since the last sample; returns true if it did.
  bool tick(Nanoseconds sim_time);
  // Publishes now (at start and at shutdown).
  void publish(Nanoseconds sim_time);

  std::uint64_t published() const { return m_writer.written(); }

 private:
  Topic<msg::Telemetry> m_topic;
  Writer<msg::Telemetry> m_writer;
  const Clock& m_clock;
  Nanoseconds m_period;
  Nanoseconds m_window_start;
  std::string m_process;
  StepHistogram m_histogram;
  double m_window_sim_s = 0.0;
  std::uint64_t m_deadline_misses = 0;
  std::uint64_t m_rejected = 0;
  std::uint32_t m_queue_depth = 0;
  std::map<std::string, std::uint64_t> m_counters;
  std::string m_status;
};

}  // namespace pilcfd::net
