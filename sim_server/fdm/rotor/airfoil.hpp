#pragma once
// Section aerodynamics of a rotor blade: C81 tables cl(M, alpha), cd(M, alpha)
// within +-32 deg (row axis Mach, column axis alpha in deg) and the
// Mach-independent 360-degree tables outside that range (reverse flow, deep
// stall). Angles are wrapped into [-180, 180) deg first.

#include "fdm/core/table.hpp"

namespace pilcfd::fdm {

class Airfoil {
 public:
  Airfoil() = default;
  Airfoil(Table2D cl_c81, Table2D cd_c81, Table1D cl_360, Table1D cd_360);

  struct Coefficients {
    double cl = 0.0;
    double cd = 0.0;
  };
  Coefficients evaluate(double alpha_rad, double mach) const;
  double c81_limit_deg() const { return m_limit_deg; }
  // Adds the four tables' lookups outside their axes (core/table.hpp).
  void count_range_queries(TableRangeQueries& out) const {
    m_cl_c81.count_range_queries(out);
    m_cd_c81.count_range_queries(out);
    m_cl_360.count_range_queries(out);
    m_cd_360.count_range_queries(out);
  }

 private:
  Table2D m_cl_c81;
  Table2D m_cd_c81;
  Table1D m_cl_360;
  Table1D m_cd_360;
  double m_limit_deg = 32.0;
};

}  // namespace pilcfd::fdm
