#pragma once
// The clock-probe exchange (idl/clock_probe.idl): how the monitor estimates
// each process's clock offset from its own, NTP-style.
//
//   requester (ClockProber)               replier (ClockResponder)
//   t1 = now, write ClockProbe  ------->  take it: t2 = now
//                                          t3 = now, write ClockReply(t1, t2, t3)
//   take it: t4 = now           <-------
//
// t1, t4 are on the requester's clock, t2, t3 on the replier's (each its
// Clock, the one its headers are stamped with). The estimate from them is
// the monitor's (monitor/include/pilcfd/monitor/clock_offsets.hpp).
//
// Both run on their own thread, which sleeps on a WaitSet (the responder
// until a probe comes, the prober until a reply comes or the next probe is
// due), so a time is stamped as soon as the sample is there, whatever the
// process's own loop is doing, and nothing spins. Each owns its reader and
// writer; the thread is stopped and joined by the destructor. A process
// adds a responder with one line beside its participant:
//
//   net::ClockResponder m_clock_responder{m_participant, m_clock};

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pilcfd/net/entities.hpp"

namespace pilcfd::net {

// This host's name (gethostname), "" if it has none.
std::string host_name();

class ClockResponder {
 public:
  ClockResponder(Participant& p, const Clock& clock);
  ~ClockResponder();
  ClockResponder(const ClockResponder&) = delete;
  ClockResponder& operator=(const ClockResponder&) = delete;
  // Probes answered so far (thread-safe).
  std::uint64_t answered() const { return m_answered.load(); }

 private:
  void run();

  const Clock& m_clock;
  std::uint32_t m_source_id;
  std::string m_host, m_process;
  Subscription<msg::ClockProbe> m_probes;
  Publication<msg::ClockReply> m_replies;
  WaitSet m_waitset;
  std::atomic<bool> m_stopping{false};
  std::atomic<std::uint64_t> m_answered{0};
  std::thread m_thread;  // last: started once everything above exists
};

// One completed exchange, as the requester saw it.
struct ClockExchange {
  std::uint32_t replier_id = 0;  // the replier's source id
  std::string host, process;     // the replier's
  std::uint64_t probe_sequence = 0;
  std::int64_t t1_ns = 0, t2_ns = 0, t3_ns = 0, t4_ns = 0;
};

class ClockProber {
 public:
  // Sends a probe every `period` (to every responder in the domain at once).
  ClockProber(Participant& p, const Clock& clock, Nanoseconds period = std::chrono::milliseconds(250));
  ~ClockProber();
  ClockProber(const ClockProber&) = delete;
  ClockProber& operator=(const ClockProber&) = delete;
  // The exchanges completed since the last call (thread-safe).
  std::vector<ClockExchange> take_exchanges();
  // Replies refused: not to one of our recent probes, or t1 not the one sent.
  std::uint64_t refused_replies() const { return m_refused.load(); }

 private:
  void run();

  const Clock& m_clock;
  Nanoseconds m_period;
  std::uint32_t m_source_id;
  Publication<msg::ClockProbe> m_probes;
  Subscription<msg::ClockReply> m_replies;
  WaitSet m_waitset;
  std::atomic<bool> m_stopping{false};
  std::atomic<std::uint64_t> m_refused{0};
  // The prober thread's own: the t1 of the last probes sent, by sequence.
  std::deque<std::pair<std::uint64_t, std::int64_t>> m_sent;
  std::mutex m_mutex;  // guards m_done
  std::vector<ClockExchange> m_done;
  std::thread m_thread;
};

}  // namespace pilcfd::net
