#include "monitor_run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "dashboard.hpp"
#include "dds_feed.hpp"
#include "http_server.hpp"
#include "pilcfd/net/clock_probe.hpp"
#include "pilcfd/common/files.hpp"
#include "pilcfd/common/process.hpp"
#include "pilcfd/monitor/report.hpp"

namespace pilcfd::monitor_app {

namespace {

using namespace std::chrono_literals;

constexpr auto k_feed_timeout = 50ms;
constexpr double k_sample_period_s = 0.25;
constexpr double k_status_line_period_s = 5.0;  // the view when stdout is not a terminal
constexpr auto k_end_grace = 500ms;             // after the run's end, for the final Telemetry

monitor::SelfStats self_stats(std::int64_t start_ns, std::int64_t now_ns, const HttpServer* server) {
  // Every thread of the process: the DDS receive threads and the HTTP thread too.
  const process::CpuTimes cpu = process::cpu_times();
  monitor::SelfStats s;
  s.cpu_user_s = cpu.user_s;
  s.cpu_system_s = cpu.system_s;
  s.wall_s = static_cast<double>(now_ns - start_ns) * 1e-9;
  if (server != nullptr) s.http_clients = server->clients();
  return s;
}

void check_output_folder(const std::string& file, const char* option) {
  auto parent = std::filesystem::absolute(file).parent_path();
  if (!std::filesystem::is_directory(parent)) {
    throw std::invalid_argument(std::string(option) + " " + file + ": folder " + parent.string() + " does not exist");
  }
}

// A file written into place at exit (pilcfd::files) can be: its folder
// exists, the name is not a folder, and the temporary the write goes through
// can be created there (it is, and removed again). Found now, not after the run.
void check_writable_at_exit(const std::string& file, const char* option) {
  namespace fs = std::filesystem;
  check_output_folder(file, option);
  const fs::path path = fs::absolute(file);
  const std::string what = std::string(option) + " " + file;
  if (fs::is_directory(path)) throw std::invalid_argument(what + ": is a folder");
  const fs::path probe = files::temporary_for(path);
  const bool existed = fs::exists(probe);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::invalid_argument(what + ": cannot write in " + path.parent_path().string() + ": " +
                                std::strerror(errno));
  }
  ::close(fd);
  if (!existed) fs::remove(probe);
}

// The dashboard and /metrics answer anyone who reaches the address, without
// authentication: only 127.0.0.0/8 keeps them on this machine.
void warn_beyond_loopback(const std::string& http, const std::string& host) {
  if (host.rfind("127.", 0) == 0) return;
  std::cerr << "pilcfd-monitor: warning: --http " << http << " listens beyond this machine: whoever reaches "
            << host << " reads the dashboard and /metrics (no authentication); 127.0.0.1 keeps them local"
            << std::endl;
}

void take_clock_exchanges(net::ClockProber& prober, monitor::Metrics& metrics, std::mutex& lock) {
  auto exchanges = prober.take_exchanges();
  if (exchanges.empty()) return;
  std::lock_guard guard(lock);
  for (const auto& e : exchanges) {
    metrics.on_clock_reply({e.replier_id, e.host, e.process, e.t1_ns, e.t2_ns, e.t3_ns, e.t4_ns});
  }
}

net::Nanoseconds seconds(double s) {
  return std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(s));
}

}  // namespace

