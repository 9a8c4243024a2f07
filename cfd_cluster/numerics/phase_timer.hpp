#pragma once
// The solver's phases, and the hook through which an executable times them.
// The numerics never read a clock; a PhaseTimer injected by the executable
// does (null in tests).

namespace pilcfd::cfd {

enum class Phase { sources = 0, convection, poisson, sampling, output, count };

class PhaseTimer {
 public:
  virtual ~PhaseTimer() = default;
  virtual void begin(Phase phase) = 0;
  virtual void end(Phase phase) = 0;
};

class ScopedPhase {
 public:
  ScopedPhase(PhaseTimer* t, Phase p) : m_t(t), m_p(p) { if (m_t) m_t->begin(m_p); }
  ~ScopedPhase() { if (m_t) m_t->end(m_p); }
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  PhaseTimer* m_t;
  Phase m_p;
};

}  // namespace pilcfd::cfd
