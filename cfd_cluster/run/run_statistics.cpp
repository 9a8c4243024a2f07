#include "run/run_statistics.hpp"

#include <algorithm>

#include "pilcfd/common/percentile.hpp"
#include "pilcfd/common/process.hpp"

namespace pilcfd::cfd {

void RunStatistics::begin_step(WallPhaseTimer& timer) {
  if (m_steps_run != m_warmup_steps) return;
  timer.reset();
  m_timed_wall = 0.0;
}

void RunStatistics::record_substep(const StepReport& r) {
  m_cycles += r.poisson_cycles;
  m_worst_residual = std::max(m_worst_residual, r.poisson_residual);
  ++m_substeps;
}

void RunStatistics::end_step(double wall_s, double slowest_wall_s) {
  if (m_steps_run >= m_warmup_steps) {
    m_wall.push_back(slowest_wall_s);
    m_timed_wall += wall_s;
  }
  ++m_steps_run;
}

void RunStatistics::report(nlohmann::json& j, const CaseConfig& cfg, MpiComm& comm, const WallPhaseTimer& timer,
                           std::size_t source_faces) const {
  const double dt = cfg.dt_s;
  const long long steps = m_steps_run;
  j["steps"] = steps;
  j["timed_steps"] = m_wall.size();
  double mean = 0.0;
  for (double w : m_wall) mean += w;
  mean = m_wall.empty() ? 0.0 : mean / static_cast<double>(m_wall.size());
  j["wall_s_per_step_p50"] = stats::percentile(m_wall, 0.5);
  j["wall_s_per_step_p95"] = stats::percentile(m_wall, 0.95);
  j["wall_s_per_step_mean"] = mean;
  j["cell_updates_per_s"] = mean > 0 ? static_cast<double>(cfg.cells()) / mean : 0.0;
  j["real_time_factor"] = mean > 0 ? dt / mean : 0.0;
  // Shares of the timed wall time (rank 0's phases; halo as measured by
  // MpiComm inside the phases).
  const double tw = comm.max(m_timed_wall);
  auto share = [&](double s) { return tw > 0 ? comm.max(s) / tw : 0.0; };
  j["phase_share"] = {{"convection", share(timer.seconds(Phase::convection))},
                      {"poisson", share(timer.seconds(Phase::poisson))},
                      {"halo", share(timer.halo_seconds())},
                      {"sources", share(timer.seconds(Phase::sources))},
                      {"sampling", share(timer.seconds(Phase::sampling))},
                      {"output", share(timer.seconds(Phase::output))}};
  const double rss_mb = process::peak_rss_mb();
  j["peak_rss_mb"] = comm.sum(rss_mb);
  j["peak_rss_mb_per_rank_max"] = comm.max(rss_mb);
  j["mg_cycles_per_step"] = steps > 0 ? static_cast<double>(m_cycles) / static_cast<double>(steps) : 0.0;
  // Load balance: each rank's time per timed step outside the halo waits,
  // its halo time, and its share of the source faces.
  const double per = m_wall.empty() ? 0.0 : 1.0 / static_cast<double>(m_wall.size());
  auto per_rank = [&](double mine) {
    std::vector<double> all;
    const std::vector<int> ones(static_cast<std::size_t>(comm.size()), 1);
    const double v[1] = {mine};
    comm.allgather(v, ones, all);
    return all;
  };
  double busy = 0.0;
  for (Phase p : {Phase::sources, Phase::convection, Phase::poisson, Phase::sampling, Phase::output}) busy += timer.seconds(p);
  j["load_balance"] = {{"busy_s_per_step", per_rank(busy * per)},
                       {"halo_s_per_step", per_rank(timer.halo_seconds() * per)},
                       {"sources_s_per_step", per_rank(timer.seconds(Phase::sources) * per)},
                       {"source_faces", per_rank(static_cast<double>(source_faces))}};
  j["substeps_per_step"] = steps > 0 ? static_cast<double>(m_substeps) / static_cast<double>(steps) : 0.0;
  j["poisson_worst_rel_residual"] = m_worst_residual;
}

}  // namespace pilcfd::cfd
