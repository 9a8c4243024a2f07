// pilcfd-cockpit calibrate: the terminal side of cockpit::Calibrator. It
// samples the device every 20 ms (net::PeriodicLoop, sleeping between
// samples), reads stdin without blocking only in the steps where Enter means
// something, prints each step's prompt and result, and writes the mapping
// file at the end (to a temporary name, then renamed: never half-written).
#include "calibrate.hpp"

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "inceptor/calibration.hpp"
#include "pilcfd/common/config.hpp"
#include "pilcfd/common/files.hpp"
#include "pilcfd/net/clock.hpp"
#include "sdl_inceptor.hpp"

namespace pilcfd::cockpit_app {

using namespace std::chrono_literals;

namespace {

// Lines typed on stdin, read without blocking. At the end of stdin (a
// script's input file) there are simply no more lines: the steps that only
// accept Enter optionally go on without it.
class StdinLines {
 public:
  // A complete line if one is waiting.
  std::optional<std::string> poll_line() {
    for (;;) {
      auto nl = m_buffer.find('\n');
      if (nl != std::string::npos) {
        std::string line = m_buffer.substr(0, nl);
        m_buffer.erase(0, nl + 1);
        return line;
      }
      if (m_eof) {
        if (m_buffer.empty()) return std::nullopt;
        std::string line = std::move(m_buffer);
        m_buffer.clear();
        return line;
      }
      pollfd p{STDIN_FILENO, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0) return std::nullopt;
      char buf[256];
      ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
      if (n <= 0) {
        m_eof = true;
      } else {
        m_buffer.append(buf, static_cast<std::size_t>(n));
      }
    }
  }
  // Blocks (sleeping in poll) for one line; throws at the end of stdin.
  std::string wait_line() {
    for (;;) {
      if (auto l = poll_line()) return *l;
      if (m_eof) throw std::runtime_error("stdin ended while a choice was asked for");
      pollfd p{STDIN_FILENO, POLLIN, 0};
      ::poll(&p, 1, -1);
    }
  }

 private:
  std::string m_buffer;
  bool m_eof = false;
};

void say(const std::string& s) { std::cout << s << std::endl; }

}  // namespace

int run_calibrate(const CalibrateOptions& opt) {
  std::filesystem::path out(opt.out);
  if (std::filesystem::exists(out) && !opt.force) {
    throw config::ConfigError(opt.out + ": exists; give --force to overwrite it");
  }
  if (out.has_parent_path() && !std::filesystem::is_directory(out.parent_path())) {
    throw config::ConfigError(opt.out + ": the folder " + out.parent_path().string() + " does not exist");
  }
  std::optional<cockpit::CalibrationScript> script;
  if (!opt.virtual_script.empty()) script = cockpit::CalibrationScript::load(opt.virtual_script);

  SdlJoysticks sdl;
  std::unique_ptr<VirtualStick> stick;
  if (script) {
    stick = std::make_unique<VirtualStick>("pilcfd calibration script", script->axes(), 16);
    stick->attach();
    stick->set(script->at("rest", 0.0).axes, 0);
  }
  sdl.update();
  auto devices = sdl.devices();
  if (devices.empty()) {
    throw std::runtime_error("no joystick is connected (SDL sees none); plug the inceptor in and run again");
  }
  say("pilcfd-cockpit calibrate: devices:");
  for (const auto& d : devices) {
    say("  [" + std::to_string(d.index) + "] \"" + d.name + "\"  guid " + d.guid + "  " + std::to_string(d.axes) +
        " axes, " + std::to_string(d.buttons) + " buttons" + (d.is_virtual ? "  (virtual)" : ""));
  }
  StdinLines in;
  int choice = opt.device;
  if (choice < 0) {
    if (devices.size() == 1) {
      choice = 0;
    } else {
      std::cout << "Device to calibrate [0]: " << std::flush;
      std::string line = in.wait_line();
      if (!line.empty() && (line.size() > 3 || line.find_first_not_of("0123456789") != std::string::npos)) {
        throw std::invalid_argument("device choice \"" + line + "\": allowed 0.." +
                                    std::to_string(devices.size() - 1));
      }
      choice = line.empty() ? 0 : std::stoi(line);
    }
  }
  if (choice < 0 || choice >= static_cast<int>(devices.size())) {
    throw std::invalid_argument("--device " + std::to_string(choice) + ": allowed 0.." +
                                std::to_string(devices.size() - 1));
  }
  const DeviceInfo dev = devices[static_cast<std::size_t>(choice)];
  RawJoystick joystick(dev);
  cockpit::Calibrator cal(dev.axes, dev.buttons);
  say("Calibrating \"" + dev.name + "\". Each axis step ends by itself once the control has been through its "
      "travel and back.");

  net::SteadyClock clock;
  net::PeriodicLoop loop(clock, 20ms);
  std::string prompted;
  auto step_start = clock.now();
  long step_samples = 0;  // loop passes in this step: a virtual script's time base
  while (!cal.done()) {
    if (cal.step().name != prompted) {
      prompted = cal.step().name;
      step_start = clock.now();
      step_samples = 0;
      std::cout << "\n";
      say(cal.prompt());
    }
    loop.wait_next();
    double t_s = std::chrono::duration<double>(clock.now() - step_start).count();
    if (t_s > opt.step_timeout_s) {
      throw std::runtime_error("step \"" + cal.step().name + "\": nothing happened for " +
                               std::to_string(static_cast<int>(opt.step_timeout_s)) + " s; calibration abandoned, "
                               "no file written");
    }
    if (script) {
      // The script advances one 20 ms period per pass, not on the wall
      // clock, so a process descheduled on a busy machine still sees every
      // row of the motion (a person would simply move the stick again).
      auto s = script->at(cal.step().name, 0.020 * static_cast<double>(step_samples++));
      stick->set(s.axes, s.buttons);
    }
    for (const auto& ev : sdl.update()) {
      if (!ev.added && ev.instance == joystick.instance()) {
        throw std::runtime_error("\"" + dev.name + "\" was removed during calibration; no file written");
      }
    }
    if (cal.accepts_enter() && in.poll_line()) {
      cal.enter();
      if (cal.step().name != prompted || cal.done()) say("  " + cal.last_result());
      continue;
    }
    if (cal.feed(joystick.axes(), joystick.buttons())) say("  " + cal.last_result());
  }

  std::string text = cockpit::write_mapping(cal.mapping(dev.name, dev.is_virtual ? "" : dev.guid));
  cockpit::parse_mapping(text, opt.out);  // what we write must read back
  pilcfd::files::write_text_atomically(out, text);
  std::cout << "\n";
  say("Wrote " + opt.out + " (dead band " + std::to_string(cockpit::Calibrator::k_default_dead_band) +
      " on the centred controls, no expo: edit the file to taste).");
  return 0;
}

}  // namespace pilcfd::cockpit_app
