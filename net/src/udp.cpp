#include "pilcfd/net/udp.hpp"

#include <boost/asio/buffer.hpp>
#include <charconv>
#include <stdexcept>

namespace pilcfd::net {

namespace asio = boost::asio;
using asio::ip::udp;

udp::endpoint parse_udp_endpoint(const std::string& host_port) {
  auto colon = host_port.rfind(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument("\"" + host_port + "\" is not host:port");
  }
  std::string host = host_port.substr(0, colon);
  unsigned port = 0;
  const char* b = host_port.data() + colon + 1;
  const char* e = host_port.data() + host_port.size();
  auto [p, ec] = std::from_chars(b, e, port);
  if (ec != std::errc() || p != e || port == 0 || port > 65535) {
    throw std::invalid_argument("\"" + host_port + "\": port must be 1..65535");
  }
  if (host == "localhost") {
    host = "127.0.0.1";
  }
  boost::system::error_code err;
  auto addr = asio::ip::make_address_v4(host, err);
  if (err) {
    throw std::invalid_argument("\"" + host_port + "\": \"" + host + "\" is not an IPv4 address");
  }
  return {addr, static_cast<unsigned short>(port)};
}

namespace {
udp::endpoint sender_local_endpoint(const udp::endpoint& destination) {
  if (destination.address().is_loopback()) {
    return {asio::ip::address_v4::loopback(), 0};
  }
  return {udp::v4(), 0};
}
}  // namespace

UdpSender::UdpSender(asio::io_context& io, udp::endpoint destination)
    : m_socket(io, sender_local_endpoint(destination)), m_destination(destination) {}

bool UdpSender::send(std::span<const std::uint8_t> datagram) {
  boost::system::error_code err;
  m_socket.send_to(asio::buffer(datagram.data(), datagram.size()), m_destination, 0, err);
  if (err) {
    ++m_errors;
    return false;
  }
  ++m_sent;
  return true;
}

UdpReceiver::UdpReceiver(asio::io_context& io, udp::endpoint local, Handler handler, std::size_t max_datagram)
    : m_socket(io, local), m_handler(std::move(handler)), m_buffer(max_datagram) {
  arm();
}

void UdpReceiver::arm() {
  m_socket.async_receive_from(asio::buffer(m_buffer), m_sender,
                              [this](const boost::system::error_code& err, std::size_t n) {
                                if (err == asio::error::operation_aborted) {
                                  return;  // closed
                                }
                                if (!err) {
                                  ++m_received;
                                  m_handler(std::span<const std::uint8_t>(m_buffer.data(), n), m_sender);
                                }
                                if (m_socket.is_open()) {
                                  arm();
                                }
                              });
}

void UdpReceiver::close() {
  boost::system::error_code ignored;
  m_socket.close(ignored);
}

}  // namespace pilcfd::net
