#pragma once
// What the monitor's functional tests share: a free loopback port, a small
// HTTP GET client (Boost.Beast), Prometheus sample lookup, JSON files.

#include <utility>  // before Asio: C++20 coroutine support in Boost 1.74 needs it
#include <boost/asio/connect.hpp>
#include <boost/asio/write.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

namespace pilcfd::test {

// A port nobody listens on now (the kernel's choice for port 0).
inline std::uint16_t free_port() {
  boost::asio::io_context io;
  boost::asio::ip::tcp::acceptor a(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
  return a.local_endpoint().port();
}

struct HttpResult {
  unsigned status = 0;
  std::string content_type;
  std::string body;
};

// GET http://127.0.0.1:port/target; nullopt when nothing answers.
inline std::optional<HttpResult> http_get(std::uint16_t port, const std::string& target) {
  namespace http = boost::beast::http;
  try {
    boost::asio::io_context io;
    boost::asio::ip::tcp::socket socket(io);
    socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    req.set(http::field::user_agent, "pilcfd-monitor-test");
    http::write(socket, req);
    boost::beast::flat_buffer buffer;
    http::response<http::string_body> res;
    http::read(socket, buffer, res);
    return HttpResult{res.result_int(), std::string(res[http::field::content_type]), res.body()};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Sends raw bytes to 127.0.0.1:port and returns what comes back before the
// server closes (or 2 s pass): for malformed requests.
inline std::string raw_exchange(std::uint16_t port, const std::string& bytes) {
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket socket(io);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  boost::system::error_code ec;
  boost::asio::write(socket, boost::asio::buffer(bytes), ec);  // the server may close early (oversized request)
  socket.shutdown(boost::asio::ip::tcp::socket::shutdown_send, ec);
  std::string reply;
  char buf[4096];
  timeval tv{2, 0};
  setsockopt(socket.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  for (;;) {
    std::size_t n = socket.read_some(boost::asio::buffer(buf), ec);
    if (ec || n == 0) break;
    reply.append(buf, n);
  }
  return reply;
}

// Waits until `pred(body of GET target)` holds; false on timeout.
template <class Pred>
bool wait_for_http(std::uint16_t port, const std::string& target, std::chrono::milliseconds timeout, Pred pred) {
  auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    auto r = http_get(port, target);
    if (r && r->status == 200 && pred(r->body)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// The value of the Prometheus sample `name{labels}` (exact text up to the
// space before the value); nullopt when absent.
inline std::optional<double> prom_value(const std::string& text, const std::string& sample) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.size() > sample.size() && line.compare(0, sample.size(), sample) == 0 && line[sample.size()] == ' ') {
      std::string v = line.substr(sample.size() + 1);
      return v == "NaN" ? std::nan("") : std::stod(v);
    }
  }
  return std::nullopt;
}

inline nlohmann::json read_json(const std::filesystem::path& f) {
  std::ifstream in(f);
  if (!in) throw std::runtime_error(f.string() + ": cannot open");
  return nlohmann::json::parse(in);
}

inline std::filesystem::path fresh_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("pilcfd_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace pilcfd::test
