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

  net::Topic<msg::PilotInput> m_pilot_topic;
  net::Topic<msg::AircraftState> m_state_topic;
  net::Topic<msg::RotorSources> m_sources_topic;
  net::Topic<msg::FlowSamples> m_flow_topic;
  net::Topic<msg::Telemetry> m_telemetry_topic;
  net::Topic<msg::SimCommand> m_command_topic;
  net::Reader<msg::PilotInput> m_pilot;
  net::Reader<msg::AircraftState> m_state;
  net::Reader<msg::RotorSources> m_sources;
  net::Reader<msg::FlowSamples> m_flow;
  net::Reader<msg::Telemetry> m_telemetry;
  net::Reader<msg::SimCommand> m_command;
  net::WaitSet m_waitset;
  // Samples refused here (enum out of range), by topic.
  std::array<std::uint64_t, monitor::k_topic_count> m_refused{};
  std::array<std::string, monitor::k_topic_count> m_refused_reason;
};

}  // namespace pilcfd::monitor_app
