#pragma once
// Grid node lists for the CFD hover cases, all derived from one base grid
// (the benchmark's data/bench/hover_4ft_grid_nodes.txt: 72 x 72 x 72 cells,
// 4 ft core, the OpenFOAM peer's graded grid), and the text of a node file.
// The one generator of the project's derived grids: data/bench/ and the
// validation cases (cfd_cluster/validation/run_validation.py) are written by
// it, through the pilcfd-grid executable (grid/pilcfd_grid.cpp).
//
//   refined N    every axis remapped to N cells per 72 of the base: the
//                base's node coordinates as a function of the (fractional)
//                node index, sampled at the new node count (monotone cubic,
//                Fritsch-Carlson), so the core stays uniform at 4 ft * 72 / N
//                and the far-field grading keeps its shape; the rotor plane
//                (z = 0, a cell centre) stays at the centre of a cell layer
//                and x = y = 0 on a node.
//   extended L   the base continued outward to +-L ft on every axis, each
//                side with the ratio of its last two cells.
//   ground H     the z axis cut at the ground, H ft below the rotor plane: a
//                node at z = -H exactly (the domain's z_min face is the
//                ground), uniform cells of the core spacing from there up,
//                the base's z nodes above the core.
// Options: extend L applies "extended L" to the base first (the base of
// "refined" and "ground"); refine N ("ground" only) remaps that base to N
// cells per 72; grow L continues the refined grid outward to +-L ft with
// cells growing by kGrowthRatio from its last ones (a finer core in a larger
// domain without refining the far field as well).
//
// Arithmetic in plain double without contraction (the library is built with
// -ffp-contract=off), so the node files are the same on every machine.

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pilcfd::cfd {

// Node coordinates (m) along x, y and z.
using NodeAxes = std::array<std::vector<double>, 3>;

// The growth ratio of "grow": the solver's max_stretch_ratio.
inline constexpr double kGrowthRatio = 1.1;

enum class DerivedGridKind { refined, extended, ground };

struct DerivedGridSpec {
  DerivedGridKind kind = DerivedGridKind::refined;
  // refined: cells per 72 base cells (truncated to an integer); extended:
  // the half-width L (ft); ground: the ground's depth H below the rotor
  // plane (ft).
  double value = 72.0;
  std::optional<double> extend_ft;     // the base extended to +-L first
  std::optional<int> refine_cells;     // ground: the base refined first
  std::optional<double> grow_ft;       // refined / ground: grown to +-L by kGrowthRatio
};

// The base grid as three axes (read_node_file's two-line form repeats x as y).
NodeAxes read_base_grid(const std::string& path);

// The node lists of one derived grid.
NodeAxes derived_grid(const NodeAxes& base, const DerivedGridSpec& spec);

// The parts, for the tests.
// Monotone cubic (Fritsch-Carlson) interpolation of y(x) at `at`.
std::vector<double> pchip(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& at);
// Axis `nodes` remapped to `cells` cells; `anchor` (a fractional node index:
// integer a node, half-integer a cell centre) maps to the nearest index of
// the same kind, piecewise linearly in index space.
std::vector<double> remap_axis(const std::vector<double>& nodes, int cells, double anchor);
// The axis continued to -+half_ft on both sides, each added cell the last one
// times `growth` (default: the ratio of that side's last two cells), the
// added cells scaled so that the faces end on -+L exactly.
std::vector<double> extend_axis(const std::vector<double>& nodes, double half_ft, std::optional<double> growth = {});

// The node file: each line of `comment` as "# line", then per axis
// "# x nodes, N cells" and its nodes in m with 5 decimals.
std::string node_file_text(const NodeAxes& axes, const std::string& comment);

// The spec as pilcfd-grid's arguments ("--grow 500 refined 144").
std::string derived_grid_arguments(const DerivedGridSpec& spec);

}  // namespace pilcfd::cfd
