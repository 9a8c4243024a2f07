// Unit: the mapping file (reading, refusals naming file and key, writing
// back) and the axis shaping (calibration, inversion, dead band, expo).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "inceptor/mapping.hpp"
#include "inceptor/shaping.hpp"
#include "pilcfd/common/config.hpp"

using namespace pilcfd::cockpit;

namespace {

const char* k_full = R"(
[device]
name = "Test Stick"
guid = "030000004f04000009b4000000000000"

[axes.lateral]
axis = 0
dead_band = 0.1
expo = 0.5
raw_min = -30000
raw_centre = 1000
raw_max = 31000

[axes.longitudinal]
axis = 1
invert = true

[axes.collective]
axis = 2
invert = true
raw_min = -32000
raw_max = 32000

[axes.pedal]
axis = 3
dead_band = 0.05

[buttons]
freeze = 0
reset = 3

[image_generator]
delay_ms = 25
[[image_generator.outputs]]
kind = "flightgear"
destination = "127.0.0.1:5500"
[[image_generator.outputs]]
kind = "xplane"
destination = "10.0.0.2:49000"
rate_hz = 30
)";

// The error message for `text`, or "" if it parses.
std::string refusal(const std::string& text) {
  try {
    parse_mapping(text, "stick.toml");
  } catch (const pilcfd::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

// k_full with one line replaced (or removed, when `to` is empty).
std::string edited(const std::string& from, const std::string& to) {
  std::string s = k_full;
  auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  s.replace(pos, from.size(), to);
  return s;
}

}  // namespace

TEST(Mapping, FullFileReadsEveryKey) {
  Mapping m = parse_mapping(k_full, "stick.toml");
  EXPECT_EQ(m.device_name, "Test Stick");
  EXPECT_EQ(m.device_guid, "030000004f04000009b4000000000000");
  EXPECT_EQ(m.api, DeviceApi::joystick);
  EXPECT_EQ(m.axis(Control::lateral).index, 0);
  EXPECT_EQ(m.axis(Control::lateral).raw_centre, 1000);
  EXPECT_DOUBLE_EQ(m.axis(Control::lateral).expo, 0.5);
  EXPECT_TRUE(m.axis(Control::longitudinal).invert);
  EXPECT_EQ(m.axis(Control::longitudinal).raw_centre, 0);  // default: middle of the default range (-32768 + 32767) / 2
  EXPECT_EQ(m.axis(Control::collective).raw_max, 32000);
  EXPECT_DOUBLE_EQ(m.axis(Control::pedal).dead_band, 0.05);
  ASSERT_TRUE(m.buttons[static_cast<int>(ModeButton::freeze)]);
  EXPECT_EQ(m.buttons[static_cast<int>(ModeButton::reset)]->index, 3);
  EXPECT_FALSE(m.buttons[static_cast<int>(ModeButton::fly)]);
  ASSERT_TRUE(m.ig_delay_ms);
  EXPECT_DOUBLE_EQ(*m.ig_delay_ms, 25.0);
  ASSERT_EQ(m.outputs.size(), 2u);
  EXPECT_EQ(m.outputs[0].kind, IgKind::flightgear);
  EXPECT_DOUBLE_EQ(m.outputs[0].rate_hz, 60.0);
  EXPECT_EQ(m.outputs[1].kind, IgKind::xplane);
  EXPECT_DOUBLE_EQ(m.outputs[1].rate_hz, 30.0);
  EXPECT_EQ(m.outputs[1].key, "image_generator.outputs[1].destination");
}

TEST(Mapping, RefusalsNameTheFileAndTheKey) {
  struct Case {
    std::string text;
    std::string key;
  };
  const Case cases[] = {
      {edited("dead_band = 0.1", "dedband = 0.1"), "axes.lateral.dedband"},
      {edited("axis = 3", "axis = 300"), "axes.pedal.axis"},
      {edited("axis = 3", "axis = \"leftx\""), "axes.pedal.axis"},  // a joystick axis is an index
      {edited("axis = 3", "axis = 1"), "axes.pedal.axis"},          // two controls on one axis
      {edited("raw_centre = 1000", "raw_centre = 31000"), "axes.lateral.raw_centre"},
      {edited("invert = true\nraw_min = -32000", "invert = true\ndead_band = 0.1\nraw_min = -32000"),
       "axes.collective.dead_band"},
      {edited("expo = 0.5", "expo = 1.5"), "axes.lateral.expo"},
      {edited("name = \"Test Stick\"\nguid = \"030000004f04000009b4000000000000\"", ""), "device.name"},
      {edited("guid = \"030000004f04000009b4000000000000\"", "guid = \"not-a-guid\""), "device.guid"},
      {edited("[axes.pedal]\naxis = 3\ndead_band = 0.05\n", ""), "axes.pedal"},
      {edited("kind = \"xplane\"", "kind = \"prepar3d\""), "image_generator.outputs[1].kind"},
      {edited("reset = 3", "reset = 3\nhover = 4"), "buttons.hover"},
      {edited("[device]", "[device]\napi = \"gamepad\""), "device.api"},
  };
  for (const auto& c : cases) {
    std::string why = refusal(c.text);
    EXPECT_NE(why.find("stick.toml"), std::string::npos) << why;
    EXPECT_NE(why.find(c.key), std::string::npos) << "expected key " << c.key << " in: " << why;
  }
  // Game-controller names are checked against SDL's list.
  std::string gc = edited("[device]", "[device]\napi = \"gamecontroller\"");
  for (const char* a : {"axis = 0", "axis = 1", "axis = 2", "axis = 3"}) {
    gc.replace(gc.find(a), std::string(a).size(), std::string("axis = \"") + "x" + a[7] + "\"");
  }
  std::string why = refusal(gc);
  EXPECT_NE(why.find("axes.lateral.axis"), std::string::npos) << why;
  EXPECT_NE(why.find("\"leftx\""), std::string::npos) << "lists the allowed names: " << why;
  // A missing file is named.
  try {
    load_mapping("/nonexistent/stick.toml");
    ADD_FAILURE() << "a missing file must be refused";
  } catch (const pilcfd::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/stick.toml"), std::string::npos);
  }
}

TEST(Mapping, OneButtonForTwoModesIsRefused) {
  // A press would request only one of them (issue 17): refused, naming both keys.
  std::string why = refusal(edited("reset = 3", "reset = 0"));
  EXPECT_NE(why.find("stick.toml"), std::string::npos) << why;
  EXPECT_NE(why.find("buttons.reset"), std::string::npos) << why;
  EXPECT_NE(why.find("buttons.freeze"), std::string::npos) << why;
  // The same for a game controller's named buttons.
  std::string gc = edited("[device]", "[device]\napi = \"gamecontroller\"");
  for (const char* a : {"axis = 0", "axis = 1", "axis = 2", "axis = 3"}) {
    const char* names[] = {"leftx", "lefty", "rightx", "righty"};
    gc.replace(gc.find(a), std::string(a).size(), std::string("axis = \"") + names[a[7] - '0'] + "\"");
  }
  gc.replace(gc.find("freeze = 0"), 10, "freeze = \"a\"");
  gc.replace(gc.find("reset = 3"), 9, "reset = \"b\"");
  EXPECT_EQ(refusal(gc), "");
  gc.replace(gc.find("reset = \"b\""), 11, "trim = \"a\"");
  why = refusal(gc);
  EXPECT_NE(why.find("buttons.trim"), std::string::npos) << why;
  EXPECT_NE(why.find("buttons.freeze"), std::string::npos) << why;
}

TEST(Mapping, WrittenFileReadsBackTheSame) {
  Mapping m = parse_mapping(k_full, "stick.toml");
  m.device_name = "Quote \"and\" back\\slash";
  m.axis(Control::pedal).dead_band = 0.03;  // not exactly representable: must survive the text
  std::string text = write_mapping(m);
  Mapping r = parse_mapping(text, "written.toml");
  EXPECT_EQ(r.device_name, m.device_name);
  EXPECT_EQ(r.device_guid, m.device_guid);
  for (Control c : k_controls) {
    const auto& a = m.axis(c);
    const auto& b = r.axis(c);
    EXPECT_EQ(a.index, b.index) << control_name(c);
    EXPECT_EQ(a.invert, b.invert) << control_name(c);
    EXPECT_EQ(a.dead_band, b.dead_band) << control_name(c);
    EXPECT_EQ(a.expo, b.expo) << control_name(c);
    EXPECT_EQ(a.raw_min, b.raw_min) << control_name(c);
    EXPECT_EQ(a.raw_centre, b.raw_centre) << control_name(c);
    EXPECT_EQ(a.raw_max, b.raw_max) << control_name(c);
  }
  for (ModeButton b : k_mode_buttons) {
    int i = static_cast<int>(b);
    ASSERT_EQ(m.buttons[i].has_value(), r.buttons[i].has_value());
    if (m.buttons[i]) {
      EXPECT_EQ(m.buttons[i]->index, r.buttons[i]->index);
    }
  }
  ASSERT_EQ(r.outputs.size(), 2u);
  EXPECT_EQ(r.outputs[1].destination, "10.0.0.2:49000");
  EXPECT_EQ(r.outputs[1].rate_hz, 30.0);
  EXPECT_EQ(*r.ig_delay_ms, 25.0);
}

TEST(Shaping, CalibrationMapsAnOffCentreRangeToMinusOneZeroOne) {
  AxisBinding b;
  b.raw_min = -30000;
  b.raw_centre = 1000;
  b.raw_max = 31000;
  EXPECT_DOUBLE_EQ(stick_position(b, Control::lateral, 1000), 0.0);
  EXPECT_DOUBLE_EQ(stick_position(b, Control::lateral, 16000), 0.5);    // 15000 / 30000
  EXPECT_DOUBLE_EQ(stick_position(b, Control::lateral, -14500), -0.5);  // -15500 / 31000
  EXPECT_DOUBLE_EQ(stick_position(b, Control::lateral, 32767), 1.0);    // beyond the stop clamps
  EXPECT_DOUBLE_EQ(stick_position(b, Control::lateral, -32768), -1.0);
  b.invert = true;
  EXPECT_DOUBLE_EQ(stick_position(b, Control::lateral, 16000), -0.5);
}

TEST(Shaping, DeadBandAndExpoFollowTheirFormulas) {
  AxisBinding b;
  b.dead_band = 0.1;
  b.expo = 0.5;
  EXPECT_EQ(shape(b, Control::pedal, 0.05), 0.0);
  EXPECT_EQ(shape(b, Control::pedal, -0.1), 0.0);
  // |x| = 0.55: past the band y = 0.45 / 0.9 = 0.5; expo z = 0.5 * 0.5 + 0.5 * 0.125 = 0.3125.
  EXPECT_NEAR(shape(b, Control::pedal, 0.55), 0.3125, 1e-15);
  EXPECT_NEAR(shape(b, Control::pedal, -0.55), -0.3125, 1e-15);
  EXPECT_NEAR(shape(b, Control::pedal, 1.0), 1.0, 1e-15);  // full authority at the stop
  // Continuous at the band's edge.
  EXPECT_NEAR(shape(b, Control::pedal, 0.1 + 1e-9), 0.0, 1e-8);
  // The collective is never shaped.
  EXPECT_EQ(shape(b, Control::collective, 0.05), 0.05);
}

TEST(Shaping, CollectiveRangeAndInversion) {
  AxisBinding b;
  b.raw_min = -32000;
  b.raw_max = 32000;
  EXPECT_DOUBLE_EQ(stick_position(b, Control::collective, -32000), 0.0);
  EXPECT_DOUBLE_EQ(stick_position(b, Control::collective, 16000), 0.75);
  b.invert = true;
  EXPECT_DOUBLE_EQ(stick_position(b, Control::collective, 16000), 0.25);
}

TEST(Shaping, RawFromPositionInvertsTheCalibration) {
  AxisBinding b;
  b.raw_min = -30000;
  b.raw_centre = 1000;
  b.raw_max = 31000;
  for (bool invert : {false, true}) {
    b.invert = invert;
    for (Control c : k_controls) {
      for (double p = is_centred(c) ? -1.0 : 0.0; p <= 1.0 + 1e-12; p += 0.05) {
        int raw = raw_from_position(b, c, p);
        // One raw unit is 1/30000 of half travel (1/60000 of the collective's).
        EXPECT_NEAR(stick_position(b, c, raw), p, 1.0 / 30000.0) << control_name(c) << " " << p;
      }
    }
  }
}

TEST(Mapping, ShippedExamplesRead) {
  Mapping v = load_mapping(PILCFD_DATA_DIR "/cockpit/virtual_inceptor.toml");
  EXPECT_EQ(v.device_name, "pilcfd virtual inceptor");
  EXPECT_EQ(v.axis(Control::pedal).index, 3);
  Mapping e = load_mapping(PILCFD_DATA_DIR "/cockpit/example_stick.toml");
  EXPECT_TRUE(e.axis(Control::collective).invert);
  EXPECT_EQ(e.outputs.size(), 2u);
}
