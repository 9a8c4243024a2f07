#pragma once
// Clock offsets across hosts, from the clock-probe exchanges
// (net/include/pilcfd/net/clock_probe.hpp): the monitor writes t1, the
// replier stamps t2 (probe taken) and t3 (reply written) on its own clock,
// the monitor takes the reply at t4. As in NTP (RFC 5905, section 8):
//
//     offset theta = ((t2 - t1) + (t3 - t4)) / 2    the replier's clock minus the monitor's
//     delay  delta = (t4 - t1) - (t3 - t2)          the time on the wire both ways
//
// Whatever the split of delta between the two directions, the true offset
// lies within delta / 2 of theta (the probe cannot arrive before it was sent
// nor the reply after it was taken). So the estimate is the minimum-delay
// filter: of the last k_window exchanges, the theta of the one with the
// smallest delta, and its uncertainty
//
//     u = delta_min / 2 + spread,
//
// spread = the standard deviation of theta over the k_spread lowest-delay
// exchanges of the window (the clocks' drift over the window, or a stamp
// taken late, shows there). A time w from the replier is w - theta on the
// monitor's clock, within u.
//
// Plain: every time is given by the caller (tests feed synthetic exchanges).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pilcfd::monitor {

struct ClockReplyRecord {
  std::uint32_t replier_id = 0;  // the replier's source id (its headers' source_id)
  std::string host, process;
  std::int64_t t1_ns = 0, t2_ns = 0, t3_ns = 0, t4_ns = 0;
};

struct OffsetEstimate {
  double offset_ms = 0;       // the replier's clock minus the monitor's
  double uncertainty_ms = 0;  // delay_ms / 2 + spread_ms
  double delay_ms = 0;        // the smallest round-trip delay of the window
  double spread_ms = 0;
  std::size_t window = 0;     // exchanges in the window
};

class OffsetEstimator {
 public:
  static constexpr std::size_t k_window = 32;  // 8 s of probes at 4 Hz
  static constexpr std::size_t k_spread = 8;
  // Adds one exchange; false (and counted) when its delay is negative or
  // t3 < t2: stamps that cannot be (a clock stepped), kept out of the window.
  bool add(std::int64_t t1_ns, std::int64_t t2_ns, std::int64_t t3_ns, std::int64_t t4_ns);
  const std::optional<OffsetEstimate>& estimate() const { return m_estimate; }
  std::uint64_t refused() const { return m_refused; }
  std::uint64_t exchanges() const { return m_exchanges; }

 private:
  struct Exchange {
    double offset_ns, delay_ns;
  };
  std::deque<Exchange> m_window;
  std::optional<OffsetEstimate> m_estimate;
  std::uint64_t m_refused = 0, m_exchanges = 0;
};

// Every replier's estimate, by source id, and their grouping by host.
class ClockOffsets {
 public:
  void on_reply(const ClockReplyRecord& r);
  // The estimate of the process with this source id; nullopt before its first reply.
  std::optional<OffsetEstimate> of(std::uint32_t source_id) const;

  struct ProcessOffset {
    std::string process;
    std::uint32_t source_id = 0;
    OffsetEstimate estimate;
    std::uint64_t exchanges = 0, refused = 0;
  };
  struct HostOffset {
    std::string host;
    OffsetEstimate estimate;  // its process with the smallest uncertainty
    // Every process of the host agrees with that estimate within the two
    // uncertainties (one clock per host); false when one was shifted alone.
    bool consistent = true;
    std::vector<ProcessOffset> processes;
  };
  // By host name, processes by name.
  std::vector<HostOffset> hosts() const;

 private:
  struct Replier {
    std::string host, process;
    OffsetEstimator estimator;
  };
  std::map<std::uint32_t, Replier> m_repliers;
};

}  // namespace pilcfd::monitor
