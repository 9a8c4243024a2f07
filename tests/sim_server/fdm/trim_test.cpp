// Trim: converges over the flight envelope of the issue and the trimmed
// aircraft balances forces the way the physics says it must.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "fdm/aircraft/integrator.hpp"
#include "fdm/core/frames.hpp"
#include "fdm/trim/linearize.hpp"
#include "fdm/trim/trim.hpp"
#include "pilcfd/common/units.hpp"
#include "test_support.hpp"

using namespace pilcfd::fdm;
namespace u = pilcfd::units;

namespace {
const Model& model() {
  static const Model m(test::uh60a());
  return m;
}
const Trimmer& trimmer() {
  static const Trimmer t(model());
  return t;
}
FlightCondition level(double kt, double fpm = 0.0) {
  FlightCondition fc;
  fc.speed_mps = u::kt_to_mps(kt);
  fc.climb_mps = fpm * u::mps_per_fpm;
  return fc;
}
Eigen::Matrix3d c_nb(const TrimResult& t) {
  return frames::body_to_ned(frames::quat_from_euler(t.roll_rad, t.pitch_rad, 0.0));
}
}  // namespace

TEST(Trim, HoverBalancesAndMatchesMomentumTheory) {
  const TrimResult t = trimmer().solve(level(0.0));
  ASSERT_TRUE(t.converged) << t.residual;
  EXPECT_LT(t.residual, trimmer().options().tolerance);
  const auto& a = t.average;
  const double weight = test::uh60a().gross_weight_N;
  // Vertical (earth) balance: main rotor + canted tail rotor lift = weight + downloads.
  const Eigen::Matrix3d c = c_nb(t);
  const double mr_up = -(c * a.hub_force_body_N).z();
  const double tr_up = -(c * a.tail_force_body_N).z();
  const double download = (c * (a.fuselage_force_body_N + a.empennage_force_body_N)).z();
  EXPECT_GT(download, 0.005 * weight);  // the wash pushes the airframe down
  EXPECT_NEAR(mr_up + tr_up, weight + download, 0.002 * weight);
  // Tail rotor thrust times its arm balances the main-rotor torque.
  const auto& cfg = test::uh60a();
  const double arm = -cfg.tail_rotor.hub_body_m.x();
  const double tr_yaw = a.tail_thrust_N * std::cos(cfg.tail_rotor.cant_rad) * arm;
  EXPECT_NEAR(tr_yaw, a.hub_torque_Nm, 0.05 * a.hub_torque_Nm);
  EXPECT_NEAR(u::N_to_lbf(a.tail_thrust_N), 1000.0, 150.0);  // data README: about 1,000 lb
  // Power = torque x rotor speed, from the hub and from the blade elements.
  EXPECT_NEAR(t.main_power_W, a.hub_torque_Nm * 27.0, 1e-6 * t.main_power_W);
  EXPECT_NEAR(a.hub_torque_Nm, a.aero_torque_Nm, 0.01 * a.aero_torque_Nm);
  // Data README checks: C_T about 0.0057, v_h about 11.8 m/s, total about 1,700-2,000 shp
  // (this model has no transmission or accessory losses: allow down to 1,500).
  EXPECT_NEAR(a.ct, 0.0057, 0.0003);
  EXPECT_NEAR(a.mean_induced_velocity_mps, 11.8, 0.5);
  EXPECT_GT(u::W_to_hp(t.total_power_W), 1500.0);
  EXPECT_LT(u::W_to_hp(t.total_power_W), 2000.0);
  EXPECT_GT(t.pitch_rad, 0.0);  // nose-up hover attitude
}

