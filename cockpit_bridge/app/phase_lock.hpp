#pragma once
// The phase lock of pilcfd-cockpit's 20 ms inceptor schedule to the flight
// model's steps.
//
// The sim takes the newest PilotInput once a step, around the time it
// publishes the step's state (pilcfd-sim takes it just after publishing,
// before it sleeps to the next step). A sample written just before that
// moment is used at once; one written just after waits a whole step. Both
// loops run at fixed periods on CLOCK_MONOTONIC, so the phase between them
// holds for a run and, left free, lands anywhere: the pilot's latency would
// be 10 to 20 ms by chance. So the schedule is moved to sample
// sample_lead_ms before a state is published (the state's source wall time),
// the states' phase measured over the last 2 s (200 states; the circular
// mean of cockpit::PeriodicPhase, used only when the states agree on one);
// it is moved again only if the phase drifts by more than 1 ms (the sim
// resynchronised after a stall), at most every 2 s.
//
// Moving the schedule stops its timer and starts it again at the wanted
// phase (tick 0 then: the schedule continues from there). Runs on the node's
// io_context thread.

#include <cstdint>

#include <utility>  // before Asio: C++20 coroutine support in Boost 1.74 needs it
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "pilcfd/net/asio_timer.hpp"
#include "stats/percentiles.hpp"

namespace pilcfd::cockpit_app {

class PhaseLock {
 public:
  // sample_lead_ms <= 0: free-running, the schedule is never moved.
  PhaseLock(boost::asio::io_context& io, net::Clock& clock, double sample_lead_ms);

  // The source wall time of each AircraftState, on this clock.
  void on_state(std::int64_t state_time_ns) { m_state_phase.add(state_time_ns); }
  // After the tick of `schedule` due at `due`: moves the schedule when its
  // phase is off the wanted one by more than the tolerance.
  void check(net::Nanoseconds due, net::AsioPeriodicTimer& schedule);
  // Stops a move in progress for good (the node is stopping).
  void cancel();
  std::uint64_t relocks() const { return m_relocks; }

 private:
  boost::asio::io_context& m_io;
  net::Clock& m_clock;
  double m_sample_lead_ms;
  cockpit::PeriodicPhase m_state_phase;
  boost::asio::steady_timer m_move_timer;
  net::Nanoseconds m_last_relock{0};
  bool m_moving = false;
  bool m_cancelled = false;
  std::uint64_t m_relocks = 0;
};

}  // namespace pilcfd::cockpit_app
