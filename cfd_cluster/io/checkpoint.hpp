#pragma once
// Checkpoint / restart of the flow state (velocity, pressure, time, step).
//
// Layout in `dir`: one binary file per rank, rank<r>.step<N>.bin, and a text
// manifest naming the newest complete set. Writing is atomic: each rank
// writes its file into place (pilcfd::files: a temporary, synced to disk,
// renamed); after a barrier rank 0 writes the manifest the same way. A crash
// at any point leaves the previous manifest and its files intact; a write
// that fails on any rank removes the new set's files and throws OutputError
// on every rank (io/collective.hpp). Restart refuses a different format
// version, rank count or grid.

#include <filesystem>

#include "numerics/flow_solver.hpp"

namespace pilcfd::cfd {

// Version 2: the velocity in the solver's precision (FlowSolver::Real).
inline constexpr unsigned kCheckpointVersion = 2;

// Collective.
void write_checkpoint(const std::filesystem::path& dir, const FlowSolver& solver);
// Collective; throws std::runtime_error naming what does not match.
void read_checkpoint(const std::filesystem::path& dir, FlowSolver& solver);

}  // namespace pilcfd::cfd
