#include "run/diagnostics.hpp"

#include <cmath>

#include "sources/deposit.hpp"
#include "sources/disk.hpp"
#include "sources/sampler.hpp"

namespace pilcfd::cfd {

namespace {

// Length of the disk's normal as given (the mean inflow is along it).
double length(const std::array<double, 3>& n) { return std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]); }

}  // namespace

RunDiagnostics::RunDiagnostics(const CaseConfig& cfg) : m_cfg(cfg) {
  if (m_cfg.source_kind == SourceKind::disk) {
    m_disk_points = disk_plane_points(m_cfg.disk);
    // Wake probes: mean over the contracted wake (r < 0.7 R) at depths
    // z/R below the disk along -normal.
    const double R = m_cfg.disk.radius_m;
    const auto& n = m_cfg.disk.normal;
    const double ln = length(n);
    for (double depth : {0.5, 1.0, 1.5, 2.0}) {
      const std::array<double, 3> c{m_cfg.disk.centre_m[0] - depth * R * n[0] / ln, m_cfg.disk.centre_m[1] - depth * R * n[1] / ln,
                                    m_cfg.disk.centre_m[2] - depth * R * n[2] / ln};
      bool inside = true;
      for (std::size_t d = 0; d < 3; ++d)
        if (c[d] <= m_cfg.faces[d].front() || c[d] >= m_cfg.faces[d].back()) inside = false;
      if (!inside) continue;
      UniformDisk probe = m_cfg.disk;
      probe.centre_m = c;
      probe.radius_m = 0.7 * R;
      for (const auto& p : disk_plane_points(probe)) m_probe_points.push_back(p);
      m_probe_depths_over_r.push_back(depth);
    }
  }
  for (const ProbeLine& l : m_cfg.output.probe_lines)
    for (int q = 0; q < l.points; ++q) {
      const double t = l.points > 1 ? static_cast<double>(q) / (l.points - 1) : 0.0;
      m_line_points.push_back({l.start_m[0] + t * (l.end_m[0] - l.start_m[0]), l.start_m[1] + t * (l.end_m[1] - l.start_m[1]),
                               l.start_m[2] + t * (l.end_m[2] - l.start_m[2])});
    }
  m_probe_v.resize(m_probe_depths_over_r.size());
  m_line_sum.assign(m_line_points.size(), {0.0, 0.0, 0.0});
}

void RunDiagnostics::observe_cfl(double cfl, const std::array<double, 3>& at_m, double time_s) {
  if (cfl > m_cfl_seen) {
    m_cfl_seen = cfl;
    m_cfl_seen_at = at_m;
    m_cfl_seen_t = time_s;
  }
}

void RunDiagnostics::sample(const FlowSolver& S, PhaseTimer* timer) {
  const auto& n = m_cfg.disk.normal;
  const double ln = length(n);
  {
    ScopedPhase phase(timer, Phase::sampling);
    if (!m_disk_points.empty()) {
      const auto v = sample_velocity(S, m_disk_points);
      double m = 0.0;
      for (const auto& p : v) m -= (p[0] * n[0] + p[1] * n[1] + p[2] * n[2]) / ln;
      m_disk_v.push_back(m / static_cast<double>(v.size()));
    }
    if (!m_probe_points.empty()) {
      const auto v = sample_velocity(S, m_probe_points);
      const std::size_t per = m_probe_points.size() / m_probe_depths_over_r.size();
      for (std::size_t d = 0; d < m_probe_depths_over_r.size(); ++d) {
        double m = 0.0;
        for (std::size_t p = d * per; p < (d + 1) * per; ++p) m -= (v[p][0] * n[0] + v[p][1] * n[1] + v[p][2] * n[2]) / ln;
        m_probe_v[d].push_back(m / static_cast<double>(per));
      }
    }
  }
  if (!m_line_points.empty() && S.time_s() >= m_cfg.average_from_s - 1e-9) {
    ScopedPhase phase(timer, Phase::sampling);
    const auto v = sample_velocity(S, m_line_points);
    for (std::size_t p = 0; p < v.size(); ++p)
      for (std::size_t c = 0; c < 3; ++c) m_line_sum[p][c] += v[p][c];
    ++m_line_count;
  }
}

void RunDiagnostics::report(nlohmann::json& j, const FlowSolver& S, long long steps) const {
  const double dt = m_cfg.dt_s;
  j["cfl_max_seen"] = m_cfl_seen;
  j["cfl_max_seen_at_m"] = m_cfl_seen_at;
  j["cfl_max_seen_t_s"] = m_cfl_seen_t;
  j["max_divergence_per_s"] = S.max_divergence_per_s();
  j["average_from_s"] = m_cfg.average_from_s;
  if (!m_line_points.empty()) {
    nlohmann::json lines = nlohmann::json::array();
    std::size_t p = 0;
    for (const ProbeLine& l : m_cfg.output.probe_lines) {
      nlohmann::json x = nlohmann::json::array(), u = nlohmann::json::array();
      for (int q = 0; q < l.points; ++q, ++p) {
        x.push_back(m_line_points[p]);
        std::array<double, 3> m{};
        for (std::size_t c = 0; c < 3; ++c) m[c] = m_line_count ? m_line_sum[p][c] / static_cast<double>(m_line_count) : std::nan("");
        u.push_back(m);
      }
      lines.push_back({{"points_m", x}, {"mean_velocity_mps", u}, {"samples", m_line_count}});
    }
    j["probe_lines"] = lines;
  }
  if (m_cfg.source_kind == SourceKind::disk) {
    const double vh = momentum_vh_mps(m_cfg);
    // Time average from average_from_s (the sample of step q is at (q+1) dt
    // after this run's start).
    const double t_start = S.time_s() - dt * static_cast<double>(steps);
    auto avg = [&](const std::vector<double>& v) {
      double s = 0.0;
      int c = 0;
      for (std::size_t q = 0; q < v.size(); ++q)
        if (t_start + dt * static_cast<double>(q + 1) >= m_cfg.average_from_s - 1e-9) { s += v[q]; ++c; }
      return c ? s / c : std::nan("");
    };
    const double vd = avg(m_disk_v);
    j["disk_mean_velocity_mps"] = vd;
    j["momentum_vh_mps"] = vh;
    j["disk_velocity_over_vh"] = vd / vh;
    j["induced_power_W"] = m_cfg.disk.thrust_N * vd;
    nlohmann::json wake = nlohmann::json::array();
    for (std::size_t d = 0; d < m_probe_depths_over_r.size(); ++d)
      wake.push_back({{"depth_over_R", m_probe_depths_over_r[d]}, {"mean_velocity_mps", avg(m_probe_v[d])},
                      {"over_vh", avg(m_probe_v[d]) / vh}});
    j["wake"] = wake;
    // The disk inflow after every step of this run (time at the step's end).
    nlohmann::json t = nlohmann::json::array();
    for (std::size_t q = 0; q < m_disk_v.size(); ++q) t.push_back(t_start + dt * static_cast<double>(q + 1));
    j["disk_history"] = {{"t_s", t}, {"disk_mean_velocity_mps", m_disk_v}};
    j["applied_force_N"] = applied_force_N(S);
    // Planes of the Gaussian spreading inside the domain (the others cut).
    j["disk_planes_kept"] = disk_planes_kept(m_cfg.disk);
    j["disk_planes"] = m_cfg.disk.n_planes;
  }
}

}  // namespace pilcfd::cfd
