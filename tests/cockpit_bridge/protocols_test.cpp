// Unit: the image-generator packets, byte for byte.
//
// The expected bytes are written out here from the protocols' field tables
// (FlightGear's net_fdm.hxx / net_ctrls.hxx, X-Plane's VEHX layout): values
// chosen to have short IEEE-754 forms, placed big- or little-endian at each
// field's offset by hand. Nothing here calls the encoder to make them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "inceptor/fg_native_ctrls.hpp"
#include "ig/fg_native_fdm.hpp"
#include "ig/fg_rotor.hpp"
#include "ig/xplane_vehx.hpp"
#include "pilcfd/common/units.hpp"
#include "wire_bytes.hpp"

using namespace pilcfd::cockpit;
namespace u = pilcfd::units;

using pilcfd::cockpit::test::put;

namespace {

std::string hex_diff(const std::vector<std::uint8_t>& want, const std::uint8_t* got, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    if (want[i] != got[i]) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "  byte %zu: want %02x got %02x\n", i, want[i], got[i]);
      out += buf;
    }
  }
  return out;
}

// A frame whose every field has a short binary form.
IgFrame known_frame() {
  IgFrame f;
  f.longitude_rad = -2.0;
  f.latitude_rad = 0.5;
  f.altitude_msl_m = 100.0;
  f.height_agl_m = 32.0;
  f.roll_rad = 0.25;
  f.pitch_rad = -0.125;
  f.heading_rad = 1.5;
  f.alpha_rad = 0.0625;
  f.beta_rad = -0.5;
  f.roll_rate_radps = 1.0;
  f.pitch_rate_radps = 2.0;
  f.heading_rate_radps = -4.0;
  f.airspeed_mps = u::kt_to_mps(64.0);
  f.climb_rate_mps = u::ft_to_m(8.0);
  f.velocity_ned_mps = {u::ft_to_m(16.0), u::ft_to_m(-2.0), u::ft_to_m(0.5)};
  f.velocity_body_mps = {u::ft_to_m(32.0), u::ft_to_m(1.0), u::ft_to_m(-1.0)};
  f.specific_force_body_mps2 = {u::ft_to_m(0.25), u::ft_to_m(-0.5), u::ft_to_m(-32.0)};
  f.slip_deg = 3.0;
  f.lateral = -0.25;
  f.longitudinal = 0.5;
  f.pedal = 0.75;
  f.collective = 0.5;
  f.rotor_speed_radps = 27.0;
  f.rotor_azimuth_rad = 0.5;
  return f;
}

}  // namespace

