#pragma once
// Linearisation about a trim (spec fdm.md "Linearisation"): central
// differences of the rotor-averaged rigid-body derivatives with respect to
// the 9 rigid-body states x = (u v w p q r phi theta psi) and the 4 controls
// u = (lat lon col ped) in %. The rotor, inflow, tail-rotor inflow and
// stabilator servo are condensed out: at every perturbed point they are
// re-run to their periodic state (quasi-static), as Trimmer::run_periodic
// does. Units: m/s, rad/s, rad, %; A (9x9) in 1/s or per unit, B (9x4) per %.

#include <Eigen/Core>
#include <complex>
#include <vector>

#include "fdm/trim/trim.hpp"

namespace pilcfd::fdm {

struct LinearModel {
  TrimResult trim;
  Eigen::Matrix<double, 9, 9> a = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 4> b = Eigen::Matrix<double, 9, 4>::Zero();
  std::vector<std::complex<double>> eigenvalues;  // of A, sorted by real part
};

struct LinearizeOptions {
  double velocity_step_mps = 0.5;
  double rate_step_radps = 0.02;
  double angle_step_rad = 0.01;
  double control_step_pct = 0.5;
  int settle_revs = 4;
};

LinearModel linearize(const Trimmer& trimmer, const TrimResult& trim, const LinearizeOptions& opt = {});

}  // namespace pilcfd::fdm
