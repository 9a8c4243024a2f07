#pragma once
// Scheduled linear models of the flight model (from `pilcfd-sim linearize`),
// and the aerodynamic model the NLDI law derives from them.
//
// A linear model about a trim (x0, u0) is x' = A (x - x0) + B (u - u0). Its
// first six rows hold the rigid-body terms (gravity, Coriolis) linearised too;
// the controller keeps those exact, so it takes from A only the aerodynamic
// part: dalpha/dx = A[0:6] - d(rigid)/dx at x0. At trim x' = 0, so the
// aerodynamic acceleration there is alpha0 = -rigid(x0).

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "rigid_body.hpp"

namespace pilcfd::control {

struct LinearModel {
  double speed_kt = 0.0;
  State x_trim = State::Zero();
  Controls u_trim_pct = Controls::Zero();
  Eigen::Matrix<double, 9, 9> a = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 4> b = Eigen::Matrix<double, 9, 4>::Zero();  // per %
};

// The aerodynamic model: alpha(x, u) = alpha0 + Ax (x - x0) + Bu (u - u0).
struct AeroModel {
  State x_trim = State::Zero();
  Controls u_trim_pct = Controls::Zero();
  AeroAccel alpha0 = AeroAccel::Zero();
  Eigen::Matrix<double, 6, 9> ax = Eigen::Matrix<double, 6, 9>::Zero();
  Eigen::Matrix<double, 6, 4> bu = Eigen::Matrix<double, 6, 4>::Zero();

  AeroAccel accel(const State& x, const Controls& u_pct) const {
    return alpha0 + ax * (x - x_trim) + bu * (u_pct - u_trim_pct);
  }
};

// Separates the aerodynamic part of a linear model (see the file comment).
AeroModel aero_model_from(const LinearModel& m, const MassProperties& mp, double g_mps2);

// Models at increasing airspeed; interpolated linearly in airspeed, clamped
// at the ends.
class LinearSchedule {
 public:
  explicit LinearSchedule(std::vector<LinearModel> models);
  // Reads the JSON written by `pilcfd-sim linearize --schedule` (models[]:
  // speed_kt, A, B, trim_state, trim.controls_pct); throws
  // std::runtime_error naming the file and the entry on a malformed one.
  static LinearSchedule load(const std::filesystem::path& file);
  LinearModel at(double speed_kt) const;
  const std::vector<LinearModel>& models() const { return m_models; }

 private:
  std::vector<LinearModel> m_models;
};

}  // namespace pilcfd::control
