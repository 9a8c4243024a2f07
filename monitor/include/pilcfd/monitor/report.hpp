#pragma once
// The monitor's outputs, rendered from a Snapshot: the JSON summary (and the
// dashboard's /api/summary), Prometheus text exposition (/metrics), CSV rows
// and the terminal view. Keys and metric names: docs/monitor.md.

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "pilcfd/monitor/metrics.hpp"

namespace pilcfd::monitor {

nlohmann::json summary_json(const Snapshot& s);
// Prometheus text format 0.0.4; times in seconds, "NaN" where there is no data.
std::string prometheus_text(const Snapshot& s);
std::string csv_header();
std::string csv_row(const Snapshot& s);
// The terminal view; `ansi` adds the clear-screen and colour codes.
std::string terminal_view(const Snapshot& s, bool ansi);
// One line of the main figures (logs, when stdout is not a terminal).
std::string status_line(const Snapshot& s);

}  // namespace pilcfd::monitor
