#pragma once
// The topics a sample fuzz input may hold (its first byte picks one) and the
// CDR encapsulation of the bytes after it, shared by the fuzz target and the
// seed writer.
#include <dds/dds.h>

#include <array>
#include <cstdint>

#include "pilcfd/net/messages.hpp"

namespace pilcfd::fuzz {

inline const std::array<const dds_topic_descriptor_t*, 6>& sample_descriptors() {
  static const std::array<const dds_topic_descriptor_t*, 6> d{
      net::TopicTraits<msg::PilotInput>::descriptor(),   net::TopicTraits<msg::AircraftState>::descriptor(),
      net::TopicTraits<msg::RotorSources>::descriptor(), net::TopicTraits<msg::FlowSamples>::descriptor(),
      net::TopicTraits<msg::Telemetry>::descriptor(),    net::TopicTraits<msg::SimCommand>::descriptor()};
  return d;
}

// Second byte of the 4-byte encapsulation header (RTPS 10.5, XTypes 7.6.3.1.2;
// the first byte is 0): the representation and byte order of the payload.
enum Encapsulation : std::uint8_t {
  k_cdr_be = 0x00, k_cdr_le = 0x01,        // XCDR1 (the @final types)
  k_cdr2_be = 0x06, k_cdr2_le = 0x07,      // XCDR2, final
  k_d_cdr2_be = 0x08, k_d_cdr2_le = 0x09,  // XCDR2 with a DHEADER (the @appendable types)
};

}  // namespace pilcfd::fuzz
