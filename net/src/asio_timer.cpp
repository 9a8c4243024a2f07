#include "pilcfd/net/asio_timer.hpp"

#include <boost/asio/post.hpp>
#include <stdexcept>

namespace pilcfd::net {

AsioPeriodicTimer::AsioPeriodicTimer(boost::asio::io_context& io, Clock& clock, Nanoseconds period,
                                     Handler on_tick)
    : m_io(io), m_clock(clock), m_period(period), m_on_tick(std::move(on_tick)), m_timer(io) {
  if (period <= Nanoseconds{0}) {
    throw std::invalid_argument("AsioPeriodicTimer: period must be positive");
  }
}

void AsioPeriodicTimer::start() {
  m_running = true;
  m_next = m_clock.now();
  schedule();
}

void AsioPeriodicTimer::stop() {
  m_running = false;
  m_timer.cancel();
}

void AsioPeriodicTimer::schedule() {
  if (!m_running) {
    return;
  }
  if (!m_clock.is_wall_clock()) {
    boost::asio::post(m_io, [this] {
      m_clock.sleep_until(m_next);
      fire();
    });
    return;
  }
  // Map the Clock's due time onto the steady clock Asio waits on.
  auto wait = m_next - m_clock.now();
  m_timer.expires_after(wait > Nanoseconds{0} ? wait : Nanoseconds{0});
  m_timer.async_wait([this](const boost::system::error_code& err) {
    if (!err) {
      fire();
    }
  });
}

void AsioPeriodicTimer::fire() {
  if (!m_running) {
    return;
  }
  Nanoseconds due = m_next;
  ++m_ticks;
  m_on_tick(due);
  m_next += m_period;
  Nanoseconds now = m_clock.now();
  if (now >= m_next + m_period) {
    // The handler overran by more than a period: skip the ticks already past.
    auto behind = (now - m_next) / m_period;
    m_missed += static_cast<std::uint64_t>(behind);
    m_next += behind * m_period;
  }
  schedule();
}

}  // namespace pilcfd::net
