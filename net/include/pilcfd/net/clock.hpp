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

namespace pilcfd::net {

using Nanoseconds = std::chrono::nanoseconds;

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

class SteadyClock final : public Clock {
 public:
  Nanoseconds now() const override;
  void sleep_until(Nanoseconds t) override;
  bool is_wall_clock() const override { return true; }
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
