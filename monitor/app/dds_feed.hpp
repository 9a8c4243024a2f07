#pragma once
// The monitor's DDS side: one participant, a reader on every topic (each with
// its net/ QoS profile), one WaitSet. poll() sleeps on the WaitSet until a
// sample or the timeout, takes everything available, converts each sample to
// its record (refusing enum values outside the IDL's, which the net/ readers
// do not check) and hands it to the metrics with the receive time.

#include <array>
#include <mutex>
#include <string>

#include "pilcfd/monitor/metrics.hpp"
#include "pilcfd/net/entities.hpp"

namespace pilcfd::monitor_app {

class DdsFeed {
 public:
  explicit DdsFeed(net::Participant& participant);
  // Waits up to `timeout` for data, then feeds every available sample to
  // `metrics` (locking `lock` around each batch); returns the samples fed.
  std::size_t poll(monitor::Metrics& metrics, std::mutex& lock, const net::Clock& clock,
                   std::chrono::nanoseconds timeout);

 private:
  template <class T>
  std::size_t drain(net::Reader<T>& reader, monitor::TopicId topic, monitor::Metrics& metrics, const net::Clock& clock);

  // The state streams with the history profile: the monitor measures every
  // sample's period and latency, not only the newest.
  net::Subscription<msg::PilotInput> m_pilot;
  net::Subscription<msg::AircraftState> m_state;
  net::Subscription<msg::RotorSources> m_sources;
  net::Subscription<msg::FlowSamples> m_flow;
  net::Subscription<msg::Telemetry> m_telemetry;
  net::Subscription<msg::SimCommand> m_command;
  net::WaitSet m_waitset;
  // Samples refused here (enum out of range), by topic.
  std::array<std::uint64_t, monitor::k_topic_count> m_refused{};
  std::array<std::string, monitor::k_topic_count> m_refused_reason;
};

}  // namespace pilcfd::monitor_app
