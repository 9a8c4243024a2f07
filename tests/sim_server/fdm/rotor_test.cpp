// Main rotor: blade natural frequencies from a free response in vacuum (they
// come out of the blade equations, nothing imposes them), and the hover
// thrust / torque sign and balance checks of the blade-element loads.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fdm/aircraft/integrator.hpp"
#include "fdm/aircraft/model.hpp"
#include "fdm/core/frames.hpp"
#include "fdm/trim/trim.hpp"
#include "pilcfd/common/units.hpp"
#include "test_support.hpp"

using namespace pilcfd::fdm;
constexpr double pi = pilcfd::units::pi;

namespace {

// Free response of the blades at constant rotor speed in vacuum; returns the
// mean frequency (per rev) of the chosen coordinate (0 flap, 2 lag) from
// its zero crossings, and the amplitude ratio last / first cycle.
struct Response {
  double per_rev = 0.0;
  double decay = 0.0;
};

Response free_response(const MainRotor& rotor, int coordinate, double revs) {
  const double omega = 27.0;
  using V4 = Eigen::Vector4d;
  MainRotor::Inputs in;
  in.omega_radps = omega;
  in.density_kgpm3 = 0.0;  // vacuum
  V4 x(0.0, 0.0, 0.0, 0.0);
  x[coordinate] = pilcfd::units::deg_to_rad(1.0);
  const double dt = 2.0 * pi / omega / 200.0;
  double t = 0.0;
  std::vector<double> crossings;
  double first_peak = 0.0;
  double last_peak = 0.0;
  const auto f = [&](const V4& s) {
    MainRotor::Inputs i = in;
    for (auto& b : i.blades) {
      b = BladeState{s[0], s[1], s[2], s[3]};
    }
    const MainRotor::Aero aero = rotor.aerodynamics(i);
    const MainRotor::Dynamics d = rotor.dynamics(i, aero);
    return V4(s[1], d.beta_ddot_radps2[0], s[3], d.delta_ddot_radps2[0]);
  };
  const int steps = static_cast<int>(revs * 200);
  for (int k = 0; k < steps; ++k) {
    in.azimuth_rad = omega * t;
    const V4 next = rk4_step(x, dt, f);
    if ((x[coordinate] > 0.0) != (next[coordinate] > 0.0)) {
      crossings.push_back(t + dt * x[coordinate] / (x[coordinate] - next[coordinate]));
    }
    const double a = std::abs(next[coordinate]);
    if (k < steps / 10) {
      first_peak = std::max(first_peak, a);
    }
    if (k >= steps - steps / 10) {
      last_peak = std::max(last_peak, a);
    }
    x = next;
    t += dt;
  }
  Response r;
  const double half_periods = static_cast<double>(crossings.size() - 1);
  const double period = 2.0 * (crossings.back() - crossings.front()) / half_periods;
  r.per_rev = (2.0 * pi / period) / omega;
  r.decay = last_peak / first_peak;
  return r;
}

}  // namespace

TEST(MainRotorBlade, FlapFrequencyFromInertias) {
  const auto& p = test::uh60a().main_rotor;
  const MainRotor rotor(p);
  const Response r = free_response(rotor, 0, 20.0);
  const double expected = std::sqrt(1.0 + p.hinge_offset_m * p.blade_first_moment_kgm / p.blade_flap_inertia_kgm2);
  EXPECT_NEAR(r.per_rev, expected, 2e-3);
  EXPECT_NEAR(r.per_rev, 1.035, 5e-3);
  EXPECT_NEAR(r.decay, 1.0, 0.02);  // no damping in vacuum
}

TEST(MainRotorBlade, LagFrequencyFromInertiasAndSpring) {
  auto p = test::uh60a().main_rotor;
  p.lag_damper_arm_m = 0.0;  // natural frequency: spring and centrifugal stiffness only
  const MainRotor rotor(p);
  const Response r = free_response(rotor, 2, 40.0);
  const double omega = 27.0;
  const double expected = std::sqrt(p.hinge_offset_m * p.blade_first_moment_kgm / p.blade_flap_inertia_kgm2 +
                                    p.lag_spring_Nm_per_rad / (p.blade_flap_inertia_kgm2 * omega * omega));
  EXPECT_NEAR(r.per_rev, expected, 3e-3);
  EXPECT_NEAR(r.per_rev, 0.29, 0.01);
  // With the damper the motion decays and the frequency stays near 0.29 /rev.
  const MainRotor damped(test::uh60a().main_rotor);
  const Response d = free_response(damped, 2, 40.0);
  EXPECT_NEAR(d.per_rev, 0.29, 0.015);
  EXPECT_LT(d.decay, 0.5);
}

