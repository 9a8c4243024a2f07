#include "inceptor/mapping.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <sstream>

#include "pilcfd/common/config.hpp"

namespace pilcfd::cockpit {

namespace {

constexpr std::array<const char*, 4> k_control_names{"lateral", "longitudinal", "collective", "pedal"};
constexpr std::array<const char*, 4> k_button_names{"freeze", "fly", "trim", "reset"};

// Highest joystick axis / button index SDL reports (its APIs take an int;
// devices with more than a few dozen do not exist).
constexpr std::int64_t k_max_index = 255;

AxisBinding read_axis(const config::Table& t, Control c, DeviceApi api) {
  AxisBinding b;
  if (api == DeviceApi::joystick) {
    b.index = static_cast<int>(t.integer("axis", 0, k_max_index));
  } else {
    b.name = t.choice("axis", controller_axis_names());
  }
  b.invert = t.boolean_or("invert", false);
  b.raw_min = static_cast<int>(t.integer_or("raw_min", k_raw_min, k_raw_min, k_raw_max));
  b.raw_max = static_cast<int>(t.integer_or("raw_max", k_raw_max, k_raw_min, k_raw_max));
  if (is_centred(c)) {
    b.dead_band = t.number_or("dead_band", 0.0, 0.0, 0.5);
    b.expo = t.number_or("expo", 0.0, 0.0, 1.0);
    b.raw_centre = static_cast<int>(t.integer_or("raw_centre", (b.raw_min + b.raw_max) / 2, k_raw_min, k_raw_max));
    if (!(b.raw_min < b.raw_centre && b.raw_centre < b.raw_max)) {
      throw t.error("raw_centre", "the calibration needs raw_min < raw_centre < raw_max, found " +
                                      std::to_string(b.raw_min) + " / " + std::to_string(b.raw_centre) + " / " +
                                      std::to_string(b.raw_max));
    }
  } else {
    // A collective has no centre: these keys would silently do nothing.
    for (const char* k : {"dead_band", "expo", "raw_centre"}) {
      if (t.has(k)) {
        throw t.error(k, "not allowed for the collective (it is not a centred control); allowed keys: axis, "
                         "invert, raw_min, raw_max");
      }
    }
    b.raw_centre = (b.raw_min + b.raw_max) / 2;
    if (!(b.raw_min < b.raw_max)) {
      throw t.error("raw_max", "the calibration needs raw_min < raw_max, found " + std::to_string(b.raw_min) +
                                   " / " + std::to_string(b.raw_max));
    }
  }
  return b;
}

ButtonBinding read_button(const config::Table& t, const char* key, DeviceApi api) {
  ButtonBinding b;
  if (api == DeviceApi::joystick) {
    b.index = static_cast<int>(t.integer(key, 0, k_max_index));
  } else {
    b.name = t.choice(key, controller_button_names());
  }
  return b;
}

// The shortest text that reads back to the same double, always with a
// decimal point or exponent (a TOML float, not an integer).
std::string toml_number(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, ec == std::errc() ? end : buf);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_string(const std::string& v) {
  std::string s = "\"";
  for (char ch : v) {
    if (ch == '"' || ch == '\\') {
      s += '\\';
      s += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(ch));
      s += esc;
    } else {
      s += ch;
    }
  }
  return s + "\"";
}

IgKind ig_kind_from(const std::string& s) {
  if (s == "flightgear") return IgKind::flightgear;
  if (s == "flightgear-rotor") return IgKind::flightgear_rotor;
  return IgKind::xplane;
}

}  // namespace

const char* control_name(Control c) { return k_control_names[static_cast<int>(c)]; }
const char* mode_button_name(ModeButton b) { return k_button_names[static_cast<int>(b)]; }

const char* ig_kind_name(IgKind k) {
  switch (k) {
    case IgKind::flightgear: return "flightgear";
    case IgKind::flightgear_rotor: return "flightgear-rotor";
    case IgKind::xplane: return "xplane";
  }
  return "?";
}

const std::vector<std::string>& controller_axis_names() {
  static const std::vector<std::string> names{"leftx", "lefty", "rightx", "righty", "lefttrigger", "righttrigger"};
  return names;
}

const std::vector<std::string>& controller_button_names() {
  static const std::vector<std::string> names{
      "a",         "b",          "x",          "y",           "back",        "guide",      "start",
      "leftstick", "rightstick", "leftshoulder", "rightshoulder", "dpup", "dpdown", "dpleft",
      "dpright",   "misc1",      "paddle1",    "paddle2",     "paddle3",     "paddle4",    "touchpad"};
  return names;
}

std::string axis_key(Control c) { return std::string("axes.") + control_name(c) + ".axis"; }
std::string button_key(ModeButton b) { return std::string("buttons.") + mode_button_name(b); }

