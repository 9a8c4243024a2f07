#pragma once
// UDP endpoints on Boost.Asio for the image-generator outputs and inputs.
// The io_context is the caller's (the process runs one loop); each receiver
// keeps exactly one receive outstanding and re-arms it after the handler.

#include <utility>  // before Asio: C++20 coroutine support in Boost 1.74 needs it
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace pilcfd::net {

// Parses "host:port" (IPv4 dotted or "localhost"); throws std::invalid_argument
// naming the text on a malformed value.
boost::asio::ip::udp::endpoint parse_udp_endpoint(const std::string& host_port);

class UdpSender {
 public:
  // The socket is bound to 127.0.0.1 (an ephemeral port) when the destination is a loopback
  // address, so that a loopback set-up opens no port on another interface; to any address
  // otherwise (the route picks the interface that reaches the destination).
  UdpSender(boost::asio::io_context& io, boost::asio::ip::udp::endpoint destination);
  // Sends one datagram synchronously (UDP sends do not block on loopback or a
  // LAN in practice); returns false and counts an error instead of throwing
  // when the destination is unreachable (an image generator not started yet).
  bool send(std::span<const std::uint8_t> datagram);
  std::uint64_t sent() const { return m_sent; }
  std::uint64_t errors() const { return m_errors; }
  const boost::asio::ip::udp::endpoint& destination() const { return m_destination; }
  boost::asio::ip::udp::endpoint local_endpoint() const { return m_socket.local_endpoint(); }

 private:
  boost::asio::ip::udp::socket m_socket;
  boost::asio::ip::udp::endpoint m_destination;
  std::uint64_t m_sent = 0;
  std::uint64_t m_errors = 0;
};

class UdpReceiver {
 public:
  using Handler = std::function<void(std::span<const std::uint8_t>, const boost::asio::ip::udp::endpoint&)>;
  // Binds `local` (port 0 picks a free port) and starts receiving.
  UdpReceiver(boost::asio::io_context& io, boost::asio::ip::udp::endpoint local, Handler handler,
              std::size_t max_datagram = 65536);
  std::uint16_t port() const { return m_socket.local_endpoint().port(); }
  void close();
  std::uint64_t received() const { return m_received; }

 private:
  void arm();
  boost::asio::ip::udp::socket m_socket;
  Handler m_handler;
  std::vector<std::uint8_t> m_buffer;
  boost::asio::ip::udp::endpoint m_sender;
  std::uint64_t m_received = 0;
};

}  // namespace pilcfd::net
