#pragma once
// A small HTTP/1.1 server on Boost.Beast for the dashboard: GET and HEAD
// only, keep-alive, one io_context on its own thread (the DDS loop stays on
// the main thread). It counts requests per client (address and User-Agent)
// and path, so a test can tell that a browser fetched the live data.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pilcfd/monitor/metrics.hpp"

namespace pilcfd::monitor_app {

struct HttpRequest {
  std::string path;   // without the query
  std::string query;  // after '?', raw
  std::string client_address;
  std::string user_agent;
};

struct HttpReply {
  unsigned status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
  bool no_cache = true;
};

// Parses "HOST:PORT" for --http: an IPv4 address (or "localhost") and a port
// 0..65535 (0: any free port). Throws std::invalid_argument naming the text.
std::pair<std::string, std::uint16_t> parse_listen_address(const std::string& host_port);

class HttpServer {
 public:
  using Handler = std::function<HttpReply(const HttpRequest&)>;
  // Binds and starts serving; throws std::runtime_error naming the address
  // when it cannot bind. `counted_paths`: paths counted by name; any other
  // path is counted as "other" (bounded memory whatever clients ask).
  HttpServer(const std::string& host, std::uint16_t port, Handler handler, std::vector<std::string> counted_paths);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  std::uint16_t port() const { return m_port; }
  const std::string& host() const { return m_host; }
  std::vector<monitor::SelfStats::Client> clients() const;

  // Called by sessions.
  HttpReply serve(const HttpRequest& request);

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
  std::string m_host;
  std::uint16_t m_port = 0;
  Handler m_handler;
  std::vector<std::string> m_counted_paths;
  mutable std::mutex m_clients_mutex;
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::uint64_t>> m_clients;
  std::thread m_thread;
};

}  // namespace pilcfd::monitor_app
