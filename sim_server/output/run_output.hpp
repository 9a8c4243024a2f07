#pragma once
// The run folder of a flight: timeseries.csv (one row per flight-model
// step) and summary.json. The time history streams into
// timeseries.csv.partial while the run flies (a live reader may follow it)
// and is renamed into place when complete; summary.json is written into
// place whole (pilcfd::files). A run folder thus never holds a half-written
// file; a failed run removes its partial time history and leaves a
// summary.json that says it failed and why.

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "flight_run.hpp"

namespace pilcfd::scenario {

class RunOutput {
 public:
  explicit RunOutput(std::filesystem::path dir);
  ~RunOutput();
  RunOutput(const RunOutput&) = delete;
  RunOutput& operator=(const RunOutput&) = delete;

  // step_wall_s is the only column that depends on the machine; everything
  // else is a pure function of the scenario.
  void write_row(const StepRecord& r, double step_wall_s);
  void finish(const nlohmann::json& summary);
  void fail(const std::string& error, nlohmann::json summary);

 private:
  void write_summary(const nlohmann::json& summary);
  std::filesystem::path m_dir;
  std::filesystem::path m_partial;
  std::FILE* m_csv = nullptr;
};

// The inflow_source column's name of a source: pitt_peters, airwake, cfd.
const char* inflow_source_name(fdm::InflowSource s);

// The columns of timeseries.csv, in order.
const char* timeseries_header();

// summary.json for a completed (or failed) run; keys per the scenario spec.
nlohmann::json summary_json(const FlightRun& run, double wall_s, std::uint64_t deadline_misses,
                            const std::string& pace);

}  // namespace pilcfd::scenario
