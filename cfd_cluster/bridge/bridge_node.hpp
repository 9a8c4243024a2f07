#pragma once
// pilcfd-cfd-bridge: the cluster's only DDS participant (docs/cfd_bridge.md,
// "Bridge"). Each RotorSources sample is checked (check_exchange: counts,
// finite values, advance_ns a whole number of CFD steps, sources inside the
// search cylinder); a refused one is answered FLOW_FAILED with the reason
// in Telemetry; an accepted one goes through the intercommunicator to the
// solver's manager, and its reply is published as FlowSamples answering the
// RotorSources sequence number. At most two exchanges are with the solver
// at once (the one stepping and the one being searched); if more wait (the
// solver is behind in realtime pacing) they are merged into the newest: its
// advance covers them all, the older ones are answered FLOW_DEGRADED with
// the last velocities.
//
// Waiting never spins: the loop sleeps on a DDS WaitSet with a timeout (1 ms
// while the solver holds an exchange, so its reply is polled, 20 ms when
// idle) and polls the non-blocking MPI requests after each wake-up.
//
// The run ends on SimCommand CMD_STOP (target "*" or this process), on
// SIGTERM / SIGINT, or when no RotorSources came for cfd_timeout_s after
// the first one; the bridge then stops the solver ranks, collects their
// final report and writes cfd_bridge.json (atomically). The CFD is lost
// when a solver does not reply within cfd_timeout_s, or when mpirun starts
// ending the job (a rank died: mpirun sends SIGCONT, then SIGTERM a second
// later and SIGKILL right after; the bridge acts on the SIGCONT): the
// bridge answers what it holds FLOW_FAILED, says "CFD lost" in Telemetry,
// writes its report and exits (status 1) without waiting on MPI.

#include <filesystem>

#include "config/case_config.hpp"
#include "bridge/mpmd.hpp"

namespace pilcfd::cfd {

// Runs the bridge until the end of the run; returns the exit status.
int run_bridge(const CaseConfig& cfg, const std::filesystem::path& out_dir, MpmdWorld& world);

}  // namespace pilcfd::cfd
