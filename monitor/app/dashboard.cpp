#include "dashboard.hpp"

#include <nlohmann/json.hpp>

#include "pilcfd/monitor/report.hpp"
#include "web_assets.hpp"

namespace pilcfd::monitor_app {

namespace {

const char* k_json = "application/json";

HttpReply not_found(const std::string& what) { return {404, "text/plain; charset=utf-8", what + "\n"}; }

std::optional<std::uint64_t> to_uint(const std::string& s) {
  if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoull(s);
}

}  // namespace

std::map<std::string, std::string> parse_query(const std::string& query) {
  std::map<std::string, std::string> out;
  std::size_t start = 0;
  while (start <= query.size()) {
    auto end = query.find('&', start);
    if (end == std::string::npos) end = query.size();
    auto item = query.substr(start, end - start);
    auto eq = item.find('=');
    if (!item.empty()) out[item.substr(0, eq)] = eq == std::string::npos ? "" : item.substr(eq + 1);
    start = end + 1;
  }
  return out;
}

Dashboard::Dashboard(monitor::Metrics& metrics, std::mutex& metrics_lock, const net::Clock& clock,
                     std::optional<std::filesystem::path> slices_dir)
    : m_metrics(metrics), m_metrics_lock(metrics_lock), m_clock(clock), m_slices_dir(std::move(slices_dir)) {}

std::vector<std::string> Dashboard::paths() {
  std::vector<std::string> p{"/api/summary", "/api/series", "/api/slices", "/api/slice.png", "/api/clients",
                             "/metrics"};
  for (const auto& a : web_assets()) p.push_back(a.url);
  return p;
}

HttpReply Dashboard::handle(const HttpRequest& r) {
  for (const auto& a : web_assets()) {
    if (r.path == a.url || (r.path == "/index.html" && std::string(a.url) == "/")) {
      return {200, a.content_type, std::string(reinterpret_cast<const char*>(a.data), a.size), false};
    }
  }
  if (r.path == "/api/summary" || r.path == "/metrics") {
    monitor::Snapshot s;
    {
      std::lock_guard guard(m_metrics_lock);
      s = m_metrics.snapshot(m_clock.now().count());
    }
    if (m_clients) s.self.http_clients = m_clients();
    if (r.path == "/metrics") return {200, "text/plain; version=0.0.4; charset=utf-8", monitor::prometheus_text(s)};
    return {200, k_json, monitor::summary_json(s).dump()};
  }
  if (r.path == "/api/series") {
    std::map<std::string, std::uint64_t> from;
    for (const auto& [k, v] : parse_query(r.query)) {
      if (auto n = to_uint(v)) from[k] = *n;
    }
    nlohmann::json j;
    {
      std::lock_guard guard(m_metrics_lock);
      j = m_metrics.series_json(from);
    }
    return {200, k_json, j.dump()};
  }
  if (r.path == "/api/clients") {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& c : m_clients ? m_clients() : std::vector<monitor::SelfStats::Client>{}) {
      j.push_back({{"address", c.address}, {"user_agent", c.user_agent}, {"requests", c.requests}});
    }
    return {200, k_json, j.dump()};
  }
  if (r.path == "/api/slices") return slices();
  if (r.path == "/api/slice.png") return slice_png(r.query);
  return not_found("pilcfd-monitor: no such page: " + r.path);
}

const monitor::SliceImage* Dashboard::current_slice(int plane, monitor::SliceFile& file, std::string& error) {
  if (!m_slices_dir) return nullptr;
  auto newest = monitor::newest_slices(*m_slices_dir);
  auto it = std::find_if(newest.begin(), newest.end(), [&](const auto& f) { return f.plane == plane; });
  if (it == newest.end()) return nullptr;
  file = *it;
  auto cached = m_slice_cache.find(plane);
  if (cached != m_slice_cache.end() && cached->second.file.path == file.path) return &cached->second.image;
  try {
    monitor::Slice s = monitor::read_slice(file.path);
    monitor::SliceImage img = monitor::render_slice(s);
    s.speed_mps = {};
    m_slice_cache[plane] = Cached{file, std::move(img), std::move(s)};
    return &m_slice_cache[plane].image;
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }
}

HttpReply Dashboard::slices() {
  nlohmann::json j;
  j["folder"] = m_slices_dir ? nlohmann::json(m_slices_dir->string()) : nlohmann::json(nullptr);
  j["planes"] = nlohmann::json::array();
  if (!m_slices_dir) return {200, k_json, j.dump()};
  std::lock_guard guard(m_slice_lock);
  for (const auto& f : monitor::newest_slices(*m_slices_dir)) {
    monitor::SliceFile file;
    std::string error;
    const monitor::SliceImage* img = current_slice(f.plane, file, error);
    nlohmann::json p = {{"plane", f.plane}, {"step", f.step}, {"file", f.path.filename().string()}};
    if (img == nullptr) {
      p["error"] = error;
    } else {
      const auto& s = m_slice_cache[f.plane].slice;
      p["normal"] = std::string(1, s.normal);
      p["at_m"] = s.at_m;
      p["time_s"] = s.time_s;
      p["axes"] = std::string{s.axis1, s.axis2};
      p["cells"] = {s.n1, s.n2};
      p["speed_max_mps"] = img->speed_max_mps;
      p["speed_min_mps"] = img->speed_min_mps;
      p["width_px"] = img->width;
      p["height_px"] = img->height;
    }
    j["planes"].push_back(p);
  }
  return {200, k_json, j.dump()};
}

HttpReply Dashboard::slice_png(const std::string& query) {
  auto q = parse_query(query);
  auto plane = to_uint(q.count("q") ? q["q"] : "0");
  if (!plane || *plane > 1000) return {400, "text/plain; charset=utf-8", "q must be a plane number 0..1000\n"};
  std::lock_guard guard(m_slice_lock);
  monitor::SliceFile file;
  std::string error;
  const monitor::SliceImage* img = current_slice(static_cast<int>(*plane), file, error);
  if (img == nullptr) {
    return error.empty() ? not_found("no slice yet for plane " + std::to_string(*plane))
                         : HttpReply{500, "text/plain; charset=utf-8", error + "\n"};
  }
  return {200, "image/png", std::string(img->png.begin(), img->png.end())};
}

}  // namespace pilcfd::monitor_app
