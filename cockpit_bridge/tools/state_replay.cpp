// pilcfd-state-replay: publishes AircraftState at 100 Hz, paced to the wall
// clock, from a CSV of poses against time, so the image-generator side of
// pilcfd-cockpit can be driven without the flight model (the FlightGear
// check, a recorded flight shown again).
//
//   time_s,latitude_deg,longitude_deg,altitude_msl_m,roll_deg,pitch_deg,heading_deg,rotor_speed_radps
//   0,37.62,-122.37,60,0,0,280,27
//   4,37.62,-122.37,60,0,0,280,27
//   4,37.63,-122.36,120,15,-5,10,27
//
// Linear between rows (two rows at one time make a step: a held pose);
// attitude from the 3-2-1 Euler angles; velocities and rates zero. With
// --step-on-stdin the times are ignored: each row is held until a line
// arrives on stdin (a check that reads an image generator back at its own
// pace moves on when it has seen the pose), and the end of stdin ends it.
#include <CLI/CLI.hpp>

#include <poll.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "inceptor/csv.hpp"
#include "pilcfd/common/cli.hpp"
#include "pilcfd/common/config.hpp"
#include "pilcfd/common/units.hpp"
#include "pilcfd/net/entities.hpp"

using namespace pilcfd;
using namespace std::chrono_literals;
namespace u = pilcfd::units;

namespace {

struct Pose {
  double time_s;
  std::array<double, 7> v;  // lat, lon, alt, roll, pitch, heading, rotor speed
};

const std::vector<std::string> k_columns{"time_s",   "latitude_deg", "longitude_deg", "altitude_msl_m",
                                         "roll_deg", "pitch_deg",    "heading_deg",   "rotor_speed_radps"};

std::vector<Pose> load(const std::string& file) {
  auto t = cockpit::CsvTable::load(file);
  if (t.columns() != k_columns) {
    throw config::ConfigError(t.header_where() +
                              ": the header must be time_s,latitude_deg,longitude_deg,altitude_msl_m,roll_deg,"
                              "pitch_deg,heading_deg,rotor_speed_radps");
  }
  const double lo[] = {-90, -180, -1000, -180, -90, -360, 0}, hi[] = {90, 180, 20000, 180, 90, 720, 100};
  std::vector<Pose> poses;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    Pose p{t.number(r, 0, 0, 1e6), {}};
    for (std::size_t i = 0; i < p.v.size(); ++i) p.v[i] = t.number(r, i + 1, lo[i], hi[i]);
    if (!poses.empty() && p.time_s < poses.back().time_s) {
      throw config::ConfigError(t.where(r) + ": time_s goes back");
    }
    poses.push_back(p);
  }
  if (poses.empty()) throw config::ConfigError(file + ": no rows");
  return poses;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pilcfd-state-replay: AircraftState at 100 Hz from a CSV of poses"};
  std::string file;
  double hold_s = 0.0;
  bool step_on_stdin = false;
  app.add_option("poses", file, "CSV of poses against time")->required()->check(CLI::ExistingFile);
  app.add_option("--hold-s", hold_s, "keep publishing the last pose this long after the file ends")
      ->check(cli::finite_range(0.0, 86400.0));
  app.add_flag("--step-on-stdin", step_on_stdin, "hold each row until a line arrives on stdin (times ignored)");
  if (int rc = 0; !cli::parse(app, argc, argv, rc)) return rc;
  try {
    auto poses = load(file);
    net::SteadyClock clock;
    net::Participant p("pilcfd-state-replay");
    net::Topic<msg::AircraftState> topic(p);
    net::Writer<msg::AircraftState> writer(p, topic, clock);
    writer.wait_for_readers(1, 10s);
    // The check scripts time their readings from this line.
    std::cout << "pilcfd-state-replay: publishing" << std::endl;
    net::PeriodicLoop loop(clock, 10ms);
    const double end_s = poses.back().time_s + hold_s;
    std::size_t row = 0;
    for (std::int64_t k = 0;; ++k) {
      loop.wait_next();
      double t = k * 0.01;
      Pose q;
      if (step_on_stdin) {
        pollfd pfd{STDIN_FILENO, POLLIN, 0};
        if (::poll(&pfd, 1, 0) > 0) {
          char buf[256];
          ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
          if (n <= 0) break;  // end of stdin: done
          for (ssize_t i = 0; i < n; ++i) row += buf[i] == '\n' ? 1 : 0;
          if (row >= poses.size()) break;
          std::cout << "pilcfd-state-replay: row " << row << std::endl;
        }
        q = poses[row];
      } else {
        if (t > end_s) break;
        q = cockpit::row_at(poses, t, [](const Pose& a, const Pose& b, double f) {
          Pose out = a;
          for (std::size_t i = 0; i < out.v.size(); ++i) out.v[i] = a.v[i] + f * (b.v[i] - a.v[i]);
          return out;
        });
      }
      msg::AircraftState s{};
      s.aircraft_id = 1;
      s.latitude_deg = q.v[0];
      s.longitude_deg = q.v[1];
      s.altitude_msl_m = q.v[2];
      s.height_agl_m = q.v[2];
      Eigen::Quaterniond qa = Eigen::AngleAxisd(u::deg_to_rad(q.v[5]), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(u::deg_to_rad(q.v[4]), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(u::deg_to_rad(q.v[3]), Eigen::Vector3d::UnitX());
      s.quaternion_body_to_ned[0] = qa.w();
      s.quaternion_body_to_ned[1] = qa.x();
      s.quaternion_body_to_ned[2] = qa.y();
      s.quaternion_body_to_ned[3] = qa.z();
      s.euler_rad[0] = u::deg_to_rad(q.v[3]);
      s.euler_rad[1] = u::deg_to_rad(q.v[4]);
      s.euler_rad[2] = u::deg_to_rad(q.v[5]);
      for (auto& c : s.controls_pct) c = 50.0f;
      s.rotor_speed_radps = q.v[6];
      s.phase = pilcfd_msg_PHASE_FREE_FLIGHT;
      writer.write(s, net::Nanoseconds{k * 10'000'000});
    }
    std::cerr << "pilcfd-state-replay: " << writer.written() << " states from " << file << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pilcfd-state-replay: " << e.what() << "\n";
    return 2;
  }
}
