#pragma once
// Airwake database for one-way coupling: the velocity on a lattice of points
// in a sub-box, sampled (trilinear, sources/sampler) at a fixed rate, appended
// frame by frame to an HDF5 file written by rank 0:
//   /x_m, /y_m, /z_m        lattice coordinates (CFD frame)
//   /time_s [nt]            sample times
//   /velocity_mps [nt, nz, ny, nx, 3]
// attributes: frame, format ("pilcfd-airwake v1"), rate_hz. HDF5 writes
// the file itself, under pilcfd::files::temporary_for(file); close() commits
// it (files::commit), so a reader never sees a half-written file.

#include <filesystem>
#include <memory>

#include "io/output_spec.hpp"
#include "numerics/flow_solver.hpp"

namespace pilcfd::cfd {

class AirwakeWriter {
 public:
  AirwakeWriter(const std::filesystem::path& file, const AirwakeSpec& spec, int rank);
  ~AirwakeWriter();
  AirwakeWriter(const AirwakeWriter&) = delete;
  AirwakeWriter& operator=(const AirwakeWriter&) = delete;
  // Collective: samples now if a sample is due at the solver's time.
  void maybe_sample(const FlowSolver& solver);
  void close();
  long long frames() const { return m_frames; }

 private:
  struct H5;
  std::filesystem::path m_file;
  AirwakeSpec m_spec;
  int m_rank;
  std::vector<std::array<double, 3>> m_points;
  long long m_frames = 0;
  std::unique_ptr<H5> m_h5;
};

}  // namespace pilcfd::cfd