int run_monitor(const RunOptions& o) {
  // Everything is checked before the participant starts (PILCFD_CLOCK_OFFSET_NS first).
  net::injected_clock_offset();
  std::optional<std::pair<std::string, std::uint16_t>> listen;
  if (!o.http.empty()) {
    listen = parse_listen_address(o.http);
    warn_beyond_loopback(o.http, listen->first);
  }
  if (!o.json_summary.empty()) check_writable_at_exit(o.json_summary, "--json-summary");
  if (!o.csv.empty()) check_output_folder(o.csv, "--csv");
  std::optional<std::filesystem::path> slices;
  if (!o.cfd_slices.empty()) slices = o.cfd_slices;  // may not exist yet: the solver creates it

  monitor::MonitorConfig config;
  config.fdm_period_ns = static_cast<std::int64_t>(o.fdm_period_ms * 1e6);
  config.fdm_process = o.fdm_process;
  net::SteadyClock clock;
  const std::int64_t start_ns = clock.now().count();
  monitor::Metrics metrics(config, start_ns);
  std::mutex lock;

  // Before the dashboard answers: a client that sees it up may stop the
  // monitor at once, and that stop must be the clean one (summary, exit 0).
  process::install_stop_signals();
  Dashboard dashboard(metrics, lock, clock, slices);
  std::unique_ptr<HttpServer> server;
  if (listen) {
    try {
      server = std::make_unique<HttpServer>(
          listen->first, listen->second, [&](const HttpRequest& r) { return dashboard.handle(r); },
          Dashboard::paths());
    } catch (const std::runtime_error& e) {
      // The address the user named is taken (or not this host's): bad input, refused at start.
      throw std::invalid_argument(e.what());
    }
    dashboard.set_clients_source([&] { return server->clients(); });
  }
  // The CSV is created last of the checks: a refusal above leaves no file.
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) throw std::invalid_argument("--csv " + o.csv + ": cannot open for writing");
    csv << monitor::csv_header() << std::flush;
  }
  net::Participant participant("pilcfd-monitor");
  DdsFeed feed(participant);
  // The clock probes, on their own thread: every process's offset (step 1).
  net::ClockProber prober(participant, clock);
  std::cerr << "pilcfd-monitor: DDS " << participant.config_origin() << " domain " << participant.domain_id();
  if (server) std::cerr << "; dashboard http://" << server->host() << ":" << server->port() << "/";
  std::cerr << std::endl;

  const bool tty = !o.quiet && isatty(STDOUT_FILENO) == 1;
  const auto sample_period = seconds(k_sample_period_s);
  const auto csv_period = seconds(o.csv_period_s);
  const auto view_period = seconds(tty ? o.refresh_s : k_status_line_period_s);
  auto next_sample = clock.now();
  auto next_view = clock.now() + view_period;
  auto next_csv = clock.now();
  const auto end = o.duration_s > 0 ? clock.now() + seconds(o.duration_s) : net::Nanoseconds::max();
  std::string reason;
  std::optional<net::Nanoseconds> ended_at;
  for (;;) {
    // 1 feed
    feed.poll(metrics, lock, clock, k_feed_timeout);
    take_clock_exchanges(prober, metrics, lock);
    auto now = clock.now();
    // 2 stop
    if (const int sig = process::stop_signal(); sig != 0) {
      reason = sig == SIGINT ? "SIGINT" : "SIGTERM";
      break;
    }
    if (now >= end) {
      reason = "--duration-s reached";
      break;
    }
    {
      std::lock_guard guard(lock);
      if (o.exit_on_end && metrics.run_end() && !ended_at) ended_at = now;
      if (ended_at && now - *ended_at >= k_end_grace) {
        reason = *metrics.run_end();
        break;
      }
      // 3 sample
      if (now >= next_sample) {
        metrics.set_self_stats(self_stats(start_ns, now.count(), server.get()));
        metrics.sample(now.count());
        next_sample += sample_period;
        if (next_sample < now) next_sample = now + sample_period;  // after a stall: no burst of rows
      }
    }
    // 4 view, 5 csv: one snapshot for both
    bool view_due = !o.quiet && now >= next_view;
    bool csv_due = csv.is_open() && now >= next_csv;
    if (view_due || csv_due) {
      monitor::Snapshot s;
      {
        std::lock_guard guard(lock);
        s = metrics.snapshot(now.count());
      }
      if (view_due) {
        std::cout << (tty ? monitor::terminal_view(s, true) : monitor::status_line(s) + "\n") << std::flush;
        next_view = now + view_period;
      }
      if (csv_due) {
        csv << monitor::csv_row(s) << std::flush;
        next_csv = now + csv_period;
      }
    }
  }
  auto now = clock.now();
  monitor::Snapshot s;
  {
    std::lock_guard guard(lock);
    metrics.set_self_stats(self_stats(start_ns, now.count(), server.get()));
    s = metrics.snapshot(now.count());
  }
  if (csv.is_open()) csv << monitor::csv_row(s) << std::flush;
  auto summary = monitor::summary_json(s);
  summary["exit_reason"] = reason;
  if (!o.json_summary.empty()) files::write_text_atomically(o.json_summary, summary.dump(2) + "\n");
  std::cerr << "pilcfd-monitor: stopped (" << reason << "): " << monitor::status_line(s)
            << (o.json_summary.empty() ? "" : " -> " + o.json_summary) << std::endl;
  return 0;
}

}  // namespace pilcfd::monitor_app
