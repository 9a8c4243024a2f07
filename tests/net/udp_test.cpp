// UDP endpoints on loopback.
#include <gtest/gtest.h>

#include <utility>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <thread>
#include <vector>

#include "pilcfd/net/udp.hpp"

using namespace pilcfd;

TEST(Udp, ParsesEndpointsAndRefusesMalformedOnes) {
  auto e = net::parse_udp_endpoint("127.0.0.1:5500");
  EXPECT_EQ(e.port(), 5500);
  EXPECT_EQ(net::parse_udp_endpoint("localhost:49000").address().to_string(), "127.0.0.1");
  EXPECT_THROW(net::parse_udp_endpoint("127.0.0.1"), std::invalid_argument);
  EXPECT_THROW(net::parse_udp_endpoint("127.0.0.1:0"), std::invalid_argument);
  EXPECT_THROW(net::parse_udp_endpoint("127.0.0.1:70000"), std::invalid_argument);
  EXPECT_THROW(net::parse_udp_endpoint("fgfs-host:5500"), std::invalid_argument);
}

// The loopback default opens no port beyond 127.0.0.1: an image-generator output to a
// loopback destination sends from a socket bound to 127.0.0.1; only a destination on
// another host (configured) gets a socket bound to any address.
TEST(Udp, SenderToLoopbackBindsLoopbackOnly) {
  boost::asio::io_context io;
  net::UdpSender local(io, net::parse_udp_endpoint("127.0.0.1:5500"));
  EXPECT_EQ(local.local_endpoint().address().to_string(), "127.0.0.1");
  EXPECT_NE(local.local_endpoint().port(), 0);
  net::UdpSender remote(io, net::parse_udp_endpoint("10.210.0.2:5500"));  // made, nothing sent
  EXPECT_TRUE(remote.local_endpoint().address().is_unspecified());
}

TEST(Udp, DatagramsArriveInOrderWithOneReceiveOutstanding) {
  boost::asio::io_context io;
  std::vector<std::vector<std::uint8_t>> got;
  net::UdpReceiver rx(io, {boost::asio::ip::make_address_v4("127.0.0.1"), 0},
                      [&](std::span<const std::uint8_t> d, const boost::asio::ip::udp::endpoint&) {
                        got.emplace_back(d.begin(), d.end());
                        if (got.size() == 50) {
                          io.stop();
                        }
                      });
  net::UdpSender tx(io, {boost::asio::ip::make_address_v4("127.0.0.1"), rx.port()});
  for (std::uint8_t i = 0; i < 50; ++i) {
    std::vector<std::uint8_t> d(408, i);  // a FlightGear native-FDM-sized datagram
    ASSERT_TRUE(tx.send(d));
  }
  boost::asio::steady_timer guard(io, std::chrono::seconds(5));
  guard.async_wait([&](const boost::system::error_code&) { io.stop(); });
  io.run();
  ASSERT_EQ(got.size(), 50u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].size(), 408u);
    EXPECT_EQ(got[i][0], i);
  }
  EXPECT_EQ(tx.sent(), 50u);
  EXPECT_EQ(rx.received(), 50u);
}

#include "pilcfd/net/asio_timer.hpp"

TEST(AsioTimer, SteppedClockTicksAtExactTimesWithNoWallTime) {
  boost::asio::io_context io;
  net::SteppedClock clock(std::chrono::milliseconds(100));
  std::vector<net::Nanoseconds> times;
  net::AsioPeriodicTimer timer(io, clock, std::chrono::milliseconds(20), [&](net::Nanoseconds t) {
    times.push_back(t);
    if (times.size() == 50) {
      io.stop();
    }
  });
  timer.start();
  auto wall0 = std::chrono::steady_clock::now();
  io.run();
  EXPECT_LT(std::chrono::steady_clock::now() - wall0, std::chrono::milliseconds(500));
  ASSERT_EQ(times.size(), 50u);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_EQ(times[k], std::chrono::milliseconds(100 + 20 * static_cast<long>(k)));
  }
  EXPECT_EQ(clock.now(), std::chrono::milliseconds(100 + 20 * 49));
}

TEST(AsioTimer, WallClockTicksKeepTheirRate) {
  // Ticks on absolute deadlines do not drift: a handler's own time and each
  // wake-up's lateness delay that tick only. Every handler here takes 1 ms,
  // so a timer that rescheduled from the end of its handler would need at
  // least 99 * (5 + 1) = 594 ms for 100 ticks; on deadlines the run is
  // 99 * 5 = 495 ms plus the last tick's lateness and handler, and 5 ms more
  // for each tick skipped (a wake-up 9 ms late skips one: the timer does not
  // burst to catch up).
  using std::chrono::milliseconds;
  boost::asio::io_context io;
  net::SteadyClock clock;
  std::vector<net::Nanoseconds> due_times;
  auto t0 = clock.now();
  net::AsioPeriodicTimer timer(io, clock, milliseconds(5), [&](net::Nanoseconds due) {
    due_times.push_back(due);
    std::this_thread::sleep_for(milliseconds(1));
    if (due_times.size() == 100) {
      io.stop();
    }
  });
  timer.start();
  io.run();
  auto elapsed = clock.now() - t0;
  ASSERT_EQ(due_times.size(), 100u);
  const auto periods = static_cast<long>(99 + timer.missed());
  EXPECT_EQ(due_times.back() - due_times.front(), milliseconds(5 * periods)) << "due times on the 5 ms grid";
  EXPECT_GE(elapsed, milliseconds(5 * periods + 1));
  // 60 ms above the minimum is the lateness allowed to the last wake-up: on
  // the 2-core CI machine, shared with a coupled CFD run's two busy MPI ranks,
  // a woken thread waits at most a few scheduler periods (CFS's is 12 ms on
  // 2 CPUs). A drifting timer (>= 594 ms without a skip) is outside.
  EXPECT_LT(elapsed, milliseconds(5 * periods + 1 + 60));
}

TEST(AsioTimer, OverrunningHandlerSkipsMissedTicks) {
  boost::asio::io_context io;
  net::SteppedClock clock;
  std::vector<net::Nanoseconds> times;
  net::AsioPeriodicTimer timer(io, clock, std::chrono::milliseconds(10), [&](net::Nanoseconds t) {
    times.push_back(t);
    if (times.size() == 2) {
      clock.advance(std::chrono::milliseconds(35));  // the second handler takes 3.5 periods
    }
    if (times.size() == 4) {
      io.stop();
    }
  });
  timer.start();
  io.run();
  ASSERT_EQ(times.size(), 4u);
  EXPECT_EQ(times[0], std::chrono::milliseconds(0));
  EXPECT_EQ(times[1], std::chrono::milliseconds(10));
  // At 45 ms the ticks due at 20 and 30 are past: skipped; next due 40 (already
  // passing) and then 50.
  EXPECT_EQ(timer.missed(), 2u);
  EXPECT_EQ(times[2], std::chrono::milliseconds(40));
  EXPECT_EQ(times[3], std::chrono::milliseconds(50));
}
