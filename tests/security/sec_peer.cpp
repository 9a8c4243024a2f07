// The peers of the DDS Security lab test (secure_lab_test.sh): one participant
// on the configuration in CYCLONEDDS_URI (secure or plain), built on net/ like
// the programs. Modes:
//   sec_peer watch <seconds> [wait_s] read AircraftState and Telemetry; report how many states
//                                     came, the largest pilot_input_sequence the sim applied, how
//                                     many states said inceptor_hold, and the sim's
//                                     pilot_inputs_received counter (its Telemetry). With wait_s,
//                                     first waits (at most wait_s) for an AircraftState writer to
//                                     match and prints "watching" when the window starts
//   sec_peer pilot <seconds>          publish PilotInput at 50 Hz, reading AircraftState
//   sec_peer inject <seconds>         try what an intruder would: read AircraftState, publish
//                                     PilotInput at 50 Hz and SimCommand CMD_STOP to "*"
//   sec_peer command <kind> <seconds> publish one SimCommand (run, pause, stop) to "*" once a
//                                     reader matched (or after <seconds>), then linger 1 s
//   sec_peer grants                   try a writer and a reader of each of the nine topics, each
//                                     on a participant of its own, and report which Cyclone
//                                     allowed: "pub=T1,T2 sub=T3,..." (topic names without
//                                     "pilcfd_"): the six of the coupled run, AircraftStateInterop,
//                                     and the clock topics ClockProbe and ClockReply by name only
//                                     (a stand-in type: Cyclone's access control looks at the
//                                     topic's name, never its type, so the grants can be tested
//                                     before, or without, the programs that use the topics)
// Each writer or reader that Cyclone refuses is reported as "<name>=refused" (with the call
// and return code) and the mode goes on with what it has. Prints one "key=value ..." line;
// exit 0, or 2 on an error (message on stderr).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>

#include "pilcfd/net/entities.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;

namespace {

net::Nanoseconds seconds_of(double s) {
  return std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(s));
}

// A topic and its reader or writer, or what Cyclone refused (it checks the grant when the
// topic is created, and again for the reader or writer).
template <class T, class E>
struct Endpoint {
  std::unique_ptr<net::Topic<T>> topic;
  std::unique_ptr<E> entity;
  explicit operator bool() const { return entity != nullptr; }
  E* operator->() const { return entity.get(); }
};

template <class T, class E, class... A>
Endpoint<T, E> try_create(std::ostringstream& report, const char* name, net::Participant& p, A&&... args) {
  Endpoint<T, E> ep;
  try {
    ep.topic = std::make_unique<net::Topic<T>>(p);
    ep.entity = std::make_unique<E>(p, *ep.topic, std::forward<A>(args)...);
    report << name << "=ok ";
  } catch (const net::DdsError& e) {
    report << name << "=refused(" << e.call() << ":" << dds_strretcode(e.retcode()) << ") ";
    ep.entity.reset();
  }
  return ep;
}

template <class T>
using ReaderOf = Endpoint<T, net::Reader<T>>;
template <class T>
using WriterOf = Endpoint<T, net::Writer<T>>;

struct Watch {
  ReaderOf<msg::AircraftState> state;
  ReaderOf<msg::Telemetry> telemetry;
  std::uint64_t states = 0, holds = 0, max_pilot_sequence = 0;
  long long sim_pilot_inputs = -1;  // -1: no Telemetry of the sim seen

  Watch(net::Participant& p, bool with_telemetry, std::ostringstream& report) {
    state = try_create<msg::AircraftState, net::Reader<msg::AircraftState>>(report, "state_reader", p);
    if (with_telemetry) {
      telemetry = try_create<msg::Telemetry, net::Reader<msg::Telemetry>>(report, "telemetry_reader", p);
    }
  }
  void drain() {
    if (state) {
      state->take([&](const msg::AircraftState& s) {
        ++states;
        holds += s.inceptor_hold ? 1 : 0;
        max_pilot_sequence = std::max<std::uint64_t>(max_pilot_sequence, s.pilot_input_sequence);
      });
    }
    if (telemetry) {
      telemetry->take([&](const msg::Telemetry& t) {
        if (std::string(t.process) != "pilcfd-sim") return;
        for (std::uint32_t i = 0; i < t.counters._length; ++i) {
          if (std::string(t.counters._buffer[i].name) == "pilot_inputs_received") {
            sim_pilot_inputs = static_cast<long long>(t.counters._buffer[i].value);
          }
        }
      });
    }
  }
  void print(std::ostringstream& report) const {
    report << "states=" << states << " holds=" << holds << " max_pilot_sequence=" << max_pilot_sequence
           << " sim_pilot_inputs=" << sim_pilot_inputs << " state_writers=" << (state ? state->matched_writers() : 0u)
           << " ";
  }
};

// Whether Cyclone lets this participant make a writer (or a reader) of T. Each attempt
// has its own participant, so that a topic made for one attempt does not count for the next.
// T is the type of the samples, `topic` the topic's name.
template <class T, bool Write>
bool allowed(const net::Clock& clock, const std::string& topic) {
  net::Participant p("pilcfd-sec-peer-grants-" + topic);
  std::ostringstream ignored;
  Endpoint<T, std::conditional_t<Write, net::Writer<T>, net::Reader<T>>> ep;
  try {
    ep.topic = std::make_unique<net::Topic<T>>(p, topic);
    if constexpr (Write) {
      ep.entity = std::make_unique<net::Writer<T>>(p, *ep.topic, clock);
    } else {
      ep.entity = std::make_unique<net::Reader<T>>(p, *ep.topic);
    }
  } catch (const net::DdsError&) {
    return false;
  }
  return true;
}

