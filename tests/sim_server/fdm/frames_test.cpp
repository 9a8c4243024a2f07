// Every transform of the frame chain: orthonormal, right-handed, composes,
// and maps known directions where the conventions say.
#include <gtest/gtest.h>

#include "fdm/core/frames.hpp"
#include "pilcfd/common/units.hpp"

namespace f = pilcfd::fdm::frames;
using f::Mat3;
using f::Vec3;
constexpr double pi = pilcfd::units::pi;

namespace {
void expect_rotation(const Mat3& m) {
  EXPECT_LT((m * m.transpose() - Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
}
void expect_vec(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << " expected " << b.transpose();
}
}  // namespace

TEST(Frames, AllTransformsAreProperRotations) {
  for (double a : {-2.0, -0.3, 0.0, 0.7, 1.9, 3.1}) {
    expect_rotation(f::rotating_to_shaft(a));
    expect_rotation(f::shaft_to_body(a));
    expect_rotation(f::blade_to_rotating(a, 0.5 * a));
    expect_rotation(f::body_to_ned(f::quat_from_euler(a, 0.3 * a, -a)));
  }
  expect_rotation(f::ned_to_cfd());  // diag(-1, 1, -1): a half turn about East
}

TEST(Frames, AzimuthFromTailInDirectionOfRotation) {
  // psi = 0: blade over the tail; psi = 90 deg: over the right (advancing) side.
  expect_vec(f::rotating_to_shaft(0.0) * Vec3::UnitY(), Vec3(-1, 0, 0));
  expect_vec(f::rotating_to_shaft(pi / 2) * Vec3::UnitY(), Vec3(0, 1, 0));
  expect_vec(f::rotating_to_shaft(pi) * Vec3::UnitY(), Vec3(1, 0, 0));
  // z_r is up (against z_s, which points down the shaft).
  expect_vec(f::rotating_to_shaft(0.4) * Vec3::UnitZ(), Vec3(0, 0, -1));
  // x_r points to the trailing edge: against the motion of the blade. Counter-
  // clockwise from above: at psi = 0 the blade over the tail moves to the right.
  expect_vec(f::rotating_to_shaft(0.0) * Vec3::UnitX(), Vec3(0, -1, 0));
}

TEST(Frames, ShaftTiltedForward) {
  const Mat3 c = f::shaft_to_body(pilcfd::units::deg_to_rad(3.0));
  const Vec3 thrust_axis = c * Vec3(0, 0, -1);
  EXPECT_GT(thrust_axis.x(), 0.0);  // thrust leans forward
  EXPECT_NEAR(thrust_axis.x(), std::sin(pilcfd::units::deg_to_rad(3.0)), 1e-12);
  EXPECT_LT((f::shaft_to_body(0.0) - Mat3::Identity()).norm(), 1e-15);
}

TEST(Frames, BladeAxesFollowFlapAndLag) {
  // Span axis equals the normalised coupling.md position formula.
  const double b = 0.1;
  const double d = 0.07;
  const Mat3 c = f::blade_to_rotating(b, d);
  const Vec3 p = f::blade_point_rotating(0.0, 1.0, b, d);
  expect_vec(c.col(1), p);
  // Positive flap raises the tip (z_r up), positive lag moves it toward x_r.
  EXPECT_GT(f::blade_point_rotating(0.38, 7.0, 0.05, 0.0).z(), 0.0);
  EXPECT_GT(f::blade_point_rotating(0.38, 7.0, 0.0, 0.05).x(), 0.0);
  expect_vec(f::blade_point_rotating(0.38, 7.0, 0.0, 0.0), Vec3(0, 7.38, 0));
  // The blade normal is d(span)/d(beta).
  const double h = 1e-6;
  const Vec3 ds = (f::blade_point_rotating(0.0, 1.0, b + h, d) - f::blade_point_rotating(0.0, 1.0, b - h, d)) / (2 * h);
  expect_vec(c.col(2), ds, 1e-8);
}

TEST(Frames, EulerQuaternionRoundTripAndKnownRotations) {
  const Vec3 e(0.2, -0.4, 2.5);
  const Vec3 back = f::euler_from_quat(f::quat_from_euler(e.x(), e.y(), e.z()));
  expect_vec(back, e, 1e-12);
  // Yaw 90 deg: body x points east.
  expect_vec(f::body_to_ned(f::quat_from_euler(0, 0, pi / 2)) * Vec3::UnitX(), Vec3(0, 1, 0));
  // Pitch up 90 deg: body x points up (-D).
  expect_vec(f::body_to_ned(f::quat_from_euler(0, pi / 2 - 1e-9, 0)) * Vec3::UnitX(), Vec3(0, 0, -1), 1e-8);
  // Roll right 90 deg: body y points down.
  expect_vec(f::body_to_ned(f::quat_from_euler(pi / 2, 0, 0)) * Vec3::UnitY(), Vec3(0, 0, 1));
}

TEST(Frames, ChainComposesToCfd) {
  // A blade tip over the tail, level aircraft heading north at 100 m up:
  // rotating -> shaft -> body -> NED -> CFD.
  const double r = 8.0;
  const Vec3 hub(0.4, 0.0, -1.7);
  const Mat3 c_bs = f::shaft_to_body(0.0);
  const Vec3 p_r = f::blade_point_rotating(0.0, r, 0.0, 0.0);
  const Vec3 p_s = f::rotating_to_shaft(0.0) * p_r;
  const Vec3 p_b = f::shaft_point_to_body(p_s, hub, c_bs);
  const Vec3 cg_ned(0.0, 0.0, -100.0);
  const Vec3 p_n = f::body_point_to_earth(p_b, cg_ned, f::body_to_ned(f::quat_from_euler(0, 0, 0)));
  const Vec3 p_cfd = f::ned_to_cfd() * p_n;
  expect_vec(p_n, Vec3(0.4 - r, 0.0, -101.7));
  expect_vec(p_cfd, Vec3(r - 0.4, 0.0, 101.7));
  // Composition: one matrix equals the product of the chain.
  const Mat3 chain = f::ned_to_cfd() * f::body_to_ned(f::quat_from_euler(0.1, 0.2, 0.3)) * c_bs *
                     f::rotating_to_shaft(1.0);
  const Vec3 v(0.3, -0.2, 0.9);
  expect_vec(chain * v, f::ned_to_cfd() * (f::body_to_ned(f::quat_from_euler(0.1, 0.2, 0.3)) *
                                           (c_bs * (f::rotating_to_shaft(1.0) * v))));
}
