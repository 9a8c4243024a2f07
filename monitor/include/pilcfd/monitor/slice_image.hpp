#pragma once
// The CFD solver's text slices (cfd_cluster/io/slices.cpp writes them under
// <cfd out>/slices/slice<q>_step<N>.txt, atomically) read back and rendered
// as a colour-mapped PNG of the speed for the dashboard.
//
// File format (pilcfd-slice v1):
//   # pilcfd-slice v1 normal=z at_m=<m> layer=<k> time_s=<s> step=<N>
//   # blocks: speed_mps u_mps v_mps w_mps, each n2 rows of n1 values; NaN = solid
//   <axis1> <axis2> <n1> <n2>
//   <n1 cell-centre coordinates along axis1, m>
//   <n2 cell-centre coordinates along axis2, m>
//   4 blocks of n2 rows of n1 values (speed, then u, v, w), m/s
// Only the speed block is used here.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pilcfd::monitor {

class SliceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Slice {
  std::filesystem::path file;
  char normal = 'z';
  double at_m = 0, time_s = 0;
  long long step = 0;
  char axis1 = 'x', axis2 = 'y';
  int n1 = 0, n2 = 0;
  std::vector<double> centres1, centres2;  // m
  std::vector<double> speed_mps;           // n2 rows of n1; NaN where solid
};

// Reads one slice file; throws SliceError naming the file and line on any
// malformed content (a wrong count, a bad number, an oversized grid).
Slice read_slice(const std::filesystem::path& file);

struct SliceFile {
  std::filesystem::path path;
  int plane = 0;
  long long step = 0;
};

// The newest file (highest step) of each plane q in `dir`, by plane;
// empty when the folder does not exist or holds no slices yet.
std::vector<SliceFile> newest_slices(const std::filesystem::path& dir);

struct SliceImage {
  std::vector<std::uint8_t> png;
  int width = 0, height = 0;
  double speed_min_mps = 0, speed_max_mps = 0;  // the colour map spans 0 .. max
};

// Colour map (viridis, 0 .. 1) of the speed, solid cells grey, resampled onto
// square pixels by the cell faces (stretched grids keep their geometry), row
// 0 at the top = the largest axis2 coordinate, a colour bar below.
SliceImage render_slice(const Slice& slice, int width_px = 560);

// Viridis at t in [0, 1] (clamped), RGB.
std::array<std::uint8_t, 3> viridis(double t);

}  // namespace pilcfd::monitor
