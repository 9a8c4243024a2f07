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
