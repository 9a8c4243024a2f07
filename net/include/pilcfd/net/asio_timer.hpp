#pragma once
// A periodic Boost.Asio timer driven by a Clock.
//
// On a wall clock the ticks are steady_timer expiries at start + k * period
// (absolute, so they do not drift). On a stepped clock no wall time passes:
// each tick advances the clock to its due time and is posted at once, so an
// Asio-based program (the cockpit bridge) runs its schedule headless and
// deterministic in tests.

#include <utility>  // before Asio: C++20 coroutine support in Boost 1.74 needs it
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdint>
#include <functional>

#include "pilcfd/net/clock.hpp"

namespace pilcfd::net {

class AsioPeriodicTimer {
 public:
  // `on_tick(tick_time)` runs on the io_context's thread for every tick;
  // `missed` counts ticks skipped because the previous handler overran.
  using Handler = std::function<void(Nanoseconds tick_time)>;
  AsioPeriodicTimer(boost::asio::io_context& io, Clock& clock, Nanoseconds period, Handler on_tick);
  void start();
  void stop();
  std::uint64_t ticks() const { return m_ticks; }
  std::uint64_t missed() const { return m_missed; }

 private:
  void schedule();
  void fire();
  boost::asio::io_context& m_io;
  Clock& m_clock;
  Nanoseconds m_period;
  Handler m_on_tick;
  boost::asio::steady_timer m_timer;
  Nanoseconds m_next{0};
  bool m_running = false;
  std::uint64_t m_ticks = 0;
  std::uint64_t m_missed = 0;
};

}  // namespace pilcfd::net
