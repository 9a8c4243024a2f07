// pilcfd-monitor: subscribes to every pilcfd topic and shows, live, whether
// the loop keeps real time and how long the pilot waits (docs/monitor.md).
// The figures are computed by the pilcfd_monitor library; this program only
// moves samples into it (DdsFeed), serves the dashboard (Dashboard over
// HttpServer) and writes the terminal view, the CSV and the summary.
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dashboard.hpp"
#include "dds_feed.hpp"
#include "http_server.hpp"
#include "pilcfd/monitor/report.hpp"
#include "pilcfd/net/domain_config.hpp"

namespace {

using namespace pilcfd;
using namespace std::chrono_literals;

constexpr auto k_end_grace = std::chrono::milliseconds(500);  // after the run's end, for the final Telemetry

volatile std::sig_atomic_t g_stop_signal = 0;  // set by SIGINT / SIGTERM, read by the loop
extern "C" void on_signal(int sig) { g_stop_signal = sig; }

struct Options {
  std::string http;
  bool quiet = false;
  std::string csv;
  double csv_period_s = 1.0;
  std::string json_summary;
  double duration_s = 0.0;
  bool exit_on_end = false;
  std::string cfd_slices;
  double fdm_period_ms = 10.0;
  std::string fdm_process = "pilcfd-sim";
  double refresh_s = 0.5;
};

monitor::SelfStats self_stats(std::int64_t start_ns, std::int64_t now_ns, const monitor_app::HttpServer* server) {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);  // every thread: the DDS receive threads and the HTTP thread too
  monitor::SelfStats s;
  s.cpu_user_s = static_cast<double>(ru.ru_utime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_utime.tv_usec);
  s.cpu_system_s = static_cast<double>(ru.ru_stime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_stime.tv_usec);
  s.wall_s = static_cast<double>(now_ns - start_ns) * 1e-9;
  if (server != nullptr) s.http_clients = server->clients();
  return s;
}

// Writes the summary atomically: a temporary file beside it, then a rename.
void write_summary(const std::filesystem::path& file, const nlohmann::json& j) {
  auto tmp = file;
  tmp += ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, file);
}

void check_output_folder(const std::string& file, const char* option) {
  auto parent = std::filesystem::absolute(file).parent_path();
  if (!std::filesystem::is_directory(parent)) {
    throw std::invalid_argument(std::string(option) + " " + file + ": folder " + parent.string() + " does not exist");
  }
}

