#pragma once
// The dashboard's routes: the page and its scripts (embedded), the live JSON
// the page polls, Prometheus text, and the newest CFD slice as a PNG.
//
//   /                    the page (/dashboard.js, /dashboard.css, /vendor/uPlot.*)
//   /api/summary         the summary JSON (the --json-summary keys), live
//   /api/series?state=N&timing=N&pilot_latency=N&round_trip=N
//                        the time histories from row N of each (incremental polling)
//   /api/slices          the newest slice of each plane: step, time, range
//   /api/slice.png?q=Q   plane Q's newest slice, colour-mapped
//   /api/clients         requests served, by client and path
//   /metrics             Prometheus text exposition 0.0.4

#include <filesystem>
#include <mutex>
#include <optional>

#include "http_server.hpp"
#include "pilcfd/monitor/metrics.hpp"
#include "pilcfd/monitor/slice_image.hpp"
#include "pilcfd/net/clock.hpp"

namespace pilcfd::monitor_app {

class Dashboard {
 public:
  Dashboard(monitor::Metrics& metrics, std::mutex& metrics_lock, const net::Clock& clock,
            std::optional<std::filesystem::path> slices_dir);
  HttpReply handle(const HttpRequest& request);
  // The paths counted by name in the request statistics.
  static std::vector<std::string> paths();
  void set_clients_source(std::function<std::vector<monitor::SelfStats::Client>()> f) { m_clients = std::move(f); }

 private:
  HttpReply slices();
  HttpReply slice_png(const std::string& query);
  // Re-reads plane q's newest slice if it changed; under m_slice_lock.
  const monitor::SliceImage* current_slice(int plane, monitor::SliceFile& file, std::string& error);

  monitor::Metrics& m_metrics;
  std::mutex& m_metrics_lock;
  const net::Clock& m_clock;
  std::optional<std::filesystem::path> m_slices_dir;
  std::function<std::vector<monitor::SelfStats::Client>()> m_clients;
  std::mutex m_slice_lock;
  struct Cached {
    monitor::SliceFile file;
    monitor::SliceImage image;
    monitor::Slice slice;  // its metadata (the values are dropped after rendering)
  };
  std::map<int, Cached> m_slice_cache;
};

// "a=1&b=2" -> {a: "1", b: "2"}.
std::map<std::string, std::string> parse_query(const std::string& query);

}  // namespace pilcfd::monitor_app