TEST(MainRotorHover, ThrustTorqueSignsAndBalances) {
  const Model model(test::uh60a());
  const Trimmer trimmer(model);
  FlightCondition fc;
  double previous_thrust = 0.0;
  for (double col : {40.0, 50.0, 60.0}) {
    ModelInputs in = trimmer.inputs_for(fc, ControlsPct{50.0, 50.0, col, 50.0});
    StateVector x = trimmer.body_state(fc, 0.0, 0.0, model.initial_state({0, 0, 0}, 0, 0, 0, 0.0, in));
    const RevolutionAverage a = trimmer.run_periodic(x, in, 30);
    EXPECT_GT(a.thrust_N, previous_thrust) << "thrust must grow with collective";
    previous_thrust = a.thrust_N;
    EXPECT_GT(a.hub_torque_Nm, 0.0);   // the shaft drives the rotor against the air
    EXPECT_GT(a.a0_rad, 0.0);          // blades cone up
    EXPECT_GT(a.mean_lag_rad, 0.0);    // and lag back
    EXPECT_LT(a.max_blade_state_change, 1e-3);  // periodic
    // Hub loads carry the aerodynamic torque (power = torque x Omega both ways).
    EXPECT_NEAR(a.hub_torque_Nm, a.aero_torque_Nm, 0.01 * a.aero_torque_Nm);
    // Inflow from momentum theory on the rotor's own C_T (uniform part).
    EXPECT_NEAR(a.lambda0, std::sqrt(a.ct / 2.0), 0.01 * a.lambda0);
    // Figure of merit: ideal induced power over shaft power.
    const double rho = 1.225;
    const double area = model.main_rotor().disk_area_m2();
    const double p_ideal = a.thrust_N * std::sqrt(a.thrust_N / (2.0 * rho * area));
    const double fm = p_ideal / (a.hub_torque_Nm * 27.0);
    EXPECT_GT(fm, 0.6) << "collective " << col;
    EXPECT_LT(fm, 0.85) << "collective " << col;
    // The rotor thrust comes through the hub: its shaft-axis component matches.
    const Eigen::Vector3d shaft_up = -pilcfd::fdm::frames::shaft_to_body(model.config().main_rotor.shaft_tilt_rad).col(2);
    EXPECT_NEAR(a.hub_force_body_N.dot(shaft_up), a.thrust_N, 0.01 * a.thrust_N);
  }
}

TEST(MainRotorSegments, PositionsAndForcesForTheCoupling) {
  const Model model(test::uh60a());
  const Trimmer trimmer(model);
  FlightCondition fc;
  ModelInputs in = trimmer.inputs_for(fc, ControlsPct{50.0, 50.0, 50.0, 50.0});
  StateVector x = trimmer.body_state(fc, 0.0, 0.0, model.initial_state({0, 0, 0}, 0, 0, 0, 0.0, in));
  trimmer.run_periodic(x, in, 10);
  in.want_segments = true;
  Diagnostics d;
  model.derivative(x, in, &d);
  const auto& aero = d.rotor_aero;
  const int n = k_blades * model.main_rotor().segments();
  ASSERT_EQ(aero.segment_count, n);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const auto& mr = model.config().main_rotor;
  const Eigen::Matrix3d c_bs = pilcfd::fdm::frames::shaft_to_body(mr.shaft_tilt_rad);
  for (int i = 0; i < n; ++i) {
    const SegmentSample& s = aero.segments[static_cast<std::size_t>(i)];
    sum += s.force_body_N;
    // Shaft and body positions are the same point.
    EXPECT_LT((s.position_body_m - (mr.hub_body_m + c_bs * s.position_shaft_m)).norm(), 1e-9);
    EXPECT_NEAR(s.position_rotating_m.norm(), s.position_shaft_m.norm(), 1e-9);
    EXPECT_GT(s.r_over_R, mr.root_cutout_r);
    EXPECT_LT(s.r_over_R, 1.0);
  }
  // The segment forces add up to the rotor's aerodynamic thrust.
  EXPECT_NEAR(-(c_bs.transpose() * sum).z(), aero.thrust_N, 1e-6 * aero.thrust_N);
}