TEST(Trim, LevelFlightSweep0To150Kt) {
  std::map<int, TrimResult> trims;
  const TrimResult* prev = nullptr;
  for (int kt = 0; kt <= 150; kt += 10) {
    trims[kt] = trimmer().solve(level(kt), prev);
    const TrimResult& t = trims[kt];
    ASSERT_TRUE(t.converged) << kt << " kt: residual " << t.residual;
    EXPECT_LT(t.residual, trimmer().options().tolerance) << kt;
    prev = &t;
    // Power equals torque times rotor speed everywhere, both ways.
    EXPECT_NEAR(t.average.hub_torque_Nm, t.average.aero_torque_Nm, 0.01 * t.average.aero_torque_Nm) << kt;
  }
  // Power bucket between 50 and 90 kt, well below hover and 150 kt power.
  int min_kt = 0;
  for (const auto& [kt, t] : trims) {
    if (t.total_power_W < trims[min_kt].total_power_W) {
      min_kt = kt;
    }
  }
  EXPECT_GE(min_kt, 50);
  EXPECT_LE(min_kt, 90);
  EXPECT_LT(trims[min_kt].total_power_W, 0.75 * trims[0].total_power_W);
  EXPECT_GT(trims[150].total_power_W, trims[min_kt].total_power_W * 1.5);
  // Pitch attitude falls with speed (nose down at high speed).
  EXPECT_GT(trims[0].pitch_rad, trims[150].pitch_rad + u::deg_to_rad(3.0));
  // The longitudinal stick moves forward (toward 0 %) with speed.
  EXPECT_LT(trims[150].controls.longitudinal, trims[0].controls.longitudinal - 20.0);
}

TEST(Trim, ClimbAndDescent1000FpmAndGroundEffect) {
  for (double kt : {0.0, 60.0, 100.0}) {
    const TrimResult lv = trimmer().solve(level(kt));
    ASSERT_TRUE(lv.converged);
    for (double fpm : {1000.0, -1000.0}) {
      const TrimResult t = trimmer().solve(level(kt, fpm), &lv);
      ASSERT_TRUE(t.converged) << kt << " kt, " << fpm << " fpm: residual " << t.residual;
      // Climbing costs power, descending saves it; roughly W * climb rate.
      const double dp = t.total_power_W - lv.total_power_W;
      const double wv = test::uh60a().gross_weight_N * fpm * u::mps_per_fpm;
      EXPECT_GT(dp * fpm, 0.0);
      EXPECT_NEAR(dp, wv, 0.6 * std::abs(wv)) << kt << " kt " << fpm << " fpm";
    }
  }
  FlightCondition ige = level(0.0);
  ige.hub_height_agl_m = test::uh60a().main_rotor.radius_m;  // z/R = 1
  const TrimResult oge = trimmer().solve(level(0.0));
  const TrimResult t = trimmer().solve(ige, &oge);
  ASSERT_TRUE(t.converged) << t.residual;
  EXPECT_LT(t.average.ground_effect_factor, 1.0);
  EXPECT_LT(t.total_power_W, 0.97 * oge.total_power_W);
  EXPECT_LT(t.controls.collective, oge.controls.collective);
}

TEST(Linearize, HoverDerivativesHaveTheKnownSigns) {
  const TrimResult t = trimmer().solve(level(0.0));
  ASSERT_TRUE(t.converged);
  const LinearModel lm = linearize(trimmer(), t);
  // Kinematics: phi_dot = p, theta_dot = q (level hover), psi_dot = r.
  EXPECT_NEAR(lm.a(6, 3), 1.0, 0.05);
  EXPECT_NEAR(lm.a(7, 4), 1.0, 0.05);
  // Gravity: u_dot = -g cos(theta) d theta, v_dot = g d phi.
  EXPECT_NEAR(lm.a(0, 7), -u::g0_mps2 * std::cos(t.pitch_rad), 0.3);
  EXPECT_NEAR(lm.a(1, 6), u::g0_mps2 * std::cos(t.pitch_rad), 0.3);
  // Heave damping Z_w < 0 (about -0.3 /s for this class), pitch damping M_q < 0,
  // speed stability M_u > 0, roll damping L_p < 0.
  EXPECT_LT(lm.a(2, 2), -0.1);
  EXPECT_GT(lm.a(2, 2), -1.0);
  EXPECT_LT(lm.a(4, 4), 0.0);
  EXPECT_GT(lm.a(4, 0), 0.0);
  EXPECT_LT(lm.a(3, 3), 0.0);
  // Collective makes the aircraft climb (w_dot < 0), forward stick (lower %)
  // pitches the nose down (q_dot > 0 per % aft).
  EXPECT_LT(lm.b(2, 2), 0.0);
  EXPECT_GT(lm.b(4, 1), 0.0);
  // The hover is unstable (an oscillatory pair with positive real part).
  bool unstable = false;
  for (const auto& e : lm.eigenvalues) {
    unstable = unstable || (e.real() > 0.0 && std::abs(e.imag()) > 0.05);
  }
  EXPECT_TRUE(unstable);
}

