#pragma once
// The modes of a linearisation (linearize.hpp): each distinct eigenvalue of
// A (a complex pair once, with im >= 0), what it is (frequency and damping
// ratio, or time constant) and a name from its eigenvectors.
//
// The shares are the modal participation factors p_ki = |l_ik r_ki| (right
// eigenvector r_i, left eigenvector l_i = row i of R^-1), normalised over
// the nine states u v w p q r phi theta psi: unlike the eigenvector's own
// components they do not depend on the units of the states, nor on how each
// eigenvector is scaled. The longitudinal share is that of u w q theta, the
// lateral-directional share that of v p r phi psi; a rate and its angle
// (p phi, q theta, r psi) count as one motion when the mode is named:
//   |lambda| < 1e-3          heading (neutral) when psi holds half, else neutral
//   oscillatory (|im| > 1e-3) longitudinal: phugoid (hover: longitudinal hover
//                            oscillation) when u + q outweighs w, else
//                            short-period pitch; lateral: hover: lateral hover
//                            oscillation, else Dutch roll when v + r outweighs
//                            p, else lateral oscillation
//   real                     forward flight, lateral share >= 0.6 and
//                            |re| < 0.3: spiral; else the subsidence of the
//                            dominant motion (heave w, roll p, pitch q, yaw r,
//                            speed u, sideslip v)
// "Hover" is below 15 kt. Plain Eigen; no clock, no I/O.

#include <Eigen/Core>
#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

namespace pilcfd::fdm {

// The rigid-body states of a LinearModel, in order.
inline constexpr std::array<const char*, 9> k_rigid_states = {"u", "v", "w", "p", "q", "r", "phi", "theta", "psi"};

struct Mode {
  std::complex<double> eigenvalue;  // 1/s; im >= 0 (one of a conjugate pair)
  std::string name;
  std::array<double, 9> shares{};   // participation of each state, summing to 1
  std::array<int, 3> largest{};     // the states of the three largest shares, largest first
  double longitudinal_share = 0.0;  // u w q theta
  double lateral_share = 0.0;       // v p r phi psi
  std::optional<double> period_s;        // oscillatory: 2 pi / im
  std::optional<double> damping_ratio;   // oscillatory: -re / |lambda|
  std::optional<double> time_constant_s; // real, re != 0: -1 / re (negative: unstable)
};

// The modes of A, by increasing real part.
std::vector<Mode> identify_modes(const Eigen::Matrix<double, 9, 9>& a, double speed_kt);

}  // namespace pilcfd::fdm
