#include "checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "pilcfd/common/units.hpp"

namespace pilcfd::scenario {

namespace u = pilcfd::units;

namespace {

double m_to_ft(double m) { return u::m_to_ft(m); }
double rad_to_deg(double rad) { return u::rad_to_deg(rad); }

using R = CheckDefinition::Reduction;
constexpr std::array k_flight_checks{
    CheckDefinition{"max_position_error_ft", &CheckSample::position_error_m, R::max, &m_to_ft},
    CheckDefinition{"rms_position_error_ft", &CheckSample::position_error_m, R::rms, &m_to_ft},
    CheckDefinition{"final_position_error_ft", &CheckSample::position_error_m, R::final_value, &m_to_ft},
    CheckDefinition{"max_attitude_excursion_deg", &CheckSample::attitude_excursion_rad, R::max, &rad_to_deg},
    CheckDefinition{"max_height_error_ft", &CheckSample::height_error_m, R::max, &m_to_ft},
};

}  // namespace

std::span<const CheckDefinition> flight_checks() { return k_flight_checks; }

const CheckDefinition* find_flight_check(std::string_view name) {
  for (const auto& d : k_flight_checks) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

FlightChecks::FlightChecks(const std::vector<Check>& checks, double trim_roll_rad, double trim_pitch_rad)
    : m_trim_roll_rad(trim_roll_rad), m_trim_pitch_rad(trim_pitch_rad) {
  for (const auto& c : checks) {
    const CheckDefinition* d = find_flight_check(c.name);
    if (d == nullptr) throw std::invalid_argument("check \"" + c.name + "\" is not a check of a flight");
    m_checks.push_back({c, d});
  }
}

void FlightChecks::observe(const StepRecord& r) {
  if (r.phase != Phase::free_flight) return;
  m_history.push_back({r.free_flight_time_s, r.position_error_m,
                       attitude_excursion_rad(r, m_trim_roll_rad, m_trim_pitch_rad),
                       std::abs(r.reference_ned_m.z() - r.position_ned_m.z())});
}

std::vector<CheckResult> FlightChecks::evaluate() const {
  std::vector<CheckResult> out;
  for (const auto& [c, d] : m_checks) {
    double max = 0.0;
    double sum_sq = 0.0;
    std::size_t n = 0;
    double last = 0.0;
    for (const auto& h : m_history) {
      if (h.free_flight_time_s < c.after_s) continue;
      const double v = h.*(d->quantity);
      max = std::max(max, v);
      sum_sq += v * v;
      ++n;
      last = v;
    }
    double si = 0.0;
    switch (d->reduction) {
      case R::max: si = max; break;
      case R::rms: si = n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; break;
      case R::final_value: si = last; break;
    }
    CheckResult r;
    r.name = c.name;
    r.limit = c.limit;
    r.value = d->reported_unit(si);
    r.passed = n > 0 && r.value <= r.limit;
    out.push_back(r);
  }
  return out;
}

}  // namespace pilcfd::scenario
