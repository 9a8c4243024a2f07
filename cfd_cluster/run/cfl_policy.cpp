#include "run/cfl_policy.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pilcfd::cfd {

CflPolicy::CflPolicy(const CaseConfig& cfg)
    : m_case_file(cfg.file), m_cfl_max(cfg.cfl_max), m_substep(cfg.cfl_substep), m_max_substeps(cfg.max_substeps) {}

int CflPolicy::substeps(double cfl, const std::array<double, 3>& at, long long step, double time_s) const {
  if (!(cfl > m_cfl_max)) return 1;  // written so that a NaN CFL takes one step
  if (!m_substep)
    throw std::runtime_error(m_case_file.string() + ": CFL " + std::to_string(cfl) + " exceeds cfl_max " +
                             std::to_string(m_cfl_max) + " (cfd.numerics.cfl_action = \"refuse\") at step " +
                             std::to_string(step) + " in the cell at (" + std::to_string(at[0]) + ", " +
                             std::to_string(at[1]) + ", " + std::to_string(at[2]) +
                             ") m (set cfl_action = \"substep\" or lower dt_s)");
  const int n = static_cast<int>(std::ceil(cfl / m_cfl_max));
  if (n > m_max_substeps)
    throw std::runtime_error(m_case_file.string() + ": CFL " + std::to_string(cfl) + " at step " + std::to_string(step) +
                             " (t = " + std::to_string(time_s) + " s) in the cell at (" + std::to_string(at[0]) + ", " +
                             std::to_string(at[1]) + ", " + std::to_string(at[2]) + ") m would need " + std::to_string(n) +
                             " substeps, more than cfd.numerics.max_substeps = " + std::to_string(m_max_substeps) +
                             ": the flow has run away there (or lower dt_s)");
  return n;
}

}  // namespace pilcfd::cfd
