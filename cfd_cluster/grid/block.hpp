#pragma once
// A rank's block of the global tensor-product grid, with ghost layers.
//
// Index conventions (used by every kernel):
//  - cell i (0 <= i < n owned) spans faces x_f(i) .. x_f(i+1);
//  - a face-located value with index i lives on the face x_f(i), the low
//    face of cell i (MAC staggering: u(i,j,k) at (x_f(i), y_c(j), z_c(k)));
//  - ghost indices run from -g to n + g - 1 for cells and -g to n + g for
//    faces. Ghost coordinates beyond the domain mirror the boundary cells.

#include <array>
#include <cstddef>
#include <vector>

namespace pilcfd::cfd {

struct LocalAxis {
  int n = 0;          // owned cells
  int g = 0;          // ghost layers
  int offset = 0;     // global index of owned cell 0
  int global_n = 0;
  std::vector<double> xf;   // faces, xf[i + g], i = -g .. n + g
  std::vector<double> xc;   // centres, xc[i + g], i = -g .. n + g - 1
  std::vector<double> dx;   // cell widths, dx[i + g]
  std::vector<double> dxc;  // xc(i) - xc(i-1) at face i, dxc[i + g], i = -g+1 .. n+g-1

  double face(int i) const { return xf[static_cast<std::size_t>(i + g)]; }
  double centre(int i) const { return xc[static_cast<std::size_t>(i + g)]; }
  double width(int i) const { return dx[static_cast<std::size_t>(i + g)]; }
  double centre_distance(int i) const { return dxc[static_cast<std::size_t>(i + g)]; }
};

// Builds the local axis for cells [offset, offset + n) of the global faces.
LocalAxis make_local_axis(const std::vector<double>& global_faces, int offset, int n, int g);

struct Block {
  std::array<LocalAxis, 3> axis;
  std::array<std::vector<double>, 3> global_faces;
  int g = 0;
  int nx() const { return axis[0].n; }
  int ny() const { return axis[1].n; }
  int nz() const { return axis[2].n; }
  long long owned_cells() const { return 1LL * nx() * ny() * nz(); }
  long long global_cells() const {
    return 1LL * axis[0].global_n * axis[1].global_n * axis[2].global_n;
  }
};

Block make_block(const std::array<std::vector<double>, 3>& global_faces,
                 const std::array<int, 3>& offset, const std::array<int, 3>& n, int g);

// Splits global_n cells into parts: part p gets the offset and count.
std::array<int, 2> split_range(int global_n, int parts, int p);

}  // namespace pilcfd::cfd
