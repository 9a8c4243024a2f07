#pragma once
// ParaView output: one VTK XML rectilinear grid (.vtr, appended raw binary)
// per rank and a .pvtr index written by rank 0. Cell data: velocity (m/s,
// face values averaged to the centre), pressure (Pa), vorticity magnitude
// (1/s, central differences of the centred velocity), solid mask (0 fluid).
// Every file is written into place (pilcfd::files), the index after every
// piece; a failed write throws OutputError on every rank (io/collective.hpp).

#include <filesystem>
#include <string>

#include "numerics/flow_solver.hpp"

namespace pilcfd::cfd {

// Collective. Writes <dir>/<name>_r<rank>.vtr and <dir>/<name>.pvtr.
void write_vtk(const std::filesystem::path& dir, const std::string& name, const FlowSolver& solver);

}  // namespace pilcfd::cfd
