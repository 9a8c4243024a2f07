// The one-way airwake: the database reader (exact trilinear-in-space,
// linear-in-time evaluation, the loop in time, zero outside the box, every
// refusal naming the file), its field at the aircraft's points, the
// scenario keys, and the physics check that a uniform airwake is exactly a
// wind (model level, bit for bit in the steps) and flies like one (closed
// loop, FlightRun).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "airwake_test.hpp"
#include "coupling/airwake_inflow.hpp"
#include "fdm/aircraft/integrator.hpp"
#include "fdm/core/frames.hpp"
#include "flight_run.hpp"
#include "pilcfd/common/config.hpp"
#include "pilcfd/common/units.hpp"
#include "scenario.hpp"
#include "test_support.hpp"

using namespace pilcfd;
using namespace pilcfd::coupling;
using coupling::test::DbSpec;
using coupling::test::write_db;
namespace frames = pilcfd::fdm::frames;
namespace fs = std::filesystem;

namespace {

fs::path tmp(const std::string& name) {
  return fs::path(::testing::TempDir()) / ("pilcfd_airwake_" + std::to_string(::getpid())) / name;
}

// A field linear in x, y, z and t (CFD frame), which trilinear-in-space,
// linear-in-time interpolation reproduces exactly.
Vec3 linear(double x, double y, double z, double t) {
  return {1.5 + 0.2 * x - 0.1 * y + 0.05 * z + 3.0 * t, -0.7 + 0.03 * x + 0.4 * y - 0.2 * z - 1.0 * t,
          0.25 - 0.06 * x + 0.01 * y + 0.3 * z + 2.0 * t};
}

DbSpec linear_spec() {
  DbSpec s;
  s.x = {-10.0, -4.0, 0.0, 3.0, 12.0};  // uneven spacing on purpose
  s.y = {-5.0, 1.0, 6.0};
  s.z = {0.0, 2.0, 5.0, 9.0};
  s.t = {0.0, 0.1, 0.2, 0.35, 0.5};
  s.field = linear;
  return s;
}

std::string refusal(const DbSpec& s, const std::string& name) {
  const fs::path f = write_db(tmp(name), s);
  try {
    AirwakeDatabase::open(f);
  } catch (const AirwakeError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AirwakeDatabase, LinearFieldIsReproducedToRoundOffAtArbitraryPointsAndTimes) {
  const AirwakeDatabase db = AirwakeDatabase::open(write_db(tmp("linear.h5"), linear_spec()));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-10, 12), uy(-5, 6), uz(0, 9), ut(0, 0.5);
  for (int k = 0; k < 500; ++k) {
    const Vec3 p(ux(rng), uy(rng), uz(rng));
    const double t = ut(rng);
    ASSERT_TRUE(db.inside(p));
    const Vec3 want = linear(p[0], p[1], p[2], t);
    EXPECT_LT((db.velocity_cfd_mps(p, t) - want).norm(), 1e-12) << p.transpose() << " t " << t;
  }
  // The lattice nodes and the box corners exactly.
  EXPECT_LT((db.velocity_cfd_mps(Vec3(12, 6, 9), 0.5) - linear(12, 6, 9, 0.5)).norm(), 1e-13);
  EXPECT_LT((db.velocity_cfd_mps(Vec3(-10, -5, 0), 0.0) - linear(-10, -5, 0, 0)).norm(), 1e-13);
}

TEST(AirwakeDatabase, OutsideTheBoxThereIsNoAirwake) {
  const auto db = std::make_shared<const AirwakeDatabase>(AirwakeDatabase::open(write_db(tmp("box.h5"), linear_spec())));
  const double e = 1e-9;
  for (const Vec3& p : {Vec3(-10 - e, 0, 1), Vec3(12 + e, 0, 1), Vec3(0, -5 - e, 1), Vec3(0, 6 + e, 1),
                        Vec3(0, 0, -e), Vec3(0, 0, 9 + e)}) {
    EXPECT_FALSE(db->inside(p)) << p.transpose();
  }
  EXPECT_TRUE(db->inside(Vec3(12, 6, 9)));
  // The field: the database's air minus the scenario's steady wind inside,
  // zero outside, in NED (CFD x = -North, z = Up), placed by the offset.
  AirwakePlacement place;
  place.wind_ned_mps = Vec3(-1.0, 0.5, 0.0);
  place.offset_ned_m = Vec3(100.0, -20.0, -3.0);  // the database origin 100 m north, 20 m west, 3 m up
  place.start_s = 0.1;
  const AirwakeInflow field(db, place, fdm::test::uh60a(), {0.5});
  const Vec3 p_cfd(2.0, 1.0, 4.0);
  const Vec3 p_ned = place.offset_ned_m + frames::ned_to_cfd() * p_cfd;
  const Vec3 want = frames::ned_to_cfd() * linear(2.0, 1.0, 4.0, 0.3) - place.wind_ned_mps;
  EXPECT_LT((field.perturbation_ned(p_ned, 0.2) - want).norm(), 1e-12);
  EXPECT_EQ(field.perturbation_ned(place.offset_ned_m + Vec3(0, 0, 1.0), 0.2), Vec3::Zero());  // below z = 0
  EXPECT_EQ(field.perturbation_ned(Vec3(0, 0, -4), 0.2), Vec3::Zero());  // 100 m south of the box
}

TEST(AirwakeDatabase, TheRecordLoopsWithABlendBackToTheFirstFrame) {
  const AirwakeDatabase db = AirwakeDatabase::open(write_db(tmp("loop.h5"), linear_spec()));
  // Five frames over 0.5 s: mean spacing 0.125 s, period 0.625 s.
  EXPECT_NEAR(db.period_s(), 0.625, 1e-15);
  const Vec3 p(1.0, 2.0, 3.0);
  for (double s : {0.0, 0.05, 0.17, 0.33, 0.49}) {
    for (int n : {-2, 1, 3}) {
      EXPECT_LT((db.velocity_cfd_mps(p, s + n * 0.625) - db.velocity_cfd_mps(p, s)).norm(), 1e-12) << s << " " << n;
    }
  }
  // Between the last frame and the first one again: linear from one to the other.
  const Vec3 last = linear(1, 2, 3, 0.5), first = linear(1, 2, 3, 0.0);
  EXPECT_LT((db.velocity_cfd_mps(p, 0.5 + 0.125 / 2) - 0.5 * (last + first)).norm(), 1e-12);
  EXPECT_LT((db.velocity_cfd_mps(p, 0.5 + 0.125 * 0.8) - (0.2 * last + 0.8 * first)).norm(), 1e-12);
  EXPECT_LT((db.velocity_cfd_mps(p, 0.625 - 1e-12) - first).norm(), 1e-9);
  // A single frame is a steady field.
  DbSpec one = linear_spec();
  one.t = {2.0};
  const AirwakeDatabase steady = AirwakeDatabase::open(write_db(tmp("one.h5"), one));
  EXPECT_EQ(steady.period_s(), 0.0);
  for (double t : {-5.0, 2.0, 17.3}) EXPECT_LT((steady.velocity_cfd_mps(p, t) - linear(1, 2, 3, 2.0)).norm(), 1e-12);
}

TEST(AirwakeDatabase, EveryRefusalNamesTheFileAndTheDefect) {
  struct Case {
    std::string name, expect;
    std::function<void(DbSpec&)> spoil;
  };
  const std::vector<Case> cases = {
      {"no_y.h5", "no dataset /y_m", [](DbSpec& s) { s.skip_dataset = "/y_m"; }},
      {"no_v.h5", "no dataset /velocity_mps", [](DbSpec& s) { s.skip_dataset = "/velocity_mps"; }},
      {"no_t.h5", "no dataset /time_s", [](DbSpec& s) { s.skip_dataset = "/time_s"; }},
      {"shape.h5", "/velocity_mps has shape [5, 4, 3, 6, 3]; expected [nt, nz, ny, nx, 3] = [5, 4, 3, 5, 3]",
       [](DbSpec& s) { s.extra_x = 1; }},
      {"x_order.h5", "/x_m is not strictly increasing at index 2", [](DbSpec& s) { s.x = {-10, -4, -4, 3, 12}; }},
      {"t_order.h5", "/time_s is not strictly increasing at index 3", [](DbSpec& s) { s.t = {0, 0.1, 0.2, 0.15, 0.5}; }},
      {"nan.h5", "/velocity_mps holds a non-finite value", [](DbSpec& s) { s.nan = true; }},
      {"one_x.h5", "/x_m has 1 values; at least 2 needed", [](DbSpec& s) { s.x = {0.0}; }},
      {"format.h5", "format \"other\"; expected \"pilcfd-airwake v1\"", [](DbSpec& s) { s.format = "other"; }},
  };
  for (const Case& c : cases) {
    DbSpec s = linear_spec();
    c.spoil(s);
    const std::string msg = refusal(s, c.name);
    EXPECT_NE(msg.find(tmp(c.name).string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
  }
  // Not there, and not HDF5.
  const fs::path none = tmp("missing.h5");
  try {
    AirwakeDatabase::open(none);
    ADD_FAILURE() << "a missing file was taken";
  } catch (const AirwakeError& e) {
    EXPECT_NE(std::string(e.what()).find(none.string() + ": airwake database: no such file"), std::string::npos) << e.what();
  }
  std::ofstream(tmp("text.h5")) << "not hdf5\n";
  try {
    AirwakeDatabase::open(tmp("text.h5"));
    ADD_FAILURE() << "a text file was taken";
  } catch (const AirwakeError& e) {
    EXPECT_NE(std::string(e.what()).find("text.h5: airwake database: not an HDF5 file"), std::string::npos) << e.what();
  }
}

TEST(AirwakeInflow, EverySegmentAndControlPointGetsTheFieldAtItsOwnPosition) {
  // A linear field in a large box around a level aircraft heading north;
  // body = NED axes.
  DbSpec s = linear_spec();
  s.x = {-40, 40};
  s.y = {-40, 40};
  s.z = {-40, 40};
  const auto db = std::make_shared<const AirwakeDatabase>(AirwakeDatabase::open(write_db(tmp("points.h5"), s)));
  const fdm::AircraftConfig& ac = fdm::test::uh60a();
  AirwakeInflow field(db, AirwakePlacement{}, ac, {0.3, 0.9});
  const Vec3 cg(1.0, -2.0, -10.0);
  field.set_step(cg, 0.25);
  fdm::ExternalFlow out;
  field.evaluate(0.0, Mat3::Identity(), out);
  auto expect_at = [&](const Vec3& body, const Vec3& got, const char* what) {
    const Vec3 p = frames::ned_to_cfd() * (cg + body);
    const Vec3 want = frames::ned_to_cfd() * linear(p[0], p[1], p[2], 0.25);
    EXPECT_LT((got - want).norm(), 1e-12) << what;
  };
  expect_at(ac.fuselage.reference_body_m, out.fuselage, "fuselage");
  expect_at(ac.empennage.stab_body_m, out.stabilator, "stabilator");
  expect_at(ac.empennage.fin_body_m, out.fin, "fin");
  expect_at(ac.tail_rotor.hub_body_m, out.tail_rotor_hub, "tail rotor hub");
  expect_at(ac.main_rotor.hub_body_m, out.main_rotor_hub, "main rotor hub");
  ASSERT_EQ(out.segments.size(), 8u);  // 4 blades x 2 segments
  // Blade 0 at azimuth 0 lies over the tail (aft along -x_shaft), blade 1 at
  // 90 deg over the right side, in the shaft plane through the hub.
  const Mat3 c_bs = frames::shaft_to_body(ac.main_rotor.shaft_tilt_rad);
  const double big_r = ac.main_rotor.radius_m;
  expect_at(ac.main_rotor.hub_body_m + c_bs * Vec3(-0.9 * big_r, 0, 0), out.segments[1], "blade 0 tip segment");
  expect_at(ac.main_rotor.hub_body_m + c_bs * Vec3(0, 0.3 * big_r, 0), out.segments[2], "blade 1 inner segment");
}

namespace {

// The trimmed hover of a scenario text (OGE, 200 ft, still air).
std::string hover_text(const std::string& extra) {
  return "name = \"airwake_hover\"\n[aircraft]\ndata_dir = \"" + fdm::test::uh60a_dir().string() +
         "\"\nweight_lb = 16000\n[environment]\naltitude_ft = 0\n[initial]\nheight_ft = 200\n[phases]\n"
         "free_flight_s = 3\n[controller]\nmode = \"position_hold\"\n" +
         extra;
}

fs::path write_text(const std::string& name, const std::string& text) {
  const fs::path p = tmp(name);
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

// +5 m/s up (CFD z) in a box around the hover at 200 ft; or far away.
fs::path uniform_up_db(const std::string& name, bool covers) {
  const Vec3 lo = covers ? Vec3(-50, -50, 20) : Vec3(500, 500, 20), hi = lo + Vec3(100, 100, 80);
  return write_db(tmp(name), coupling::test::uniform_db(Vec3(0, 0, 5.0), lo, hi));
}

}  // namespace

TEST(AirwakeInflow, AUniformFieldIsExactlyAWindAndOutsideTheBoxNothing) {
  const scenario::Scenario sc = scenario::load_scenario(write_text("none.toml", hover_text("")));
  const scenario::FlightRun run(sc);
  const fdm::Model& model = run.model();
  const fdm::StateVector x0 = run.state();
  fdm::ModelInputs in = run.inputs();
  in.freeze_body = false;
  auto fly = [&](fdm::ModelInputs i, AirwakeInflow* field) {
    fdm::StateVector x = x0;
    for (int k = 0; k < 100; ++k) {
      if (field != nullptr) {
        field->set_step(x.segment<3>(fdm::sx::position), 0.01 * k);
        i.flow_field = field;
        i.inflow_source = fdm::InflowSource::airwake;
      }
      fdm::step(model, x, i, 0.01);
    }
    return x;
  };
  fdm::ModelInputs windy = in;
  windy.wind_ned_mps += Vec3(0, 0, -5.0);  // NED down: -5 is up
  const fdm::StateVector x_wind = fly(windy, nullptr), x_calm = fly(in, nullptr);
  auto field_of = [&](const fs::path& f) {
    auto db = std::make_shared<const AirwakeDatabase>(AirwakeDatabase::open(f));
    return AirwakeInflow(db, AirwakePlacement{}, run.aircraft(), segment_radii(model.main_rotor()));
  };
  AirwakeInflow covering = field_of(uniform_up_db("up_here.h5", true));
  AirwakeInflow away = field_of(uniform_up_db("up_away.h5", false));
  ASSERT_TRUE(covering.covers(x0.segment<3>(fdm::sx::position), Mat3::Identity()));
  const fdm::StateVector x_here = fly(in, &covering), x_away = fly(in, &away);
  // The updraft did something (the aircraft climbs and the rotor unloads)...
  EXPECT_GT((x_wind - x_calm).segment<3>(fdm::sx::velocity).norm(), 0.5);
  // ...and the airwake did the same, to round-off, after 100 steps.
  for (int k = 0; k < x0.size(); ++k) {
    EXPECT_NEAR(x_here[k], x_wind[k], 1e-9 * (1.0 + std::abs(x_wind[k]))) << "state " << k;
    EXPECT_NEAR(x_away[k], x_calm[k], 1e-12 * (1.0 + std::abs(x_calm[k]))) << "state " << k;
  }
}

TEST(AirwakeInflow, AUniformUpdraftFliesLikeTheSameWindStep) {
  // Closed loop: the position hold flies 3 s in a +5 m/s updraft, once as
  // the airwake (one-way) and once as a wind step at t = 0 (none); the
  // controller's air data sees either (the airwake at the fuselage
  // reference point, as pilcfd-sim feeds it).
  const fs::path db = uniform_up_db("up_loop.h5", true);
  const scenario::Scenario one = scenario::load_scenario(write_text(
      "oneway.toml", hover_text("[coupling]\nmode = \"oneway\"\nairwake_file = \"" + db.filename().string() + "\"\n")));
  const scenario::Scenario gust = scenario::load_scenario(write_text(
      "gust.toml", hover_text("[[disturbances]]\nkind = \"wind_step\"\nstart_s = 0\ndown_fps = " +
                              std::to_string(-5.0 / 0.3048) + "\n")));
  const scenario::Scenario calm = scenario::load_scenario(write_text("calm.toml", hover_text("")));
  scenario::FlightRun a(one), b(gust), c(calm);
  const auto field =
      airwake_inflow_for(one.coupling.airwake, one.steady_wind_ned_mps, one.file, a.aircraft(), a.model().main_rotor());
  double max_dpos = 0.0, max_dz_gust = 0.0, max_dctl = 0.0;
  while (!a.done()) {
    const Vec3 cg = a.state().segment<3>(fdm::sx::position);
    field->set_step(cg, a.time_s());
    a.set_flow_field(field.get(), fdm::InflowSource::airwake);
    a.set_air_data_extra(field->air_data_ned(cg, frames::body_to_ned(fdm::attitude_quaternion(a.state())), a.time_s()));
    const scenario::StepRecord ra = a.step();
    const scenario::StepRecord rb = b.step();
    const scenario::StepRecord rc = c.step();
    EXPECT_EQ(ra.inflow_source, fdm::InflowSource::airwake);
    max_dpos = std::max(max_dpos, (ra.position_ned_m - rb.position_ned_m).norm());
    max_dz_gust = std::max(max_dz_gust, (rb.position_ned_m - rc.position_ned_m).norm());
    max_dctl = std::max(max_dctl, (ra.controls_pct - rb.controls_pct).cwiseAbs().maxCoeff());
  }
  // The updraft moves the aircraft by metres (6.3 m here: a 5 m/s step is
  // a hard test of the height hold); the two updrafts agree to round-off
  // accumulated over 300 steps (measured 2e-7 m, 1e-6 % of control).
  EXPECT_GT(max_dz_gust, 1.0);
  EXPECT_LT(max_dpos, 1e-5 * max_dz_gust) << "gust displacement " << max_dz_gust;
  EXPECT_LT(max_dctl, 1e-4);
}

TEST(AirwakeScenario, KeysAreReadCheckedAndAMissingFileIsNamed) {
  const fs::path db = write_db(tmp("keys.h5"), linear_spec());
  const scenario::Scenario s = scenario::load_scenario(write_text(
      "keys.toml", hover_text("[coupling]\nmode = \"oneway\"\nairwake_file = \"keys.h5\"\nairwake_start_s = 0.2\n"
                              "airwake_offset_ft = [100, -50, 10]\n")));
  EXPECT_EQ(s.coupling.mode, scenario::CouplingMode::oneway);
  EXPECT_EQ(s.coupling.airwake.file, db);
  EXPECT_DOUBLE_EQ(*s.coupling.airwake.start_s, 0.2);
  EXPECT_LT((s.coupling.airwake.offset_ned_m - Vec3(30.48, -15.24, -3.048)).norm(), 1e-12);
  auto error_of = [&](const std::string& extra) -> std::string {
    try {
      scenario::load_scenario(write_text("bad.toml", hover_text(extra)));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  std::string msg = error_of("[coupling]\nmode = \"oneway\"\nairwake_file = \"nothere.h5\"\n");
  EXPECT_NE(msg.find("coupling.airwake_file"), std::string::npos) << msg;
  EXPECT_NE(msg.find(tmp("nothere.h5").string()), std::string::npos) << msg;
  // With the case that makes it named: the command that makes it.
  write_text("case.toml", "# stands in for a CFD case\n");
  msg = error_of("[coupling]\nmode = \"oneway\"\nairwake_file = \"nothere.h5\"\nairwake_case = \"case.toml\"\n");
  EXPECT_NE(msg.find("pilcfd run"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pilcfd-cfd-solver --case " + tmp("case.toml").string()), std::string::npos) << msg;
  // ...which the launcher may load to make it.
  scenario::LoadOptions lenient;
  lenient.airwake_may_be_missing = true;
  const scenario::Scenario m = scenario::load_scenario(
      write_text("lenient.toml",
                 hover_text("[coupling]\nmode = \"oneway\"\nairwake_file = \"nothere.h5\"\nairwake_case = \"case.toml\"\n")),
      lenient);
  EXPECT_TRUE(m.coupling.airwake.missing);
  msg = error_of("[coupling]\nmode = \"oneway\"\n");
  EXPECT_NE(msg.find("coupling.airwake_file"), std::string::npos) << msg;
  msg = error_of("[coupling]\nmode = \"none\"\nairwake_file = \"keys.h5\"\n");
  EXPECT_NE(msg.find("only used with mode = \"oneway\""), std::string::npos) << msg;
  msg = error_of("[coupling]\nmode = \"oneway\"\nairwake_file = \"keys.h5\"\nairwake_start_s = -1\n");
  EXPECT_NE(msg.find("coupling.airwake_start_s"), std::string::npos) << msg;
  msg = error_of("[coupling]\nmode = \"oneway\"\nairwake_file = \"keys.h5\"\nairwake_time = 1\n");
  EXPECT_NE(msg.find("coupling.airwake_time"), std::string::npos) << msg;
  // A start time outside the record is refused when the database is opened.
  const scenario::Scenario late = scenario::load_scenario(write_text(
      "late.toml", hover_text("[coupling]\nmode = \"oneway\"\nairwake_file = \"keys.h5\"\nairwake_start_s = 0.6\n")));
  try {
    airwake_placement_for(late.coupling.airwake, late.steady_wind_ned_mps, late.file, AirwakeDatabase::open(db));
    ADD_FAILURE() << "a start past the record was taken";
  } catch (const AirwakeError& e) {
    msg = e.what();
    EXPECT_NE(msg.find("late.toml: coupling.airwake_start_s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.000000 .. 0.500000 s"), std::string::npos) << msg;
  }
}

TEST(AirwakeScenario, TheShippedShipScenariosLoadAndNameTheCaseThatMakesTheirDatabase) {
  const fs::path dir = fs::path(PILCFD_SOURCE_DIR) / "scenarios";
  const scenario::Scenario none = scenario::load_scenario(dir / "ship_hover_airwake_none.toml");
  EXPECT_EQ(none.coupling.mode, scenario::CouplingMode::none);
  scenario::LoadOptions lenient;
  lenient.airwake_may_be_missing = true;
  for (const char* f : {"ship_hover_airwake_oneway.toml", "ship_hover_airwake_oneway_smoke.toml"}) {
    const scenario::Scenario s = scenario::load_scenario(dir / f, lenient);
    EXPECT_EQ(s.coupling.mode, scenario::CouplingMode::oneway) << f;
    EXPECT_TRUE(fs::is_regular_file(s.coupling.airwake.make_case)) << f;
    EXPECT_EQ(s.coupling.airwake.file.parent_path().filename(), "airwake") << f;
    // The same wind and hover as the none variant: 25 kt from the North,
    // CG 38 ft above the sea (15 ft above the 23 ft deck), at rest over it.
    EXPECT_LT((s.steady_wind_ned_mps - none.steady_wind_ned_mps).norm(), 1e-12) << f;
    EXPECT_NEAR(s.steady_wind_ned_mps[0], -25 * 0.514444, 1e-3) << f;
    EXPECT_NEAR(s.initial_height_m, 38 * 0.3048, 1e-12) << f;
    EXPECT_NEAR(s.initial_speed_mps, 25 * 0.514444, 1e-3) << f;
  }
}