template <class T>
void grants_of(const net::Clock& clock, std::string& pub, std::string& sub,
               const std::string& topic = net::TopicTraits<T>::name) {
  const std::string name = topic.substr(topic.find('_') + 1);
  if (allowed<T, true>(clock, topic)) pub += (pub.empty() ? "" : ",") + name;
  if (allowed<T, false>(clock, topic)) sub += (sub.empty() ? "" : ",") + name;
}

int grants() {
  net::SteadyClock clock;
  std::string pub, sub;
  grants_of<msg::PilotInput>(clock, pub, sub);
  grants_of<msg::AircraftState>(clock, pub, sub);
  grants_of<msg::RotorSources>(clock, pub, sub);
  grants_of<msg::FlowSamples>(clock, pub, sub);
  grants_of<msg::Telemetry>(clock, pub, sub);
  grants_of<msg::SimCommand>(clock, pub, sub);
  grants_of<msg::AircraftStateInterop>(clock, pub, sub);
  // The clock topics by name, Telemetry standing in for their types.
  grants_of<msg::Telemetry>(clock, pub, sub, "pilcfd_ClockProbe");
  grants_of<msg::Telemetry>(clock, pub, sub, "pilcfd_ClockReply");
  std::cout << "pub=" << (pub.empty() ? "-" : pub) << " sub=" << (sub.empty() ? "-" : sub) << std::endl;
  return 0;
}

int run(const std::string& mode, int argc, char** argv) {
  if (mode == "grants") return grants();
  net::SteadyClock clock;
  net::Participant p("pilcfd-sec-peer-" + mode);
  std::ostringstream report;

  if (mode == "command") {
    if (argc < 4) throw std::invalid_argument("command <run|pause|stop> <seconds>");
    std::string kind = argv[2];
    double wait_s = std::stod(argv[3]);
    msg::SimCommand c{};
    net::set_string(c.target, "*");
    net::set_string(c.argument, "sec_peer");
    if (kind == "run") c.kind = pilcfd_msg_CMD_RUN;
    else if (kind == "pause") c.kind = pilcfd_msg_CMD_PAUSE;
    else if (kind == "stop") c.kind = pilcfd_msg_CMD_STOP;
    else throw std::invalid_argument("command kind \"" + kind + "\" (run, pause, stop)");
    auto w = try_create<msg::SimCommand, net::Writer<msg::SimCommand>>(report, "command_writer", p, clock);
    if (w) {
      bool matched = w->wait_for_readers(1, std::chrono::milliseconds(static_cast<long>(wait_s * 1000)));
      w->write(c, net::Nanoseconds{0});
      dds_sleepfor(DDS_SECS(1));
      report << "command_readers=" << w->matched_readers() << " matched_in_time=" << matched
             << " commands_written=" << w->written();
    }
    std::cout << report.str() << std::endl;
    return 0;
  }

  if (argc < 3) throw std::invalid_argument(mode + " <seconds>");
  double seconds = std::stod(argv[2]);
  // The monitor role may read Telemetry, the cockpit may not: only watch asks for it.
  Watch watch(p, mode == "watch", report);
  if (mode == "watch" && argc >= 4 && watch.state) {
    auto wait = std::chrono::milliseconds(static_cast<long>(std::stod(argv[3]) * 1000));
    report << "writer_before_window=" << watch.state->wait_for_writers(1, wait) << " ";
    std::cout << "watching" << std::endl;
  }
  WriterOf<msg::PilotInput> pilot;
  WriterOf<msg::SimCommand> command;
  if (mode == "pilot" || mode == "inject") {
    pilot = try_create<msg::PilotInput, net::Writer<msg::PilotInput>>(report, "pilot_writer", p, clock);
  }
  if (mode == "inject") {
    command = try_create<msg::SimCommand, net::Writer<msg::SimCommand>>(report, "command_writer", p, clock);
  } else if (mode != "watch" && mode != "pilot") {
    throw std::invalid_argument("unknown mode \"" + mode + "\" (watch, pilot, inject, command, grants)");
  }

  net::Deadline deadline(clock, seconds_of(seconds));
  net::PeriodicLoop loop(clock, 20ms);
  std::uint64_t commands = 0, ticks = 0;
  while (!deadline.expired()) {
    loop.wait_next();
    ++ticks;
    if (pilot) {
      msg::PilotInput in{};
      in.lateral = 0.1f;
      in.collective = 0.5f;  // in the detent: altitude hold
      in.inceptor_sample_time_ns = clock.now().count();
      pilot->write(in, net::Nanoseconds{0});
    }
    // An intruder repeats its stop command (every 0.5 s), in case the first came before discovery.
    if (command && ticks % 25 == 1) {
      msg::SimCommand c{};
      net::set_string(c.target, "*");
      c.kind = pilcfd_msg_CMD_STOP;
      net::set_string(c.argument, "intruder");
      command->write(c, net::Nanoseconds{0});
      ++commands;
    }
    watch.drain();
  }
  watch.print(report);
  if (pilot) report << "pilot_written=" << pilot->written() << " pilot_readers=" << pilot->matched_readers() << " ";
  if (command) report << "commands_written=" << commands << " command_readers=" << command->matched_readers() << " ";
  std::cout << report.str() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: sec_peer watch <seconds> [wait_s] | pilot|inject <seconds> | command <run|pause|stop> <seconds>"
                 " | grants\n";
    return 2;
  }
  try {
    return run(argv[1], argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "sec_peer " << argv[1] << ": " << e.what() << std::endl;
    return 2;
  }
}
