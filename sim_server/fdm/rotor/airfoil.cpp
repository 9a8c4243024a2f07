// Equations, their sources and sign conventions: see fdm/rotor/airfoil.hpp.
#include "fdm/rotor/airfoil.hpp"

#include <algorithm>
#include <cmath>

#include "pilcfd/common/units.hpp"

namespace pilcfd::fdm {

Airfoil::Airfoil(Table2D cl_c81, Table2D cd_c81, Table1D cl_360, Table1D cd_360)
    : m_cl_c81(std::move(cl_c81)), m_cd_c81(std::move(cd_c81)), m_cl_360(std::move(cl_360)),
      m_cd_360(std::move(cd_360)) {
  // The C81 range is where both C81 tables have data.
  m_limit_deg = std::min({-m_cl_c81.y_axis()[0], m_cl_c81.y_axis()[m_cl_c81.y_axis().size() - 1],
                          -m_cd_c81.y_axis()[0], m_cd_c81.y_axis()[m_cd_c81.y_axis().size() - 1]});
}

Airfoil::Coefficients Airfoil::evaluate(double alpha_rad, double mach) const {
  double a_deg = units::rad_to_deg(alpha_rad);
  if (a_deg >= 180.0 || a_deg < -180.0) {
    a_deg = std::remainder(a_deg, 360.0);
  }
  if (std::abs(a_deg) <= m_limit_deg) {
    return {m_cl_c81(mach, a_deg), m_cd_c81(mach, a_deg)};
  }
  return {m_cl_360(a_deg), m_cd_360(a_deg)};
}

}  // namespace pilcfd::fdm