TEST(Trim, FreeFlightFromTrimStartsInEquilibrium) {
  // The trimmed state, flown by the governed model with the 0.01 s integrator,
  // must start in equilibrium: over 1 s the open-loop drift stays small
  // (measured: about 0.002 m/s and 0.001 rad/s).
  for (double kt : {0.0, 100.0}) {
    const TrimResult t = trimmer().solve(level(kt));
    ASSERT_TRUE(t.converged);
    StateVector x = t.state;
    for (int i = 0; i < 100; ++i) {
      step(model(), x, t.inputs, default_step_s);
    }
    const StateVector d = x - t.state;
    EXPECT_LT(d.segment<3>(sx::velocity).norm(), 0.05) << kt << " kt: " << d.segment<3>(sx::velocity).transpose();
    EXPECT_LT(d.segment<3>(sx::rates).norm(), 0.01) << kt << " kt: " << d.segment<3>(sx::rates).transpose();
    EXPECT_NEAR(x[sx::omega], t.omega_radps, 0.001 * t.omega_radps) << kt;
  }
}

TEST(Trim, NonConvergenceIsReportedWithWhatWasTried) {
  TrimOptions opt;
  opt.max_iterations = 1;
  const Trimmer t1(model(), opt);
  const TrimResult t = t1.solve(level(80.0));
  EXPECT_FALSE(t.converged);
  EXPECT_GT(t.residual, opt.tolerance);
  ASSERT_GE(t.tried.size(), 1u);
  EXPECT_NE(t.tried.front().find("Newton iterations, residual"), std::string::npos) << t.tried.front();
}

TEST(DriveTrain, GovernorHoldsRotorSpeedThroughACollectiveStep) {
  // Body frozen at the hover trim, rotor governed: +5 % collective droops
  // the rotor speed (engine lag), the governor's integral brings it back.
  const TrimResult t = trimmer().solve(level(0.0));
  ASSERT_TRUE(t.converged);
  StateVector x = t.state;
  ModelInputs in = t.inputs;
  in.freeze_body = true;
  in.controls.collective += 5.0;
  double min_omega = x[sx::omega];
  for (int i = 0; i < 3000; ++i) {  // 30 s
    step(model(), x, in, default_step_s);
    min_omega = std::min(min_omega, x[sx::omega]);
  }
  EXPECT_LT(min_omega, 0.995 * t.omega_radps);  // it does droop: rotor speed is a state
  EXPECT_GT(min_omega, 0.90 * t.omega_radps);
  EXPECT_NEAR(x[sx::omega], t.omega_radps, 0.002 * t.omega_radps);
  EXPECT_GT(x[sx::engine_torque], t.state[sx::engine_torque]);  // more torque for more collective
}

