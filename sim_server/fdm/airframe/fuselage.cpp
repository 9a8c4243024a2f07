// Equations, their sources and sign conventions: see fdm/airframe/fuselage.hpp (GENHEL tables, wind axes).
#include "fdm/airframe/fuselage.hpp"

#include <algorithm>
#include <cmath>

#include "pilcfd/common/units.hpp"

namespace pilcfd::fdm {

double low_speed_fade(double speed_mps, double fade_speed_mps) {
  const double s = std::clamp(speed_mps / fade_speed_mps, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

Fuselage::Outputs Fuselage::evaluate(const Inputs& in) const {
  Outputs out;
  const Eigen::Vector3d va =
      in.point_velocity_air_body_mps - m_p.wash.velocity_body(in.wash) - in.external_air_velocity_body_mps;
  const double v = va.norm();
  out.local_speed_mps = v;
  if (v < 1e-6) {
    return out;
  }
  const double alpha = std::atan2(va.z(), va.x());
  const double beta = std::asin(std::clamp(va.y() / v, -1.0, 1.0));
  const double alpha_deg = units::rad_to_deg(alpha);
  const double psi_deg = -units::rad_to_deg(beta);
  out.alpha_deg = alpha_deg;
  out.beta_deg = -psi_deg;
  constexpr double ft2 = units::m_per_ft * units::m_per_ft;
  constexpr double ft3 = ft2 * units::m_per_ft;
  const double q = 0.5 * in.density_kgpm3 * v * v * low_speed_fade(v, m_p.fade_speed_mps);
  const double drag = q * ft2 * (m_p.drag_ft2(alpha_deg) + m_p.ddrag_ft2(std::abs(psi_deg)));
  const double lift = q * ft2 * (m_p.lift_ft2(alpha_deg) + m_p.dlift_ft2(psi_deg));
  const double side = q * ft2 * m_p.side_ft2(psi_deg);
  const Eigen::Vector3d lift_dir(std::sin(alpha), 0.0, -std::cos(alpha));
  out.force_body_N = -drag * va / v + lift * lift_dir + side * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d m_ref(q * ft3 * m_p.roll_ft3(psi_deg),
                              q * ft3 * (m_p.pitch_ft3(alpha_deg) + m_p.dpitch_ft3(std::abs(psi_deg))),
                              q * ft3 * m_p.yaw_ft3(psi_deg));
  out.moment_body_Nm = m_ref + m_p.reference_body_m.cross(out.force_body_N);
  return out;
}

}  // namespace pilcfd::fdm
