#include "pilcfd/net/clock.hpp"

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <time.h>

namespace pilcfd::net {

Nanoseconds parse_clock_offset(std::string_view text) {
  auto refuse = [&](const char* why) {
    return std::invalid_argument(std::string(k_clock_offset_variable) + "=" + std::string(text) + ": " + why +
                                 "; it must be a whole number of nanoseconds in [-" +
                                 std::to_string(k_max_clock_offset_ns) + ", " + std::to_string(k_max_clock_offset_ns) +
                                 "] (a test / lab tool: it shifts this process's stamped wall times)");
  };
  std::int64_t v = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars takes no '+'
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != end) throw refuse("not an integer");
  if (ec == std::errc::result_out_of_range || v < -k_max_clock_offset_ns || v > k_max_clock_offset_ns) {
    throw refuse("out of range");
  }
  return Nanoseconds{v};
}

Nanoseconds injected_clock_offset() {
  // Read once: every SteadyClock of the process gets the same offset, and a
  // refused value is refused the same way at every call.
  static const std::optional<Nanoseconds> offset = [] () -> std::optional<Nanoseconds> {
    const char* text = std::getenv(k_clock_offset_variable);
    if (text == nullptr) return Nanoseconds{0};
    try {
      return parse_clock_offset(text);
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
  }();
  if (!offset) {
    parse_clock_offset(std::getenv(k_clock_offset_variable));  // throws with the message
  }
  return *offset;
}

SteadyClock::SteadyClock() : m_offset(injected_clock_offset()) {}

Nanoseconds SteadyClock::now() const {
  // CLOCK_MONOTONIC explicitly (std::chrono::steady_clock is the same on
  // Linux/glibc, but the header contract names the POSIX clock).
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Nanoseconds{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec} + m_offset;
}

void SteadyClock::sleep_until(Nanoseconds t) {
  const Nanoseconds monotonic = t - m_offset;
  if (monotonic.count() <= 0) return;  // before the clock's epoch: long past
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(monotonic.count() / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(monotonic.count() % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    // A signal arrived; sleep again until the absolute time.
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
