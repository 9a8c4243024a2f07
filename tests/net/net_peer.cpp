// The other process of the net functional tests (and of pilcfd-net-bench's
// echo side is separate). Modes:
//   net_peer echo <family> <count> <timeout_s>   forward each sample of the family
//                                                to "<topic>_echo", header intact
//   net_peer rotor-reply <count> <n_sources> <n_queries> <timeout_s>
//                                                check each RotorSources against
//                                                fill(k) and answer a FlowSamples
//   net_peer wrong-type <seconds>                read Telemetry on the AircraftState topic
//   net_peer participant                         create a participant and exit
// Prints one "key=value ..." result line; exit 0 on success, 1 on a failed
// check, 2 on an error (message on stderr).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "pilcfd/net/entities.hpp"
#include "samples.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;

namespace {

template <class T>
int echo(net::Participant& p, unsigned count, double timeout_s) {
  net::SteadyClock clock;
  net::Topic<T> in(p);
  net::Topic<T> out(p, std::string(net::TopicTraits<T>::name) + "_echo");
  net::Reader<T> reader(p, in);
  net::Writer<T> writer(p, out, clock);
  std::cout << "ready" << std::endl;
  unsigned echoed = 0;
  net::Deadline deadline(clock, std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(timeout_s)));
  while (echoed < count && !deadline.expired()) {
    reader.wait(50ms);
    reader.take([&](const T& s) {
      writer.forward(s);
      ++echoed;
    });
  }
  // Let reliable delivery of the last echoes finish before the writer goes.
  dds_sleepfor(DDS_MSECS(200));
  std::cout << "echoed=" << echoed << " rejected=" << reader.counters().rejected << std::endl;
  return echoed == count ? 0 : 1;
}

int rotor_reply(net::Participant& p, unsigned count, std::size_t n_sources, std::size_t n_queries, double timeout_s) {
  net::SteadyClock clock;
  net::Topic<msg::RotorSources> in(p);
  net::Topic<msg::FlowSamples> out(p);
  net::Reader<msg::RotorSources> reader(p, in);
  net::Writer<msg::FlowSamples> writer(p, out, clock);
  std::cout << "ready" << std::endl;
  unsigned received = 0;
  unsigned intact = 0;
  std::vector<msg::Vec3f> velocities(n_queries);
  net::Deadline deadline(clock, std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(timeout_s)));
  while (received < count && !deadline.expired()) {
    reader.wait(50ms);
    reader.take([&](const msg::RotorSources& s) {
      ++received;
      auto k = static_cast<unsigned>(s.header.sequence_number);
      bool ok = test::intact(s, k, n_sources, n_queries);
      intact += ok ? 1 : 0;
      msg::FlowSamples reply{};
      reply.aircraft_id = s.aircraft_id;
      reply.answers_sequence = s.header.sequence_number;
      reply.status = ok ? pilcfd_msg_FLOW_OK : pilcfd_msg_FLOW_FAILED;
      net::view_sequence(reply.velocity_cfd_mps, velocities);
      writer.write(reply, net::Nanoseconds{s.header.sim_time_ns});
    });
  }
  dds_sleepfor(DDS_MSECS(200));
  std::cout << "received=" << received << " intact=" << intact << " lost=" << reader.counters().lost
            << " rejected=" << reader.counters().rejected << std::endl;
  return received == count && intact == count ? 0 : 1;
}

int wrong_type(net::Participant& p, double seconds) {
  net::Topic<msg::Telemetry> topic(p, net::TopicTraits<msg::AircraftState>::name);
  net::Reader<msg::Telemetry> reader(p, topic);
  std::cout << "ready" << std::endl;
  unsigned received = 0;
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    reader.wait(50ms);
    reader.take([&](const msg::Telemetry&) { ++received; });
  }
  std::cout << "received=" << received << " mismatches=" << reader.counters().type_mismatches << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) {
      std::cerr << "usage: net_peer echo|rotor-reply|wrong-type|participant ...\n";
      return 2;
    }
    std::string mode = argv[1];
    net::Participant p("net_peer");
    if (mode == "participant") {
      std::cout << "ok domain=" << p.domain_id() << std::endl;
      return 0;
    }
    if (mode == "echo" && argc == 5) {
      std::string family = argv[2];
      auto count = static_cast<unsigned>(std::stoul(argv[3]));
      double timeout = std::stod(argv[4]);
      if (family == "pilot") return echo<msg::PilotInput>(p, count, timeout);
      if (family == "state") return echo<msg::AircraftState>(p, count, timeout);
      if (family == "sources") return echo<msg::RotorSources>(p, count, timeout);
      if (family == "flow") return echo<msg::FlowSamples>(p, count, timeout);
      if (family == "telemetry") return echo<msg::Telemetry>(p, count, timeout);
      if (family == "command") return echo<msg::SimCommand>(p, count, timeout);
    }
    if (mode == "rotor-reply" && argc == 6) {
      return rotor_reply(p, static_cast<unsigned>(std::stoul(argv[2])), std::stoul(argv[3]), std::stoul(argv[4]),
                         std::stod(argv[5]));
    }
    if (mode == "wrong-type" && argc == 3) {
      return wrong_type(p, std::stod(argv[2]));
    }
    std::cerr << "net_peer: bad arguments\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << e.what() << std::endl;
    return 2;
  }
}
