// Modal identification (fdm/trim/modes.hpp) on a system matrix whose modes
// are known in closed form: decoupled blocks, each a real mode of one state
// (share 1) or a rotation block [[s, -w], [w, s]] of two states (eigenvalues
// s +- i w, eigenvectors (1, -+i) / sqrt 2: each state participates 1/2).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "fdm/trim/modes.hpp"

using pilcfd::fdm::identify_modes;
using pilcfd::fdm::Mode;

namespace {

enum { U, V, W, P, Q, R, PHI, THETA, PSI };
using Mat9 = Eigen::Matrix<double, 9, 9>;

void rotation_block(Mat9& a, int i, int k, double s, double w) {
  a(i, i) = s;
  a(i, k) = -w;
  a(k, i) = w;
  a(k, k) = s;
}

// Roll -4, pitch -2, heave -0.5, Dutch roll (v r) -0.3 +- 1.5i, spiral (phi)
// -0.1, heading (psi) 0, phugoid (u theta) 0.1 +- 0.4i.
Mat9 known_modes() {
  Mat9 a = Mat9::Zero();
  a(P, P) = -4.0;
  a(Q, Q) = -2.0;
  a(W, W) = -0.5;
  rotation_block(a, V, R, -0.3, 1.5);
  a(PHI, PHI) = -0.1;
  rotation_block(a, U, THETA, 0.1, 0.4);
  return a;
}

}  // namespace

TEST(Modes, KnownBlocksGiveTheirEigenvaluesFiguresAndNamesInForwardFlight) {
  const std::vector<Mode> m = identify_modes(known_modes(), 80.0);
  ASSERT_EQ(m.size(), 7u);  // nine eigenvalues, two conjugate pairs
  const char* names[] = {"roll subsidence", "pitch subsidence", "heave subsidence", "Dutch roll", "spiral",
                         "heading (neutral)", "phugoid"};
  const double re[] = {-4.0, -2.0, -0.5, -0.3, -0.1, 0.0, 0.1};
  const double im[] = {0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.4};
  for (std::size_t i = 0; i < m.size(); ++i) {
    EXPECT_EQ(m[i].name, names[i]) << i;
    EXPECT_NEAR(m[i].eigenvalue.real(), re[i], 1e-12) << i;
    EXPECT_NEAR(m[i].eigenvalue.imag(), im[i], 1e-12) << i;
    double sum = 0.0;
    for (double s : m[i].shares) sum += s;
    EXPECT_NEAR(sum, 1.0, 1e-12) << i;
    EXPECT_NEAR(m[i].longitudinal_share + m[i].lateral_share, 1.0, 1e-12) << i;
  }
  // Real modes: the one state; time constants -1/re.
  EXPECT_NEAR(m[0].shares[P], 1.0, 1e-12);
  EXPECT_NEAR(*m[0].time_constant_s, 0.25, 1e-12);
  EXPECT_NEAR(*m[2].time_constant_s, 2.0, 1e-12);
  EXPECT_NEAR(*m[4].time_constant_s, 10.0, 1e-12);
  EXPECT_FALSE(m[5].time_constant_s);  // neutral
  EXPECT_EQ(m[2].largest[0], W);
  EXPECT_NEAR(m[2].longitudinal_share, 1.0, 1e-12);
  EXPECT_NEAR(m[4].lateral_share, 1.0, 1e-12);
  // Oscillations: each of the two states 1/2; period 2 pi / w, damping -s / |lambda|.
  EXPECT_NEAR(m[3].shares[V], 0.5, 1e-12);
  EXPECT_NEAR(m[3].shares[R], 0.5, 1e-12);
  EXPECT_NEAR(*m[3].period_s, 2.0 * M_PI / 1.5, 1e-12);
  EXPECT_NEAR(*m[3].damping_ratio, 0.3 / std::hypot(0.3, 1.5), 1e-12);
  EXPECT_NEAR(m[6].shares[U], 0.5, 1e-12);
  EXPECT_NEAR(m[6].shares[THETA], 0.5, 1e-12);
  EXPECT_NEAR(*m[6].period_s, 2.0 * M_PI / 0.4, 1e-12);
  EXPECT_NEAR(*m[6].damping_ratio, -0.1 / std::hypot(0.1, 0.4), 1e-12);  // unstable
  EXPECT_FALSE(m[6].time_constant_s);
}

TEST(Modes, HoverNamesTheOscillationsAndTheSlowRollModeOtherwise) {
  const std::vector<Mode> m = identify_modes(known_modes(), 0.0);
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(m[3].name, "lateral hover oscillation");
  EXPECT_EQ(m[4].name, "roll subsidence");  // phi: no spiral in hover
  EXPECT_EQ(m[6].name, "longitudinal hover oscillation (phugoid-like)");
}

TEST(Modes, SharesDoNotDependOnTheUnitsOfTheStates) {
  // The same system in other units (x' = D x: A' = D A D^-1) and with the
  // blocks coupled one way (a lower-triangular term changes the
  // eigenvectors, not the eigenvalues).
  Mat9 a = known_modes();
  a(W, P) = 0.7;  // heave driven by roll
  Eigen::Matrix<double, 9, 1> d;
  d << 1.0, 3.28, 0.1, 57.3, 10.0, 0.5, 2.0, 100.0, 0.01;
  const Mat9 scaled = d.asDiagonal() * a * d.cwiseInverse().asDiagonal();
  const std::vector<Mode> m0 = identify_modes(a, 80.0);
  const std::vector<Mode> m1 = identify_modes(scaled, 80.0);
  ASSERT_EQ(m0.size(), m1.size());
  for (std::size_t i = 0; i < m0.size(); ++i) {
    EXPECT_EQ(m0[i].name, m1[i].name);
    EXPECT_NEAR(std::abs(m0[i].eigenvalue - m1[i].eigenvalue), 0.0, 1e-9);
    for (std::size_t k = 0; k < 9; ++k) EXPECT_NEAR(m0[i].shares[k], m1[i].shares[k], 1e-9) << i << " " << k;
  }
  // Roll drives heave: the roll mode is all roll, the heave mode all heave
  // (a one-way coupling moves no participation; the eigenvector of the roll
  // mode has a heave part, its left eigenvector none).
  EXPECT_NEAR(m0[0].shares[P], 1.0, 1e-12);
  EXPECT_NEAR(m0[2].shares[W], 1.0, 1e-12);
}
