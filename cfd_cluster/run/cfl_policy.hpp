#pragma once
// The CFL policy of a solver run (cfd.numerics cfl_max, cfl_action,
// max_substeps): how many substeps a time step of dt is cut into, given the
// step's largest cell CFL number. Below cfl_max: one. Above it the run stops
// (cfl_action = "refuse"), or the step is cut into ceil(CFL / cfl_max)
// equal substeps (cfl_action = "substep"), up to max_substeps: a flow that
// would need more has run away, and is not substepped on.

#include <array>
#include <filesystem>

#include "config/case_config.hpp"

namespace pilcfd::cfd {

class CflPolicy {
 public:
  explicit CflPolicy(const CaseConfig& cfg);
  // Substeps for step `step` (starting at `time_s`) whose largest CFL is
  // `cfl`, in the cell at `at_m`; throws std::runtime_error, naming the
  // cell, the step and the setting to change, when the policy refuses it.
  int substeps(double cfl, const std::array<double, 3>& at_m, long long step, double time_s) const;

 private:
  std::filesystem::path m_case_file;
  double m_cfl_max;
  bool m_substep;
  int m_max_substeps;
};

}  // namespace pilcfd::cfd
