#include "pilcfd/net/clock.hpp"

#include <stdexcept>
#include <thread>
#include <time.h>

namespace pilcfd::net {

Nanoseconds SteadyClock::now() const {
  // CLOCK_MONOTONIC explicitly (std::chrono::steady_clock is the same on
  // Linux/glibc, but the header contract names the POSIX clock).
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Nanoseconds{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec};
}

void SteadyClock::sleep_until(Nanoseconds t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t.count() / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t.count() % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    // EINTR: a signal arrived; sleep again until the absolute time.
  }
}

void SteppedClock::sleep_until(Nanoseconds t) {
  if (t > m_now) {
    m_now = t;
  }
}

void SteppedClock::advance(Nanoseconds dt) {
  if (dt < Nanoseconds{0}) {
    throw std::invalid_argument("SteppedClock::advance: negative step");
  }
  m_now += dt;
}

void SteppedClock::set(Nanoseconds t) {
  if (t < m_now) {
    throw std::invalid_argument("SteppedClock::set: time may not go backwards");
  }
  m_now = t;
}

Nanoseconds Deadline::remaining() const {
  auto r = m_at - m_clock->now();
  return r > Nanoseconds{0} ? r : Nanoseconds{0};
}

PeriodicLoop::PeriodicLoop(Clock& clock, Nanoseconds period, std::int64_t max_catch_up)
    : m_clock(clock), m_period(period), m_next(clock.now()), m_max_catch_up(max_catch_up) {
  if (period <= Nanoseconds{0}) {
    throw std::invalid_argument("PeriodicLoop: period must be positive");
  }
}

std::int64_t PeriodicLoop::wait_next() {
  Nanoseconds now = m_clock.now();
  std::int64_t missed = 0;
  if (now < m_next) {
    m_clock.sleep_until(m_next);
    m_last_lateness = m_clock.now() - m_next;
  } else {
    m_last_lateness = now - m_next;
    if (m_last_lateness >= m_period) {
      missed = m_last_lateness / m_period;
      m_misses += 1;
      if (missed > m_max_catch_up) {
        m_next = now;  // too far behind: resynchronise, no burst of catch-up ticks
      }
    }
  }
  m_next += m_period;
  ++m_ticks;
  return missed;
}

}  // namespace pilcfd::net
