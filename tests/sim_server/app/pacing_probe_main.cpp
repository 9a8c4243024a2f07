// pilcfd-pacing-probe: records the AircraftState receive times of one
// pilcfd-sim run from outside the simulator and prints the pacing figures
// (bench/sim_pacing.sh starts the run beside it). Text, or JSON with --json.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "pacing_probe.hpp"

int main(int argc, char** argv) {
  double start_timeout_s = 120.0;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (std::strcmp(argv[i], "--start-timeout-s") == 0 && i + 1 < argc) {
      start_timeout_s = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--start-timeout-s S] [--json]\n", argv[0]);
      return 2;
    }
  }
  using namespace pilcfd;
  net::SteadyClock clock;
  net::Participant p("pilcfd-pacing-probe");
  net::Topic<msg::AircraftState> topic(p);
  net::Reader<msg::AircraftState> reader(p, topic);
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(1000.0 * start_timeout_s));
  const auto samples = test::record_free_flight(reader, clock, timeout, std::chrono::milliseconds(1500));
  const test::PacingStats s = test::pacing_stats(samples);
  if (json) {
    std::printf(
        "{\"samples\": %zu, \"lost\": %llu, \"mean_period_ms\": %.4f, \"sim_rate\": %.5f, \"period_p50_ms\": %.4f, "
        "\"period_p95_ms\": %.4f, \"period_max_ms\": %.4f, \"jitter_ms\": %.4f, \"latency_p50_ms\": %.4f, "
        "\"latency_p95_ms\": %.4f}\n",
        s.samples, static_cast<unsigned long long>(s.lost), 1e3 * s.mean_period_s, s.sim_rate, 1e3 * s.p50_s,
        1e3 * s.p95_s, 1e3 * s.max_s, 1e3 * s.jitter_s, 1e3 * s.latency_p50_s, 1e3 * s.latency_p95_s);
  } else {
    std::printf("AircraftState received from outside the simulator: %zu free-flight samples, %llu lost\n"
                "  mean period %.3f ms (sim time %.4f x wall time)\n"
                "  receive interval p50 %.3f ms, p95 %.3f ms, max %.3f ms, jitter (std) %.3f ms\n"
                "  latency write -> receive p50 %.3f ms, p95 %.3f ms\n",
                s.samples, static_cast<unsigned long long>(s.lost), 1e3 * s.mean_period_s, s.sim_rate, 1e3 * s.p50_s,
                1e3 * s.p95_s, 1e3 * s.max_s, 1e3 * s.jitter_s, 1e3 * s.latency_p50_s, 1e3 * s.latency_p95_s);
  }
  return s.samples >= 2 ? 0 : 1;
}
