#pragma once
// Clocks, periodic loops and deadlines.
//
// Models and solvers never read the wall clock; executables inject a Clock.
// SteadyClock is CLOCK_MONOTONIC (shared by every process on a host, so
// header wall times compare across processes). SteppedClock only moves when
// told to or when something sleeps on it: a headless run on it takes no wall
// time to "wait", and a test controls time exactly.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>

namespace pilcfd::net {

using Nanoseconds = std::chrono::nanoseconds;

// Offset injection, a test / lab tool: PILCFD_CLOCK_OFFSET_NS shifts every
// SteadyClock of the process by that many nanoseconds (now() + offset; a
// sleep_until(t) sleeps until the same instant as before), so the header
// wall times, PilotInput's inceptor sample times and the clock-probe replies
// all read as another host's clock would. Pacing and durations are not
// changed. The monitor's offset estimate must recover it (docs/monitor.md).
inline constexpr const char* k_clock_offset_variable = "PILCFD_CLOCK_OFFSET_NS";
inline constexpr std::int64_t k_max_clock_offset_ns = 86'400'000'000'000;  // one day
// A whole number of ns in [-k_max_clock_offset_ns, k_max_clock_offset_ns]
// (a leading '+' allowed); throws std::invalid_argument naming the variable,
// the value and the range.
Nanoseconds parse_clock_offset(std::string_view text);
// The process's offset: the variable read once, at the first call (0 when
// unset). Throws as parse_clock_offset for a bad value, at every call: the
// programs call it first thing, so a bad value is refused before any work.
Nanoseconds injected_clock_offset();

class Clock {
 public:
  virtual ~Clock() = default;
  // Time since the clock's epoch, ns.
  virtual Nanoseconds now() const = 0;
  // Blocks until now() >= t (a stepped clock jumps to t).
  virtual void sleep_until(Nanoseconds t) = 0;
  // True for clocks that follow real time (a realtime-paced loop needs one).
  virtual bool is_wall_clock() const = 0;
};

// CLOCK_MONOTONIC, shifted by the injected offset (0 unless
// PILCFD_CLOCK_OFFSET_NS is set).
class SteadyClock final : public Clock {
 public:
  SteadyClock();  // the process's injected offset
  explicit SteadyClock(Nanoseconds offset) : m_offset(offset) {}
  Nanoseconds now() const override;
  void sleep_until(Nanoseconds t) override;
  bool is_wall_clock() const override { return true; }
  Nanoseconds offset() const { return m_offset; }

 private:
  Nanoseconds m_offset;
};

class SteppedClock final : public Clock {
 public:
  explicit SteppedClock(Nanoseconds start = Nanoseconds{0}) : m_now(start) {}
  Nanoseconds now() const override { return m_now; }
  void sleep_until(Nanoseconds t) override;
  bool is_wall_clock() const override { return false; }
  void advance(Nanoseconds dt);
  void set(Nanoseconds t);

 private:
  Nanoseconds m_now;
};

// A point in time on a Clock after which something has timed out.
class Deadline {
 public:
  Deadline(const Clock& clock, Nanoseconds timeout) : m_clock(&clock), m_at(clock.now() + timeout) {}
  bool expired() const { return m_clock->now() >= m_at; }
  Nanoseconds remaining() const;
  Nanoseconds at() const { return m_at; }

 private:
  const Clock* m_clock;
  Nanoseconds m_at;
};

// Fixed-rate loop: tick k is due at start + k * period. wait_next() sleeps
// until the next tick is due. A tick that starts after its deadline (the due
// time of the tick after it) is a deadline miss. Then, if the loop is at most
// `max_catch_up` periods behind, the following ticks run back to back until
// it is on schedule again (a real-time simulation must not lose time: the
// pilot never flies in slow motion); further behind, it resynchronises to
// the clock instead of bursting (max_catch_up = 0: always resynchronise).
class PeriodicLoop {
 public:
  PeriodicLoop(Clock& clock, Nanoseconds period, std::int64_t max_catch_up = 0);
  // Waits for the next tick; returns the number of whole periods missed (0 on time).
  std::int64_t wait_next();
  std::int64_t ticks() const { return m_ticks; }
  std::int64_t deadline_misses() const { return m_misses; }
  Nanoseconds period() const { return m_period; }
  // Lateness of the last tick against its due time.
  Nanoseconds last_lateness() const { return m_last_lateness; }

 private:
  Clock& m_clock;
  Nanoseconds m_period;
  Nanoseconds m_next;
  std::int64_t m_max_catch_up;
  std::int64_t m_ticks = 0;
  std::int64_t m_misses = 0;
  Nanoseconds m_last_lateness{0};
};

}  // namespace pilcfd::net
