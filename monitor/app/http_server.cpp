#include "http_server.hpp"

#include <utility>  // before Asio: C++20 coroutine support in Boost 1.74 needs it
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace pilcfd::monitor_app {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

constexpr std::size_t k_max_clients = 64;
constexpr std::size_t k_max_user_agent = 160;

std::string printable(std::string_view s, std::size_t max) {
  std::string out;
  for (char c : s.substr(0, max)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

// One connection: read a request, answer, repeat while keep-alive.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, HttpServer& server) : m_stream(std::move(socket)), m_server(server) {}
  void start() { read(); }

 private:
  void read() {
    m_parser.emplace();
    m_parser->body_limit(8 * 1024);  // GET only: a body is never needed
    m_stream.expires_after(std::chrono::seconds(30));
    http::async_read(m_stream, m_buffer, *m_parser,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      beast::error_code ignored;
      m_stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
      return;  // closed by the client, timed out, or a malformed request: drop the connection
    }
    const auto& req = m_parser->get();
    auto res = std::make_shared<http::response<http::string_body>>();
    res->version(req.version());
    res->set(http::field::server, "pilcfd-monitor");
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      res->result(http::status::method_not_allowed);
      res->set(http::field::allow, "GET, HEAD");
      res->set(http::field::content_type, "text/plain; charset=utf-8");
      res->body() = "only GET and HEAD\n";
    } else {
      std::string target(req.target());
      HttpRequest r;
      auto q = target.find('?');
      r.path = target.substr(0, q);
      r.query = q == std::string::npos ? "" : target.substr(q + 1);
      beast::error_code ignored;
      auto remote = m_stream.socket().remote_endpoint(ignored);
      r.client_address = ignored ? "unknown" : remote.address().to_string();
      auto ua = req[http::field::user_agent];
      r.user_agent = printable(std::string_view(ua.data(), ua.size()), k_max_user_agent);
      HttpReply reply = m_server.serve(r);
      res->result(static_cast<http::status>(reply.status));
      res->set(http::field::content_type, reply.content_type);
      if (reply.no_cache) res->set(http::field::cache_control, "no-store");
      res->body() = std::move(reply.body);
    }
    res->keep_alive(req.keep_alive());
    res->prepare_payload();
    if (req.method() == http::verb::head) res->body().clear();
    http::async_write(m_stream, *res, [self = shared_from_this(), res](beast::error_code wec, std::size_t) {
      if (wec || !res->keep_alive()) {
        beast::error_code ignored;
        self->m_stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }

  beast::tcp_stream m_stream;
  beast::flat_buffer m_buffer;
  std::optional<http::request_parser<http::string_body>> m_parser;
  HttpServer& m_server;
};

}  // namespace

std::pair<std::string, std::uint16_t> parse_listen_address(const std::string& host_port) {
  auto colon = host_port.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == host_port.size()) {
    throw std::invalid_argument("--http " + host_port + ": expected HOST:PORT, e.g. 127.0.0.1:8080");
  }
  std::string host = host_port.substr(0, colon);
  std::string port_text = host_port.substr(colon + 1);
  if (host == "localhost") host = "127.0.0.1";
  boost::system::error_code ec;
  asio::ip::make_address_v4(host, ec);
  if (ec) throw std::invalid_argument("--http " + host_port + ": '" + host + "' is not an IPv4 address");
  if (port_text.find_first_not_of("0123456789") != std::string::npos || port_text.size() > 5 ||
      std::stoul(port_text) > 65535) {
    throw std::invalid_argument("--http " + host_port + ": port '" + port_text + "' outside 0..65535");
  }
  return {host, static_cast<std::uint16_t>(std::stoul(port_text))};
}

struct HttpServer::Impl {
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  void accept(HttpServer& server) {
    acceptor.async_accept(asio::make_strand(io), [this, &server](beast::error_code ec, tcp::socket socket) {
      if (ec == asio::error::operation_aborted) return;
      if (!ec) std::make_shared<Session>(std::move(socket), server)->start();
      accept(server);
    });
  }
};

HttpServer::HttpServer(const std::string& host, std::uint16_t port, Handler handler,
                       std::vector<std::string> counted_paths)
    : m_impl(std::make_unique<Impl>()), m_host(host), m_handler(std::move(handler)),
      m_counted_paths(std::move(counted_paths)) {
  tcp::endpoint ep(asio::ip::make_address_v4(host), port);
  beast::error_code ec;
  auto& a = m_impl->acceptor;
  a.open(ep.protocol(), ec);
  if (!ec) a.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) a.bind(ep, ec);
  if (!ec) a.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("--http " + host + ":" + std::to_string(port) + ": cannot listen: " + ec.message());
  }
  m_port = a.local_endpoint().port();
  m_impl->accept(*this);
  m_thread = std::thread([this] { m_impl->io.run(); });
}

HttpServer::~HttpServer() {
  m_impl->io.stop();
  if (m_thread.joinable()) m_thread.join();
}

HttpReply HttpServer::serve(const HttpRequest& request) {
  {
    std::lock_guard guard(m_clients_mutex);
    std::pair<std::string, std::string> key{request.client_address, request.user_agent};
    if (m_clients.size() >= k_max_clients && !m_clients.count(key)) key = {"other", "other"};
    bool counted = std::find(m_counted_paths.begin(), m_counted_paths.end(), request.path) != m_counted_paths.end();
    ++m_clients[key][counted ? request.path : "other"];
  }
  try {
    return m_handler(request);
  } catch (const std::exception& e) {
    return HttpReply{500, "text/plain; charset=utf-8", std::string("pilcfd-monitor: ") + e.what() + "\n"};
  }
}

std::vector<monitor::SelfStats::Client> HttpServer::clients() const {
  std::lock_guard guard(m_clients_mutex);
  std::vector<monitor::SelfStats::Client> out;
  for (const auto& [key, paths] : m_clients) out.push_back({key.first, key.second, paths});
  return out;
}

}  // namespace pilcfd::monitor_app
