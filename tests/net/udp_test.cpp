// UDP endpoints on loopback.
#include <gtest/gtest.h>

#include <utility>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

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
  boost::asio::io_context io;
  net::SteadyClock clock;
  int ticks = 0;
  auto t0 = clock.now();
  net::AsioPeriodicTimer timer(io, clock, std::chrono::milliseconds(5), [&](net::Nanoseconds) {
    if (++ticks == 40) {
      io.stop();
    }
  });
  timer.start();
  io.run();
  auto elapsed = clock.now() - t0;
  EXPECT_EQ(ticks, 40);
  // 39 periods after the first tick; absolute scheduling, so no accumulated drift.
  EXPECT_GE(elapsed, std::chrono::milliseconds(39 * 5));
  EXPECT_LT(elapsed, std::chrono::milliseconds(39 * 5 + 2000));  // generous: CI runs tests side by side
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