namespace {

Mapping from_table(const config::Table& root) {
  Mapping m;
  m.origin = root.origin();

  config::Table dev = root.table("device");
  m.device_name = dev.string_or("name", "");
  m.device_guid = dev.string_or("guid", "");
  if (m.device_name.empty() && m.device_guid.empty()) {
    throw dev.error("name", "the device needs a name or a guid (or both)");
  }
  if (!m.device_guid.empty() &&
      (m.device_guid.size() != 32 ||
       !std::all_of(m.device_guid.begin(), m.device_guid.end(), [](char ch) { return std::isxdigit(ch) != 0; }))) {
    throw dev.error("guid", "\"" + m.device_guid + "\" is not an SDL GUID (32 hexadecimal digits)");
  }
  m.api = dev.choice_or("api", "joystick", {"joystick", "gamecontroller"}) == "joystick" ? DeviceApi::joystick
                                                                                         : DeviceApi::game_controller;

  config::Table axes = root.table("axes");
  for (Control c : k_controls) {
    m.axis(c) = read_axis(axes.table(control_name(c)), c, m.api);
  }
  // One physical axis driving two controls is a mapping mistake.
  for (std::size_t i = 0; i < m.axes.size(); ++i) {
    for (std::size_t j = i + 1; j < m.axes.size(); ++j) {
      if (m.axes[i].index == m.axes[j].index && m.axes[i].name == m.axes[j].name) {
        throw axes.error(std::string(control_name(k_controls[j])) + ".axis",
                         "the same axis as " + axis_key(k_controls[i]) + "; each control needs its own axis");
      }
    }
  }

  if (auto buttons = root.table_opt("buttons")) {
    for (ModeButton b : k_mode_buttons) {
      if (buttons->has(mode_button_name(b))) {
        m.buttons[static_cast<int>(b)] = read_button(*buttons, mode_button_name(b), m.api);
      }
    }
    // One button requesting two modes is a mapping mistake: a press would
    // send only the first.
    for (std::size_t i = 0; i < m.buttons.size(); ++i) {
      for (std::size_t j = i + 1; j < m.buttons.size(); ++j) {
        const auto& a = m.buttons[i];
        const auto& b = m.buttons[j];
        if (a && b && a->index == b->index && a->name == b->name) {
          throw buttons->error(mode_button_name(k_mode_buttons[j]),
                               "the same button as " + button_key(k_mode_buttons[i]) +
                                   "; each mode needs its own button");
        }
      }
    }
  }

  if (auto ig = root.table_opt("image_generator")) {
    if (ig->has("delay_ms")) {
      m.ig_delay_ms = ig->number("delay_ms", 0.0, 500.0);
    }
    if (ig->has("outputs")) {
      for (const auto& o : ig->tables("outputs")) {
        IgOutputSpec spec;
        spec.kind = ig_kind_from(o.choice("kind", {"flightgear", "flightgear-rotor", "xplane"}));
        spec.destination = o.string("destination");
        spec.rate_hz = o.number_or("rate_hz", 60.0, 1.0, 500.0);
        spec.key = o.key_path("destination");
        m.outputs.push_back(spec);
      }
    }
  }
  root.finish();
  return m;
}

}  // namespace

Mapping parse_mapping(std::string_view text, const std::string& origin) {
  return from_table(config::Table::parse(text, origin));
}

Mapping load_mapping(const std::filesystem::path& file) { return from_table(config::Table::load(file)); }

std::string write_mapping(const Mapping& m) {
  std::ostringstream o;
  o << "# pilcfd-cockpit mapping: which device is the inceptor and how its axes drive\n"
       "# the controls (docs/cockpit.md). Raw values are SDL axis units, -32768..32767.\n\n";
  o << "[device]\n";
  if (!m.device_name.empty()) o << "name = " << toml_string(m.device_name) << "\n";
  if (!m.device_guid.empty()) o << "guid = " << toml_string(m.device_guid) << "\n";
  o << "api = \"" << (m.api == DeviceApi::joystick ? "joystick" : "gamecontroller") << "\"\n";
  for (Control c : k_controls) {
    const AxisBinding& b = m.axis(c);
    o << "\n[axes." << control_name(c) << "]\n";
    if (m.api == DeviceApi::joystick) {
      o << "axis = " << b.index << "\n";
    } else {
      o << "axis = \"" << b.name << "\"\n";
    }
    o << "invert = " << (b.invert ? "true" : "false") << "\n";
    if (is_centred(c)) {
      o << "dead_band = " << toml_number(b.dead_band) << "\n";
      o << "expo = " << toml_number(b.expo) << "\n";
    }
    o << "raw_min = " << b.raw_min << "\n";
    if (is_centred(c)) o << "raw_centre = " << b.raw_centre << "\n";
    o << "raw_max = " << b.raw_max << "\n";
  }
  bool any_button = std::any_of(m.buttons.begin(), m.buttons.end(), [](const auto& b) { return b.has_value(); });
  if (any_button) {
    o << "\n[buttons]\n";
    for (ModeButton b : k_mode_buttons) {
      const auto& bb = m.buttons[static_cast<int>(b)];
      if (!bb) continue;
      o << mode_button_name(b) << " = ";
      if (m.api == DeviceApi::joystick) {
        o << bb->index << "\n";
      } else {
        o << "\"" << bb->name << "\"\n";
      }
    }
  }
  if (m.ig_delay_ms || !m.outputs.empty()) {
    o << "\n[image_generator]\n";
    if (m.ig_delay_ms) o << "delay_ms = " << toml_number(*m.ig_delay_ms) << "\n";
    for (const auto& out : m.outputs) {
      o << "\n[[image_generator.outputs]]\nkind = \"" << ig_kind_name(out.kind) << "\"\ndestination = "
        << toml_string(out.destination) << "\nrate_hz = " << toml_number(out.rate_hz) << "\n";
    }
  }
  return o.str();
}

}  // namespace pilcfd::cockpit
