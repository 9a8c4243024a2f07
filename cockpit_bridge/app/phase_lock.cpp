#include "phase_lock.hpp"

#include <boost/asio/post.hpp>
#include <chrono>
#include <cstdlib>

#include "node_support.hpp"

namespace pilcfd::cockpit_app {

namespace {

using namespace std::chrono_literals;

// The flight model's step (AircraftState period), the phase tolerance and
// how often the schedule may be moved.
constexpr net::Nanoseconds k_state_period = 10ms;
constexpr net::Nanoseconds k_phase_tolerance = 1ms;
constexpr net::Nanoseconds k_relock_interval = 2s;

}  // namespace

PhaseLock::PhaseLock(boost::asio::io_context& io, net::Clock& clock, double sample_lead_ms)
    : m_io(io), m_clock(clock), m_sample_lead_ms(sample_lead_ms), m_state_phase(k_state_period.count()), m_move_timer(io) {}

void PhaseLock::check(net::Nanoseconds due, net::AsioPeriodicTimer& schedule) {
  if (m_sample_lead_ms <= 0.0 || m_moving) return;
  auto phase = m_state_phase.phase_ns();
  if (!phase) return;
  const std::int64_t period = k_state_period.count();
  const auto lead = std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double, std::milli>(m_sample_lead_ms));
  const std::int64_t want = ((*phase - lead.count()) % period + period) % period;
  const std::int64_t err = cockpit::circular_difference(due.count(), want, period);
  if (std::llabs(err) <= k_phase_tolerance.count()) return;
  net::Nanoseconds now = m_clock.now();
  if (m_last_relock.count() != 0 && now - m_last_relock < k_relock_interval) return;
  // The next time at the wanted phase, at least a millisecond ahead.
  std::int64_t next = now.count() + 1'000'000;
  next += ((want - next) % period + period) % period;
  m_moving = true;
  boost::asio::post(m_io, [this, &schedule, next, err] {
    schedule.stop();
    m_move_timer.expires_after(net::Nanoseconds{next} - m_clock.now());
    m_move_timer.async_wait([this, &schedule, err](const boost::system::error_code& e) {
      m_moving = false;
      if (e || m_cancelled) return;
      schedule.start();  // tick 0 now: the schedule continues from here
      m_last_relock = m_clock.now();
      ++m_relocks;
      report("inceptor schedule phase-locked to the flight model's steps (moved " +
             format_number("%.1f", static_cast<double>(-err) * 1e-6) + " ms; samples " +
             format_number("%g", m_sample_lead_ms) + " ms before each state)");
    });
  });
}

void PhaseLock::cancel() {
  m_cancelled = true;
  m_move_timer.cancel();
}

}  // namespace pilcfd::cockpit_app
