#include "pilcfd/net/clock_probe.hpp"

#include <unistd.h>

#include <algorithm>
#include <climits>

namespace pilcfd::net {

namespace {
// How long a thread sleeps before it looks at its stop flag again; the
// destructor wakes it at once through the WaitSet's guard condition.
constexpr auto k_idle_wait = std::chrono::seconds(1);
// Replies to probes older than this many probes are refused (a reply that
// late is useless: its delay would be seconds).
constexpr std::size_t k_sent_kept = 64;
}  // namespace

std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "";
  return name;
}

ClockResponder::ClockResponder(Participant& p, const Clock& clock)
    : m_clock(clock),
      m_source_id(p.source_id()),
      m_host(host_name()),
      m_process(p.process_name()),
      m_probes(p),
      m_replies(p, clock),
      m_waitset(p) {
  m_waitset.attach(m_probes, 1);
  m_thread = std::thread([this] { run(); });
}

ClockResponder::~ClockResponder() {
  m_stopping = true;
  m_waitset.wake();
  m_thread.join();
}

void ClockResponder::run() {
  while (!m_stopping) {
    m_waitset.wait(k_idle_wait);
    m_probes.take([&](const msg::ClockProbe& probe) {
      const std::int64_t t2 = m_clock.now().count();
      msg::ClockReply r{};
      r.replier_id = m_source_id;
      r.requester_id = probe.requester_id;
      r.probe_sequence = probe.probe_sequence;
      r.t1_ns = probe.t1_ns;
      r.t2_ns = t2;
      set_string(r.host, m_host);
      set_string(r.process, m_process);
      r.t3_ns = m_clock.now().count();
      m_replies.write(r, Nanoseconds{0});
      ++m_answered;
    });
  }
}

ClockProber::ClockProber(Participant& p, const Clock& clock, Nanoseconds period)
    : m_clock(clock),
      m_period(period),
      m_source_id(p.source_id()),
      m_probes(p, clock),
      m_replies(p),
      m_waitset(p) {
  m_waitset.attach(m_replies, 1);
  m_thread = std::thread([this] { run(); });
}

ClockProber::~ClockProber() {
  m_stopping = true;
  m_waitset.wake();
  m_thread.join();
}

std::vector<ClockExchange> ClockProber::take_exchanges() {
  std::lock_guard guard(m_mutex);
  std::vector<ClockExchange> out;
  out.swap(m_done);
  return out;
}

void ClockProber::run() {
  std::uint64_t sequence = 0;
  Nanoseconds next = m_clock.now();
  while (!m_stopping) {
    if (m_clock.now() >= next) {
      msg::ClockProbe probe{};
      probe.requester_id = m_source_id;
      probe.probe_sequence = ++sequence;
      probe.t1_ns = m_clock.now().count();
      m_probes.write(probe, Nanoseconds{0});
      m_sent.emplace_back(probe.probe_sequence, probe.t1_ns);
      if (m_sent.size() > k_sent_kept) m_sent.pop_front();
      next += m_period;
      if (next <= m_clock.now()) next = m_clock.now() + m_period;  // after a stall: no burst
    }
    m_waitset.wait(std::max(Nanoseconds{0}, next - m_clock.now()));
    std::vector<ClockExchange> got;
    m_replies.take([&](const msg::ClockReply& r) {
      const std::int64_t t4 = m_clock.now().count();
      if (r.requester_id != m_source_id) return;  // another monitor's
      auto sent = std::find_if(m_sent.begin(), m_sent.end(), [&](const auto& s) { return s.first == r.probe_sequence; });
      if (sent == m_sent.end() || sent->second != r.t1_ns || r.replier_id != r.header.source_id) {
        ++m_refused;
        return;
      }
      got.push_back({r.replier_id, r.host, r.process, r.probe_sequence, sent->second, r.t2_ns, r.t3_ns, t4});
    });
    if (!got.empty()) {
      std::lock_guard guard(m_mutex);
      m_done.insert(m_done.end(), got.begin(), got.end());
      if (m_done.size() > 4096) m_done.erase(m_done.begin(), m_done.end() - 4096);  // nobody takes them
    }
  }
}

}  // namespace pilcfd::net
