#pragma once
// A time-parameterised reference path through timed waypoints: on each
// interval a cubic Hermite in position with the waypoints' velocities, so
// position and velocity are continuous and the acceleration is its exact
// derivative (piecewise linear). Before the first point the path holds it;
// after the last it continues at the last point's velocity.

#include <vector>

#include "control/outer_loops.hpp"
#include "scenario.hpp"

namespace pilcfd::scenario {

class Trajectory {
 public:
  explicit Trajectory(std::vector<Waypoint> points, double heading_rad);
  control::TrajectoryPoint at(double t_s) const;

 private:
  std::vector<Waypoint> m_points;
  double m_heading_rad;
};

}  // namespace pilcfd::scenario
