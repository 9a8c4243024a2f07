#pragma once
// One coordinate axis of the tensor-product grid: face coordinates x_0 < x_1 <
// ... < x_n (m). A uniform core [core_min, core_max] at the requested spacing,
// geometrically stretched outward (ratio <= max_ratio) to the domain ends.

#include <filesystem>
#include <string>
#include <vector>

namespace pilcfd::cfd {

struct AxisSpec {
  double min_m = 0.0;
  double max_m = 1.0;
  double core_min_m = 0.0;
  double core_max_m = 1.0;
  double spacing_m = 0.1;
  double max_ratio = 1.1;  // largest ratio of neighbouring cell widths outside the core
};

// Face coordinates. The core is [core_min, core_min + n h] with n =
// round((core_max - core_min) / h); each side outside it has the fewest cells
// whose widths h r, h r^2, ... (r <= max_ratio, solved by bisection) end
// exactly on the domain boundary. Throws std::invalid_argument on a bad spec.
std::vector<double> stretched_axis(const AxisSpec& spec);

// Reads the three node lines ("# x ..." comment lines, then one line of
// coordinates per axis; a file with two lines uses the first for x and y).
std::vector<std::vector<double>> read_node_file(const std::filesystem::path& file);

// Largest ratio of neighbouring cell widths (>= 1, either direction).
double max_width_ratio(const std::vector<double>& faces);

}  // namespace pilcfd::cfd