TEST(Trim, CoordinatedTurnBanksIntoTheTurnAndHeadingIsFree) {
  FlightCondition fc = level(80.0);
  const TrimResult straight = trimmer().solve(fc);
  ASSERT_TRUE(straight.converged);
  fc.turn_rate_radps = u::deg_to_rad(6.0);  // a rate-two turn to the right
  const TrimResult turn = trimmer().solve(fc, &straight);
  ASSERT_TRUE(turn.converged) << turn.residual;
  // Bank for a coordinated turn: tan(phi) = V psi_dot / g (the small sideways
  // forces of the rotors and fin shift it a little).
  const double bank = std::atan(fc.speed_mps * fc.turn_rate_radps / u::g0_mps2);
  EXPECT_NEAR(turn.roll_rad - straight.roll_rad, bank, u::deg_to_rad(2.0));
  EXPECT_GT(turn.total_power_W, straight.total_power_W);  // load factor costs power
  // Heading does not matter in still air.
  FlightCondition west = level(80.0);
  west.heading_rad = u::deg_to_rad(-90.0);
  const TrimResult tw = trimmer().solve(west, &straight);
  ASSERT_TRUE(tw.converged);
  EXPECT_NEAR(tw.controls.collective, straight.controls.collective, 0.1);
  EXPECT_NEAR(tw.pitch_rad, straight.pitch_rad, u::deg_to_rad(0.1));
  // Sliding to the right (wind from the right): the fin and the fuselage
  // weathercock the nose right, so more tail-rotor thrust (left pedal, lower
  // %), and the side force is held by lowering the right side (roll right).
  FlightCondition slip = level(80.0);
  slip.sideslip_rad = u::deg_to_rad(5.0);
  const TrimResult ts = trimmer().solve(slip, &straight);
  ASSERT_TRUE(ts.converged) << ts.residual;
  EXPECT_LT(ts.controls.pedal, straight.controls.pedal - 1.0);
  EXPECT_GT(ts.roll_rad, straight.roll_rad + u::deg_to_rad(0.5));
}

TEST(Linearize, StoredScheduleMatchesTheModel) {
  // data/uh60a/linear_models.json is generated by
  //   pilcfd-sim linearize --aircraft data/uh60a --schedule --out data/uh60a/linear_models.json
  // and read by the controller; it must describe this model (regenerate it
  // when the model changes).
  std::ifstream in(test::uh60a_dir() / "linear_models.json");
  ASSERT_TRUE(in.good());
  const auto doc = nlohmann::json::parse(in);
  const auto& models = doc.at("models");
  ASSERT_EQ(models.size(), 8u);
  for (std::size_t i = 0; i < models.size(); ++i) {
    EXPECT_DOUBLE_EQ(models[i].at("speed_kt").get<double>(), 20.0 * static_cast<double>(i));
  }
  for (std::size_t i : {std::size_t{0}, std::size_t{4}}) {
    const auto& m = models[i];
    const TrimResult t = trimmer().solve(level(m.at("speed_kt").get<double>()));
    ASSERT_TRUE(t.converged);
    const LinearModel lm = linearize(trimmer(), t);
    for (int c = 0; c < 9; ++c) {
      double scale = 0.0;
      for (int r = 0; r < 9; ++r) {
        scale = std::max(scale, std::abs(lm.a(r, c)));
      }
      for (int r = 0; r < 9; ++r) {
        EXPECT_NEAR(m.at("A")[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>(), lm.a(r, c),
                    0.02 * scale + 1e-6)
            << "A(" << r << "," << c << ") at " << m.at("speed_kt") << " kt";
      }
    }
    for (int c = 0; c < 4; ++c) {
      double scale = 0.0;
      for (int r = 0; r < 9; ++r) {
        scale = std::max(scale, std::abs(lm.b(r, c)));
      }
      for (int r = 0; r < 9; ++r) {
        EXPECT_NEAR(m.at("B")[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>(), lm.b(r, c),
                    0.02 * scale + 1e-9)
            << "B(" << r << "," << c << ") at " << m.at("speed_kt") << " kt";
      }
    }
  }
}
