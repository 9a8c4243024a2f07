#pragma once
// The Fast DDS participant of the interop profile's tools: UDPv4 on one
// interface (the address used and announced), unicast discovery to initial
// peers, no shared memory, no multicast (loopback and the namespace lab have
// none; Fast DDS's shared-memory transport is its own, Cyclone has no part in
// it). A peer locator's port is left 0: Fast DDS probes the well-known
// discovery ports of participant indices 0..peer_range-1 on it, as Cyclone's
// configurations do (MaxAutoParticipantIndex).

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pilcfd::fastdds {

inline eprosima::fastdds::dds::DomainParticipantQos participant_qos(const std::string& name,
                                                                    const std::string& interface,
                                                                    const std::vector<std::string>& peers,
                                                                    std::uint32_t peer_range) {
  namespace rtps = eprosima::fastrtps::rtps;
  eprosima::fastdds::dds::DomainParticipantQos q = eprosima::fastdds::dds::PARTICIPANT_QOS_DEFAULT;
  q.name(name);
  q.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back(interface);
  udp->maxInitialPeersRange = peer_range;
  q.transport().user_transports.push_back(udp);
  for (const auto& p : peers) {
    rtps::Locator_t l;
    l.kind = LOCATOR_KIND_UDPv4;
    rtps::IPLocator::setIPv4(l, p);
    q.wire_protocol().builtin.initialPeersList.push_back(l);
  }
  return q;
}

}  // namespace pilcfd::fastdds
