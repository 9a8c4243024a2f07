// Equations, their sources and sign conventions: see fdm/airframe/empennage.hpp (stabilator schedule, fin).
#include "fdm/airframe/empennage.hpp"

#include <algorithm>
#include <cmath>

#include "pilcfd/common/units.hpp"

namespace pilcfd::fdm {

double Empennage::scheduled_incidence_deg(double veq_kt, double collective_pct,
                                          double pitch_rate_degps) {
  const double c = collective_pct;
  const double d_c = -std::clamp(veq_kt - 30.0, 0.0, 50.0) *
                     (0.67 + 0.003286 * (std::clamp(70.0 - c, 0.0, 20.0) + std::clamp(50.0 - c, 0.0, 50.0)));
  const double d_v = -0.1119 * std::clamp(veq_kt - 80.0, 0.0, 67.0);
  return std::clamp(42.0 + d_c + d_v + 0.16 * pitch_rate_degps, -8.0, 39.0);
}

Empennage::Outputs Empennage::evaluate(const Inputs& in) const {
  Outputs out;
  // Servo (second order, rate limited).
  out.incidence_command_deg =
      scheduled_incidence_deg(in.equivalent_airspeed_kt, in.collective_pct, in.pitch_rate_degps);
  out.incidence_dot_degps =
      std::clamp(in.incidence_rate_degps, -m_p.servo_rate_limit_degps, m_p.servo_rate_limit_degps);
  out.incidence_rate_dot_degps2 =
      (out.incidence_command_deg - in.incidence_deg - m_p.servo_b_s * in.incidence_rate_degps) / m_p.servo_a_s2;

  // Stabilator.
  {
    const Eigen::Vector3d va = in.stab_velocity_air_body_mps - m_p.stab_wash.velocity_body(in.wash) -
                               in.stab_external_air_velocity_body_mps;
    const double vxz = std::hypot(va.x(), va.z());
    if (vxz > 1e-6) {
      const double alpha_local =
          std::atan2(va.z(), va.x()) - units::deg_to_rad(m_p.stab_downwash_deg(in.fuselage_alpha_deg));
      const double alpha_s_deg = units::rad_to_deg(alpha_local) + in.incidence_deg;
      const double q = 0.5 * in.density_kgpm3 * vxz * vxz * m_p.stab_q_ratio(in.fuselage_alpha_deg);
      const double lift = q * m_p.stab_area_m2 * m_p.stab_cl(alpha_s_deg);
      const double drag = q * m_p.stab_area_m2 * m_p.stab_cd(alpha_s_deg);
      const Eigen::Vector3d flow_dir(std::cos(alpha_local), 0.0, std::sin(alpha_local));  // body moving along
      const Eigen::Vector3d lift_dir(std::sin(alpha_local), 0.0, -std::cos(alpha_local));
      out.stab_force_body_N = -drag * flow_dir + lift * lift_dir;
    }
  }
  // Vertical fin.
  {
    const Eigen::Vector3d va = in.fin_velocity_air_body_mps - in.fin_external_air_velocity_body_mps;
    const double v = va.norm();
    if (v > 1e-6) {
      const double beta_deg = units::rad_to_deg(std::asin(std::clamp(va.y() / v, -1.0, 1.0)));
      const double beta_f = beta_deg + m_p.fin_sidewash_deg(beta_deg);
      const double q = 0.5 * in.density_kgpm3 * v * v * m_p.fin_q_ratio(beta_deg);
      const double side = -q * m_p.fin_area_m2 * m_p.fin_cy(beta_f);
      const double drag = q * m_p.fin_area_m2 * m_p.fin_cd(beta_f);
      out.fin_force_body_N = -drag * va / v + side * Eigen::Vector3d::UnitY();
    }
  }
  out.force_body_N = out.stab_force_body_N + out.fin_force_body_N;
  out.moment_body_Nm =
      m_p.stab_body_m.cross(out.stab_force_body_N) + m_p.fin_body_m.cross(out.fin_force_body_N);
  return out;
}

}  // namespace pilcfd::fdm