TEST(FlightGearNativeFdm, KnownFrameGivesTheBytesOfTheFieldTable) {
  std::vector<std::uint8_t> want(408, 0);
  put(want, 0, {0x00, 0x00, 0x00, 0x18});                           // version 24
  put(want, 8, {0xC0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});   // longitude -2.0 rad
  put(want, 16, {0x3F, 0xE0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});  // latitude 0.5 rad
  put(want, 24, {0x40, 0x59, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});  // altitude 100.0 m
  put(want, 32, {0x42, 0x00, 0x00, 0x00});                          // agl 32.0 m
  put(want, 36, {0x3E, 0x80, 0x00, 0x00});                          // phi 0.25
  put(want, 40, {0xBE, 0x00, 0x00, 0x00});                          // theta -0.125
  put(want, 44, {0x3F, 0xC0, 0x00, 0x00});                          // psi 1.5
  put(want, 48, {0x3D, 0x80, 0x00, 0x00});                          // alpha 0.0625
  put(want, 52, {0xBF, 0x00, 0x00, 0x00});                          // beta -0.5
  put(want, 56, {0x3F, 0x80, 0x00, 0x00});                          // phidot 1.0
  put(want, 60, {0x40, 0x00, 0x00, 0x00});                          // thetadot 2.0
  put(want, 64, {0xC0, 0x80, 0x00, 0x00});                          // psidot -4.0
  put(want, 68, {0x42, 0x80, 0x00, 0x00});                          // vcas 64 kt
  put(want, 72, {0x41, 0x00, 0x00, 0x00});                          // climb 8 ft/s
  put(want, 76, {0x41, 0x80, 0x00, 0x00});                          // v_north 16 ft/s
  put(want, 80, {0xC0, 0x00, 0x00, 0x00});                          // v_east -2 ft/s
  put(want, 84, {0x3F, 0x00, 0x00, 0x00});                          // v_down 0.5 ft/s
  put(want, 88, {0x42, 0x00, 0x00, 0x00});                          // u 32 ft/s
  put(want, 92, {0x3F, 0x80, 0x00, 0x00});                          // v 1 ft/s
  put(want, 96, {0xBF, 0x80, 0x00, 0x00});                          // w -1 ft/s
  put(want, 100, {0x3E, 0x80, 0x00, 0x00});                         // A_X_pilot 0.25 ft/s^2
  put(want, 104, {0xBF, 0x00, 0x00, 0x00});                         // A_Y_pilot -0.5
  put(want, 108, {0xC2, 0x00, 0x00, 0x00});                         // A_Z_pilot -32
  put(want, 116, {0x40, 0x40, 0x00, 0x00});                         // slip 3 deg
  // 120 num_engines, 284 num_tanks, 304 num_wheels: 0; 356 cur_time, 360 warp: 0
  put(want, 364, {0x46, 0x9C, 0x40, 0x00});  // visibility 20000 m
  put(want, 368, {0x3F, 0x00, 0x00, 0x00});  // elevator 0.5
  put(want, 384, {0xBE, 0x80, 0x00, 0x00});  // left aileron -0.25
  put(want, 388, {0x3E, 0x80, 0x00, 0x00});  // right aileron 0.25
  put(want, 392, {0x3F, 0x40, 0x00, 0x00});  // rudder 0.75

  auto got = fg_fdm::encode(known_frame());
  ASSERT_EQ(got.size(), 408u);
  EXPECT_EQ(hex_diff(want, got.data(), got.size()), "");
}

TEST(FlightGearNativeFdm, DecoderReadsBackAndRefusesBadPackets) {
  auto p = fg_fdm::encode(known_frame());
  auto d = fg_fdm::decode(p);
  ASSERT_TRUE(d.value) << d.error;
  EXPECT_DOUBLE_EQ(d.value->latitude_rad, 0.5);
  EXPECT_DOUBLE_EQ(d.value->longitude_rad, -2.0);
  EXPECT_FLOAT_EQ(d.value->psi_rad, 1.5f);
  EXPECT_FLOAT_EQ(d.value->v_north_fps, 16.0f);

  std::vector<std::uint8_t> truncated(p.begin(), p.end() - 1);
  EXPECT_FALSE(fg_fdm::decode(truncated).value);
  std::vector<std::uint8_t> oversized(p.begin(), p.end());
  oversized.push_back(0);
  EXPECT_FALSE(fg_fdm::decode(oversized).value);
  auto bad_version = p;
  bad_version[3] = 25;
  EXPECT_NE(fg_fdm::decode(bad_version).error.find("version 25"), std::string::npos);
  auto too_many_wheels = p;
  too_many_wheels[307] = 4;  // num_wheels = 4 would overrun FlightGear's gear arrays
  EXPECT_NE(fg_fdm::decode(too_many_wheels).error.find("exceed 4/4/3"), std::string::npos);
  auto nan_lat = p;
  const std::uint8_t quiet_nan[8] = {0x7F, 0xF8, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 8; ++i) nan_lat[16 + i] = quiet_nan[i];
  EXPECT_FALSE(fg_fdm::decode(nan_lat).value);
}

