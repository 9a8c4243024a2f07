// pilcfd-pilot-latency: a small recorder for the cockpit benchmarks. It
// subscribes to PilotInput and AircraftState and measures
//   - the pilot latency: inceptor sample -> first AircraftState whose
//     pilot_input_sequence reflects it, from the header times (the state's
//     source wall time minus the input's inceptor_sample_time_ns, both
//     CLOCK_MONOTONIC on one host) and, independently, by this process's
//     arrival time of that state;
//   - the inceptor sample period (consecutive sequence numbers only) by the
//     inceptor sample times and by arrival here, and its jitter |T - 20 ms|.
// It waits on a DDS WaitSet (sleeps) and writes a JSON summary at the end.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "pilcfd/common/cli.hpp"
#include "pilcfd/common/process.hpp"
#include "pilcfd/net/entities.hpp"
#include "stats/percentiles.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;
using cockpit::Series;

namespace {

nlohmann::json ms_stats(const Series& s, bool with_p95) {
  nlohmann::json j{{"count", s.count()},
                   {"p50", s.percentile(0.50) * 1e3},
                   {"p99", s.percentile(0.99) * 1e3},
                   {"max", s.max() * 1e3},
                   {"min", s.min() * 1e3},
                   {"mean", s.mean() * 1e3}};
  if (with_p95) j["p95"] = s.percentile(0.95) * 1e3;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pilcfd-pilot-latency: pilot latency and inceptor period from PilotInput and AircraftState"};
  double duration_s = 60.0;
  double period_ms = 20.0;
  std::string json_path;
  app.add_option("--duration-s", duration_s, "record this long (or until SIGINT / SIGTERM)")
      ->check(cli::finite_range(1.0, 1e6));
  app.add_option("--nominal-period-ms", period_ms, "the inceptor period the jitter is measured against")
      ->check(cli::finite_range(0.1, 1000.0));
  app.add_option("--json", json_path, "write the summary here (also printed)");
  if (int rc = 0; !cli::parse(app, argc, argv, rc)) return rc;
  process::install_stop_signals();

  net::SteadyClock clock;
  net::Participant p("pilcfd-pilot-latency");
  net::Subscription<msg::PilotInput> pilot(p);
  net::Subscription<msg::AircraftState> state(p);
  net::WaitSet ws(p);
  ws.attach(pilot, 1);
  ws.attach(state, 2);

  cockpit::PilotLatencyMatcher by_header, by_arrival;
  Series period_sample, period_arrival, jitter_sample;
  std::uint64_t inputs = 0, states = 0, inputs_lost = 0, last_seq = 0;
  std::int64_t last_sample_ns = 0;
  net::Nanoseconds last_arrival{0};
  std::cerr << "pilcfd-pilot-latency: recording " << duration_s << " s (domain " << p.domain_id() << ")\n";
  auto end = clock.now() + std::chrono::duration_cast<net::Nanoseconds>(std::chrono::duration<double>(duration_s));
  while (!process::stop_requested() && clock.now() < end) {
    ws.wait(100ms);
    auto now = clock.now();
    pilot.take([&](const msg::PilotInput& s) {
      ++inputs;
      std::uint64_t seq = s.header.sequence_number;
      if (last_seq != 0 && seq == last_seq + 1) {
        double t = static_cast<double>(s.inceptor_sample_time_ns - last_sample_ns) * 1e-9;
        period_sample.add(t);
        jitter_sample.add(std::abs(t - period_ms * 1e-3));
        period_arrival.add(std::chrono::duration<double>(now - last_arrival).count());
      } else if (last_seq != 0 && seq > last_seq + 1) {
        inputs_lost += seq - last_seq - 1;
      }
      last_seq = seq;
      last_sample_ns = s.inceptor_sample_time_ns;
      last_arrival = now;
      if (!s.inceptor_lost) {
        by_header.on_pilot_input(seq, s.inceptor_sample_time_ns);
        by_arrival.on_pilot_input(seq, s.inceptor_sample_time_ns);
      }
    });
    state.take([&](const msg::AircraftState& s) {
      ++states;
      by_header.on_state(s.pilot_input_sequence, s.header.source_wall_time_ns);
      by_arrival.on_state(s.pilot_input_sequence, now.count());
    });
  }

  nlohmann::json j;
  j["pilot_latency_ms"] = ms_stats(by_header.latencies(), false);
  j["pilot_latency_by_arrival_ms"] = ms_stats(by_arrival.latencies(), false);
  j["pilot_inputs_superseded"] = by_header.superseded();
  j["inceptor_period_ms"] = ms_stats(period_sample, true);
  j["inceptor_jitter_ms"] = ms_stats(jitter_sample, true);
  j["inceptor_period_by_arrival_ms"] = ms_stats(period_arrival, true);
  j["pilot_inputs_received"] = inputs;
  j["pilot_inputs_not_received"] = inputs_lost;
  j["states_received"] = states;
  j["latency_clock"] = "CLOCK_MONOTONIC (one host)";
  std::cout << j.dump(2) << "\n";
  if (!json_path.empty()) {
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  return inputs > 0 ? 0 : 1;
}