int run(const Options& o) {
  // Everything is checked before the participant starts.
  std::optional<std::pair<std::string, std::uint16_t>> listen;
  if (!o.http.empty()) listen = monitor_app::parse_listen_address(o.http);
  if (!o.json_summary.empty()) check_output_folder(o.json_summary, "--json-summary");
  std::ofstream csv;
  if (!o.csv.empty()) {
    check_output_folder(o.csv, "--csv");
    csv.open(o.csv);
    if (!csv) throw std::invalid_argument("--csv " + o.csv + ": cannot open for writing");
    csv << monitor::csv_header() << std::flush;
  }
  std::optional<std::filesystem::path> slices;
  if (!o.cfd_slices.empty()) slices = o.cfd_slices;  // may not exist yet: the solver creates it

  monitor::MonitorConfig config;
  config.fdm_period_ns = static_cast<std::int64_t>(o.fdm_period_ms * 1e6);
  config.fdm_process = o.fdm_process;
  net::SteadyClock clock;
  const std::int64_t start_ns = clock.now().count();
  monitor::Metrics metrics(config, start_ns);
  std::mutex lock;

  net::Participant participant("pilcfd-monitor");
  monitor_app::DdsFeed feed(participant);
  monitor_app::Dashboard dashboard(metrics, lock, clock, slices);
  std::unique_ptr<monitor_app::HttpServer> server;
  if (listen) {
    server = std::make_unique<monitor_app::HttpServer>(
        listen->first, listen->second, [&](const monitor_app::HttpRequest& r) { return dashboard.handle(r); },
        monitor_app::Dashboard::paths());
    dashboard.set_clients_source([&] { return server->clients(); });
  }
  std::cerr << "pilcfd-monitor: DDS " << participant.config_origin() << " domain " << participant.domain_id();
  if (server) std::cerr << "; dashboard http://" << server->host() << ":" << server->port() << "/";
  std::cerr << std::endl;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tty = !o.quiet && isatty(STDOUT_FILENO) == 1;
  auto seconds = [](double s) { return std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(s)); };
  const auto sample_period = seconds(0.25);
  const auto csv_period = seconds(o.csv_period_s);
  const auto view_period = seconds(tty ? o.refresh_s : 5.0);
  auto next_sample = clock.now();
  auto next_view = clock.now() + view_period;
  auto next_csv = clock.now();
  const auto end = o.duration_s > 0 ? clock.now() + seconds(o.duration_s) : net::Nanoseconds::max();
  std::string reason;
  std::optional<net::Nanoseconds> ended_at;
  for (;;) {
    feed.poll(metrics, lock, clock, 50ms);  // sleeps on the WaitSet
    auto now = clock.now();
    if (g_stop_signal != 0) {
      reason = g_stop_signal == SIGINT ? "SIGINT" : "SIGTERM";
      break;
    }
    if (now >= end) {
      reason = "--duration-s reached";
      break;
    }
    {
      std::lock_guard guard(lock);
      // The processes' final Telemetry and FlowSamples follow the last state:
      // collect them for a moment before stopping.
      if (o.exit_on_end && metrics.run_end() && !ended_at) ended_at = now;
      if (ended_at && now - *ended_at >= k_end_grace) {
        reason = *metrics.run_end();
        break;
      }
      if (now >= next_sample) {
        metrics.set_self_stats(self_stats(start_ns, now.count(), server.get()));
        metrics.sample(now.count());
        next_sample += sample_period;
        if (next_sample < now) next_sample = now + sample_period;  // after a stall: no burst of rows
      }
    }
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
  if (!o.json_summary.empty()) write_summary(o.json_summary, summary);
  std::cerr << "pilcfd-monitor: stopped (" << reason << "): " << monitor::status_line(s)
            << (o.json_summary.empty() ? "" : " -> " + o.json_summary) << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pilcfd-monitor: real-time factor, pilot latency, exchange round trip, step jitter, CFD staleness, "
               "message rates and losses of a running pilcfd topology (docs/monitor.md)"};
  Options o;
  app.add_option("--http", o.http, "serve the dashboard and /metrics on HOST:PORT (IPv4; 127.0.0.1:8080; port 0: any)");
  app.add_flag("--quiet", o.quiet, "no terminal view");
  app.add_option("--csv", o.csv, "write one row of live figures per --csv-period-s to FILE");
  app.add_option("--csv-period-s", o.csv_period_s, "CSV row period, s")->check(CLI::Range(0.05, 3600.0));
  app.add_option("--json-summary", o.json_summary, "write the run's summary to FILE at exit (atomically)");
  app.add_option("--duration-s", o.duration_s, "stop after T seconds")->check(CLI::Range(0.001, 1e7));
  app.add_flag("--exit-on-end", o.exit_on_end,
               "stop 0.5 s after the run ends (an AircraftState says PHASE_ENDED, or SimCommand CMD_STOP for \"*\" "
               "or pilcfd-monitor)");
  app.add_option("--cfd-slices", o.cfd_slices, "the CFD output's slices/ folder: the dashboard shows the newest slice");
  app.add_option("--fdm-period-ms", o.fdm_period_ms, "the flight model's nominal step (AircraftState period), ms")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--fdm-process", o.fdm_process, "the process whose Telemetry deadline misses are the flight model's");
  app.add_option("--refresh-s", o.refresh_s, "terminal view refresh period, s")->check(CLI::Range(0.1, 60.0));
  CLI11_PARSE(app, argc, argv);
  try {
    return run(o);
  } catch (const std::invalid_argument& e) {
    std::cerr << "pilcfd-monitor: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pilcfd-monitor: " << e.what() << "\n";
    return 3;
  }
}