TEST(XPlaneVehx, KnownFrameGivesTheBytesOfTheFieldTable) {
  IgFrame f = known_frame();
  f.altitude_msl_m = 123.25;
  f.heading_rad = u::deg_to_rad(90.0);
  f.pitch_rad = u::deg_to_rad(-5.0);
  f.roll_rad = u::deg_to_rad(10.0);
  std::vector<std::uint8_t> want(45, 0);
  put(want, 0, {'V', 'E', 'H', 'X', 0x00});
  put(want, 5, {0x00, 0x00, 0x00, 0x00});                           // aircraft 0
  put(want, 9, {0xF8, 0xC1, 0x63, 0x1A, 0xDC, 0xA5, 0x3C, 0x40});   // latitude 0.5 rad = 28.64788975654116 deg
  put(want, 17, {0xF8, 0xC1, 0x63, 0x1A, 0xDC, 0xA5, 0x5C, 0xC0});  // longitude -2 rad = -114.59155902616465 deg
  put(want, 25, {0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x5E, 0x40});  // elevation 123.25 m
  put(want, 33, {0x00, 0x00, 0xB4, 0x42});                          // heading 90 deg
  put(want, 37, {0x00, 0x00, 0xA0, 0xC0});                          // pitch -5 deg
  put(want, 41, {0x00, 0x00, 0x20, 0x41});                          // roll 10 deg
  auto got = vehx::encode(f);
  ASSERT_EQ(got.size(), 45u);
  EXPECT_EQ(hex_diff(want, got.data(), got.size()), "");

  auto d = vehx::decode(got);
  ASSERT_TRUE(d.value) << d.error;
  EXPECT_DOUBLE_EQ(d.value->elevation_m, 123.25);
  EXPECT_FLOAT_EQ(d.value->roll_deg, 10.0f);
  std::vector<std::uint8_t> wrong_tag(got.begin(), got.end());
  wrong_tag[3] = 'Y';
  EXPECT_FALSE(vehx::decode(wrong_tag).value);
  EXPECT_FALSE(vehx::decode(std::vector<std::uint8_t>(got.begin(), got.begin() + 44)).value);
}

TEST(FlightGearRotor, LineCarriesRpmAndFourBladeAzimuths) {
  // 27 rad/s = 257.831 rpm; blade 1 at 0.5 rad = 28.648 deg, the others 90 deg apart.
  EXPECT_EQ(fg_rotor::encode(known_frame()), "257.831,28.648,118.648,208.648,298.648\n");
  IgFrame f = known_frame();
  f.rotor_azimuth_rad = u::deg_to_rad(300.0);
  auto line = fg_rotor::encode(f);
  auto d = fg_rotor::decode(std::span(reinterpret_cast<const std::uint8_t*>(line.data()), line.size()));
  ASSERT_TRUE(d.value) << d.error;
  EXPECT_NEAR(d.value->blade_deg[0], 300.0, 1e-3);
  EXPECT_NEAR(d.value->blade_deg[1], 30.0, 1e-3);  // wrapped into [0, 360)
  for (const char* bad : {"1,2,3,4\n", "1,2,3,4,5", "1,2,3,4,5,6\n", "a,2,3,4,5\n", "1,2,3,4,nan\n"}) {
    std::string s(bad);
    EXPECT_FALSE(fg_rotor::decode(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size())).value) << s;
  }
}

// FlightGear's struct, mirrored member for member from net_ctrls.hxx
// (FG_NET_CTRLS_VERSION 27), so the compiler computes the offsets the
// decoder's table states: the padding is where the compiler puts it.
namespace {
struct MirrorFGNetCtrls {
  uint32_t version;
  double aileron, elevator, rudder, aileron_trim, elevator_trim, rudder_trim, flaps, spoilers, speedbrake;
  uint32_t flaps_power, flap_motor_ok;
  uint32_t num_engines;
  uint32_t master_bat[4], master_alt[4], magnetos[4], starter_power[4];
  double throttle[4], mixture[4], condition[4];
  uint32_t fuel_pump_power[4];
  double prop_advance[4];
  uint32_t feed_tank_to[4], reverse[4];
  uint32_t engine_ok[4], mag_left_ok[4], mag_right_ok[4], spark_plugs_ok[4], oil_press_status[4], fuel_pump_ok[4];
  uint32_t num_tanks;
  uint32_t fuel_selector[8];
  uint32_t xfer_pump[5];
  uint32_t cross_feed;
  double brake_left, brake_right, copilot_brake_left, copilot_brake_right, brake_parking;
  uint32_t gear_handle;
  uint32_t master_avionics;
  double comm_1, comm_2, nav_1, nav_2;
  double wind_speed_kt, wind_dir_deg, turbulence_norm;
  double temp_c, press_inhg;
  double hground, magvar;
  uint32_t icing, speedup, freeze;
  uint32_t reserved[25];
};
}  // namespace

