#pragma once
// The wall-clock PhaseTimer of a solver run (the executable's: the numerics
// never read a clock). It sums each phase's wall time; the halo time that
// MpiComm measures inside a phase is moved out of that phase into the halo
// share. A progress hook runs at the start of every phase: the coupled run
// progresses its non-blocking receives there.

#include <chrono>
#include <functional>

#include "numerics/phase_timer.hpp"
#include "parallel/mpi_comm.hpp"

namespace pilcfd::cfd {

class WallPhaseTimer final : public PhaseTimer {
 public:
  explicit WallPhaseTimer(const MpiComm& comm) : m_comm(comm) {}
  void begin(Phase p) override {
    if (m_progress) m_progress();
    m_t0[index(p)] = std::chrono::steady_clock::now();
    m_h0[index(p)] = m_comm.halo_seconds();
  }
  void end(Phase p) override {
    const int i = index(p);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_t0[i]).count();
    const double dh = m_comm.halo_seconds() - m_h0[i];
    m_s[i] += dt - dh;
    m_halo += dh;
  }
  // Forgets the time summed so far (the start of the timed steps).
  void reset() {
    for (double& x : m_s) x = 0.0;
    m_halo = 0.0;
  }
  double seconds(Phase p) const { return m_s[index(p)]; }
  double halo_seconds() const { return m_halo; }
  // Called at the start of every phase (main thread); empty: none.
  void set_progress(std::function<void()> hook) { m_progress = std::move(hook); }

 private:
  static constexpr int index(Phase p) { return static_cast<int>(p); }
  static constexpr int kPhases = static_cast<int>(Phase::count);
  const MpiComm& m_comm;
  std::function<void()> m_progress;
  std::chrono::steady_clock::time_point m_t0[kPhases];
  double m_h0[kPhases] = {};
  double m_s[kPhases] = {};
  double m_halo = 0.0;
};

}  // namespace pilcfd::cfd
