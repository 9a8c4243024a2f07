#pragma once
// The scenario's own pass/fail checks of a flight ([[checks]]: name, limit,
// after_s), evaluated over the free flight at and after after_s. Each check
// is one named entry of a table (flight_checks()): the per-step quantity it
// reads, how the steps reduce (max, rms, final value) and the unit it is
// reported in. scenario.cpp refuses a name that is not a check when it
// loads the file; a FlightChecks built on one throws std::invalid_argument.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "observers.hpp"
#include "scenario.hpp"

namespace pilcfd::scenario {

struct CheckResult {
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  bool passed = false;
};

// The per-step quantities the checks read (SI).
struct CheckSample {
  double free_flight_time_s;
  double position_error_m;
  double attitude_excursion_rad;
  double height_error_m;
};

struct CheckDefinition {
  enum class Reduction { max, rms, final_value };
  std::string_view name;
  double CheckSample::*quantity;
  Reduction reduction;
  double (*reported_unit)(double);  // SI -> the unit in the name (ft, deg)
};

// Every check a flight scenario may name.
std::span<const CheckDefinition> flight_checks();
// The table's entry of `name`, or nullptr.
const CheckDefinition* find_flight_check(std::string_view name);

class FlightChecks final : public StepObserver {
 public:
  FlightChecks(const std::vector<Check>& checks, double trim_roll_rad, double trim_pitch_rad);
  void observe(const StepRecord& r) override;
  std::vector<CheckResult> evaluate() const;

 private:
  struct Entry {
    Check check;
    const CheckDefinition* definition;
  };
  std::vector<Entry> m_checks;
  double m_trim_roll_rad, m_trim_pitch_rad;
  std::vector<CheckSample> m_history;  // free flight, for the windowed checks
};

}  // namespace pilcfd::scenario
