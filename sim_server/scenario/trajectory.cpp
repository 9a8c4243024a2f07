#include "trajectory.hpp"

#include <algorithm>
#include <stdexcept>

namespace pilcfd::scenario {

Trajectory::Trajectory(std::vector<Waypoint> points, double heading_rad)
    : m_points(std::move(points)), m_heading_rad(heading_rad) {
  if (m_points.empty()) {
    throw std::invalid_argument("Trajectory: no points");
  }
}

control::TrajectoryPoint Trajectory::at(double t_s) const {
  control::TrajectoryPoint p;
  p.heading_rad = m_heading_rad;
  const Waypoint& first = m_points.front();
  const Waypoint& last = m_points.back();
  if (t_s <= first.t_s || m_points.size() == 1) {
    p.position_ned_m = first.position_ned_m;
    p.velocity_ned_mps = t_s <= first.t_s ? Eigen::Vector3d::Zero() : first.velocity_ned_mps;
    return p;
  }
  if (t_s >= last.t_s) {
    p.position_ned_m = last.position_ned_m + last.velocity_ned_mps * (t_s - last.t_s);
    p.velocity_ned_mps = last.velocity_ned_mps;
    return p;
  }
  auto hi = std::upper_bound(m_points.begin(), m_points.end(), t_s,
                             [](double t, const Waypoint& w) { return t < w.t_s; });
  const Waypoint& b = *hi;
  const Waypoint& a = *(hi - 1);
  double h = b.t_s - a.t_s;
  double s = (t_s - a.t_s) / h;
  // Hermite basis on s in [0, 1] and its derivatives (d/dt = d/ds / h).
  double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1, d01 = -6 * s * s + 6 * s, d11 = 3 * s * s - 2 * s;
  double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -12 * s + 6, e11 = 6 * s - 2;
  const Eigen::Vector3d& p0 = a.position_ned_m;
  const Eigen::Vector3d& p1 = b.position_ned_m;
  Eigen::Vector3d m0 = a.velocity_ned_mps * h;
  Eigen::Vector3d m1 = b.velocity_ned_mps * h;
  p.position_ned_m = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
  p.velocity_ned_mps = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / h;
  p.acceleration_ned_mps2 = (e00 * p0 + e10 * m0 + e01 * p1 + e11 * m1) / (h * h);
  return p;
}

}  // namespace pilcfd::scenario