TEST(FlightGearNativeCtrls, OffsetTableMatchesTheStructLayout) {
  namespace o = fg_ctrls::off;
  EXPECT_EQ(sizeof(MirrorFGNetCtrls), fg_ctrls::k_size);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, aileron), o::aileron);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, elevator), o::elevator);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, rudder), o::rudder);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, num_engines), o::num_engines);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, starter_power), o::starter_power);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, throttle), o::throttle);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, prop_advance), o::prop_advance);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, reverse), o::reverse);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, fuel_pump_ok), o::fuel_pump_ok);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, num_tanks), o::num_tanks);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, cross_feed), o::cross_feed);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, brake_left), o::brake_left);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, master_avionics), o::master_avionics);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, comm_1), o::comm_1);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, magvar), o::magvar);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, freeze), o::freeze);
  EXPECT_EQ(offsetof(MirrorFGNetCtrls, reserved), o::reserved);
}

TEST(FlightGearNativeCtrls, HandWrittenPacketDecodes) {
  std::vector<std::uint8_t> p = pilcfd::cockpit::test::fg_ctrls_packet(true);
  auto d = fg_ctrls::decode(p);
  ASSERT_TRUE(d.value) << d.error;
  EXPECT_EQ(d.value->aileron, 0.5);
  EXPECT_EQ(d.value->elevator, -0.25);
  EXPECT_EQ(d.value->rudder, 0.125);
  EXPECT_EQ(d.value->throttle, 0.75);
  EXPECT_EQ(d.value->num_engines, 1u);
  EXPECT_EQ(d.value->freeze, fg_ctrls::k_freeze_master);

  auto v26 = p;
  v26[3] = 26;
  EXPECT_NE(fg_ctrls::decode(v26).error.find("version 26"), std::string::npos);
  EXPECT_FALSE(fg_ctrls::decode(std::vector<std::uint8_t>(p.begin(), p.begin() + 743)).value);
  auto big = p;
  big.resize(745);
  EXPECT_FALSE(fg_ctrls::decode(big).value);
  auto out_of_range = p;
  put(out_of_range, 8, {0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});  // aileron 2.0
  EXPECT_FALSE(fg_ctrls::decode(out_of_range).value);
  auto engines = p;
  put(engines, 88, {0x00, 0x00, 0x00, 0x05});
  EXPECT_FALSE(fg_ctrls::decode(engines).value);
}

TEST(FlightGearRotor, ProtocolXmlChunksAreTheEncodersFields) {
  std::ifstream in(PILCFD_ROTOR_PROTOCOL_XML);
  ASSERT_TRUE(in) << PILCFD_ROTOR_PROTOCOL_XML;
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  // The <node> of every <chunk>, in order (the file is ours and simple: no
  // comments inside <input>, one node per chunk).
  std::vector<std::string> nodes;
  for (std::size_t pos = xml.find("<input>"); (pos = xml.find("<node>", pos)) != std::string::npos;) {
    pos += 6;
    nodes.push_back(xml.substr(pos, xml.find("</node>", pos) - pos));
  }
  ASSERT_EQ(nodes.size(), fg_rotor::k_properties.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) EXPECT_EQ(nodes[i], fg_rotor::k_properties[i]) << i;
  EXPECT_NE(xml.find("<var_separator>,</var_separator>"), std::string::npos);
  EXPECT_NE(xml.find("<line_separator>newline</line_separator>"), std::string::npos);
}
