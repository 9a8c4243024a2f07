// Why the interop profile exists, as a check (fastdds_interop_test.cpp,
// WhyTheProfileExists): a Fast DDS 2.9 participant with two readers on
// loopback, one of the @final AircraftStateInterop (the tool's type code)
// and one of the project's @appendable AircraftState, its type code made by
// fastddsgen from idl/aircraft_state.idl with only the member `header`
// renamed (its name clashes in fastddsgen's C++; names are not on the wire).
// Prints "ready", then, when stopped by SIGTERM, one line per reader:
//   interop matched M samples N
//   appendable matched M samples N
// and one line per AircraftState sample it did decode:
//   appendable sample sequence S aircraft_id A north_m X
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "aircraft_statePubSubTypes.h"
#include "fastdds_participant.hpp"
#include "interop_statePubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

fdds::DataReader* reader_of(fdds::DomainParticipant* p, fdds::Subscriber* sub, fdds::TopicDataType* t,
                            const char* topic_name, bool xcdr2) {
  fdds::TypeSupport type(t);
  type.register_type(p);
  fdds::Topic* topic = p->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 100;
  if (xcdr2) {
    // Asks for XCDR2 as well as XCDR1, so that the failure is not this
    // reader's request (Cyclone still does not match it: docs/deploy.md).
    q.type_consistency().representation.m_value = {fdds::XCDR2_DATA_REPRESENTATION,
                                                   fdds::XCDR_DATA_REPRESENTATION};
  }
  return topic ? sub->create_datareader(topic, q) : nullptr;
}

}  // namespace

int main() {
  std::signal(SIGTERM, on_signal);
  std::uint32_t domain = 0;
  if (const char* d = std::getenv("PILCFD_DDS_DOMAIN"))
    domain = static_cast<std::uint32_t>(std::atoi(d));
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(
      domain, pilcfd::fastdds::participant_qos("fastdds_appendable_probe", "127.0.0.1", {"127.0.0.1"}, 60));
  if (p == nullptr)
    return 3;
  fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReader* interop = reader_of(p, sub, new pilcfd::msg::AircraftStateInteropPubSubType(),
                                        "pilcfd_AircraftStateInterop", false);
  fdds::DataReader* state =
      reader_of(p, sub, new pilcfd::msg::AircraftStatePubSubType(), "pilcfd_AircraftState", true);
  if (interop == nullptr || state == nullptr)
    return 3;
  std::printf("ready\n");
  std::fflush(stdout);
  unsigned interop_samples = 0, state_samples = 0;
  while (!g_stop) {
    interop->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 50'000'000));
    fdds::SampleInfo info;
    pilcfd::msg::AircraftStateInterop i;
    while (interop->take_next_sample(&i, &info) == ReturnCode_t::RETCODE_OK)
      interop_samples += info.valid_data;
    pilcfd::msg::AircraftState s;
    while (state->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data)
        continue;
      ++state_samples;
      std::printf("appendable sample sequence %llu aircraft_id %u north_m %.17g\n",
                  static_cast<unsigned long long>(s.stamp().sequence_number()),
                  static_cast<unsigned>(s.aircraft_id()), s.position_ned_m()[0]);
    }
  }
  fdds::SubscriptionMatchedStatus mi, ms;
  interop->get_subscription_matched_status(mi);
  state->get_subscription_matched_status(ms);
  std::printf("interop matched %d samples %u\n", mi.total_count, interop_samples);
  std::printf("appendable matched %d samples %u\n", ms.total_count, state_samples);
  std::fflush(stdout);
  p->delete_contained_entities();
  factory->delete_participant(p);
  return 0;
}
