#pragma once
// Cheap 2-D slices for live display and the validation figures: the cell
// layer containing a plane, velocity magnitude and components, gathered to
// rank 0 and written into place as text (pilcfd::files; its temporary is
// "<file>.tmp", which the monitor skips). Format: docs/monitor.md, "CFD
// slices".

#include <filesystem>

#include "io/output_spec.hpp"
#include "numerics/flow_solver.hpp"

namespace pilcfd::cfd {

// Collective; rank 0 writes `file`. A failed write throws OutputError on
// every rank (io/collective.hpp).
void write_slice(const std::filesystem::path& file, const FlowSolver& solver, const SliceSpec& slice);

}  // namespace pilcfd::cfd