TEST(MainRotorSegments, ExternalVelocityEntersAsAirVelocity) {
  // A uniform downward air velocity (as the CFD would return) replaces the
  // Pitt-Peters inflow: with the same velocity the thrust must match.
  const Model model(test::uh60a());
  const Trimmer trimmer(model);
  FlightCondition fc;
  ModelInputs in = trimmer.inputs_for(fc, ControlsPct{50.0, 50.0, 50.0, 50.0});
  StateVector x = trimmer.body_state(fc, 0.0, 0.0, model.initial_state({0, 0, 0}, 0, 0, 0, 0.0, in));
  x[sx::inflow + 1] = 0.0;
  x[sx::inflow + 2] = 0.0;
  Diagnostics pp;
  model.derivative(x, in, &pp);
  const double vi = x[sx::inflow] * 27.0 * model.config().main_rotor.radius_m;
  ExternalFlow ext;
  const Eigen::Matrix3d c_bs = pilcfd::fdm::frames::shaft_to_body(model.config().main_rotor.shaft_tilt_rad);
  ext.segments.assign(static_cast<std::size_t>(k_blades * model.main_rotor().segments()), c_bs.col(2) * vi);
  ModelInputs coupled = in;
  coupled.inflow_source = InflowSource::external;
  coupled.external = &ext;
  Diagnostics cfd;
  model.derivative(x, coupled, &cfd);
  EXPECT_NEAR(cfd.rotor_aero.thrust_N, pp.rotor_aero.thrust_N, 1e-6 * pp.rotor_aero.thrust_N);
  // No inflow at all gives much more thrust (sign check of the air velocity).
  ext.segments.assign(ext.segments.size(), Eigen::Vector3d::Zero());
  Diagnostics none;
  model.derivative(x, coupled, &none);
  EXPECT_GT(none.rotor_aero.thrust_N, 1.3 * pp.rotor_aero.thrust_N);
  // One-way airwake: superposed on Pitt-Peters. Zero airwake changes nothing;
  // an upward gust through the disk raises the thrust.
  ModelInputs airwake = in;
  airwake.inflow_source = InflowSource::airwake;
  airwake.external = &ext;
  Diagnostics calm;
  model.derivative(x, airwake, &calm);
  EXPECT_DOUBLE_EQ(calm.rotor_aero.thrust_N, pp.rotor_aero.thrust_N);
  ext.segments.assign(ext.segments.size(), -2.0 * c_bs.col(2));
  Diagnostics gust;
  model.derivative(x, airwake, &gust);
  EXPECT_GT(gust.rotor_aero.thrust_N, 1.05 * pp.rotor_aero.thrust_N);
}

TEST(MainRotorBlade, ConingRespondsToLoadFactor) {
  // In vacuum the equilibrium coning is set by the blade weight against the
  // centrifugal stiffness: (I + e S) Omega^2 beta = -S (a_up + g). An upward
  // hub acceleration of 1 g doubles the droop.
  auto p = test::uh60a().main_rotor;
  p.shaft_tilt_rad = 0.0;
  const MainRotor rotor(p);
  const auto equilibrium = [&](double a_up) {
    MainRotor::Inputs in;
    in.omega_radps = 27.0;
    in.density_kgpm3 = 0.0;
    in.gravity_body_mps2 = Eigen::Vector3d(0.0, 0.0, pilcfd::units::g0_mps2);
    in.hub_acceleration_body_mps2 = Eigen::Vector3d(0.0, 0.0, -a_up);
    const auto beta_ddot = [&](double beta) {
      for (auto& b : in.blades) {
        b = BladeState{beta, 0.0, 0.0, 0.0};
      }
      return rotor.dynamics(in, rotor.aerodynamics(in)).beta_ddot_radps2[0];
    };
    double b0 = 0.0;
    double b1 = -0.01;
    for (int i = 0; i < 20 && std::abs(b1 - b0) > 1e-14; ++i) {
      const double f0 = beta_ddot(b0);
      const double f1 = beta_ddot(b1);
      const double b2 = b1 - f1 * (b1 - b0) / (f1 - f0);
      b0 = b1;
      b1 = b2;
    }
    return b1;
  };
  const double g = pilcfd::units::g0_mps2;
  const double beta_g = equilibrium(0.0);
  const double expected = -p.blade_first_moment_kgm * g /
                          ((p.blade_flap_inertia_kgm2 + p.hinge_offset_m * p.blade_first_moment_kgm) * 27.0 * 27.0);
  EXPECT_NEAR(beta_g, expected, 1e-3 * std::abs(expected));
  EXPECT_NEAR(equilibrium(g) / beta_g, 2.0, 1e-3);
}
