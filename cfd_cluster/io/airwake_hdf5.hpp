#pragma once
// Airwake database for one-way coupling: the velocity on a lattice of points
// in a sub-box, sampled (trilinear, sources/sampler) at a fixed rate, appended
// frame by frame to an HDF5 file written by rank 0:
//   /x_m, /y_m, /z_m        lattice coordinates (CFD frame)
//   /time_s [nt]            sample times
//   /velocity_mps [nt, nz, ny, nx, 3]
// attributes: frame, format ("pilcfd-airwake v1"), rate_hz.
//
// The final name means a complete database. HDF5 builds the file in memory
// (its core driver: no HDF5 call touches the disk, so a full disk cannot
// leave HDF5 with a half-closed file), every HDF5 call is checked (HDF5's own
// error printing is off; a failure throws naming the file and HDF5's
// innermost reason), and close() checks the frame count, writes the image
// into place (pilcfd::files: a temporary, synced, renamed), re-opens it and
// checks the frame count again. A run that stops before close() (a refused
// step, an error, a failed write) leaves no database: the destructor
// discards it. The whole database is held in memory until close():
// frames x points x 24 bytes.
//
// Every member is collective over the solver's ranks (io/collective.hpp):
// a failure on rank 0 throws OutputError on every rank.

#include <array>
#include <filesystem>
#include <memory>
#include <vector>

#include "io/output_spec.hpp"
#include "numerics/flow_solver.hpp"

namespace pilcfd::cfd {

class AirwakeWriter {
 public:
  AirwakeWriter(const std::filesystem::path& file, const AirwakeSpec& spec, BlockComm& comm);
  // Discards an open database (nothing is written under the file's name).
  ~AirwakeWriter();
  AirwakeWriter(const AirwakeWriter&) = delete;
  AirwakeWriter& operator=(const AirwakeWriter&) = delete;
  // Samples now if a sample is due at the solver's time.
  void maybe_sample(const FlowSolver& solver);
  // Writes the database into place (see above); throws OutputError.
  void close();
  // Drops the database: nothing under the file's name.
  void discard();
  long long frames() const { return m_frames; }

 private:
  struct H5;
  std::filesystem::path m_file;
  AirwakeSpec m_spec;
  BlockComm& m_comm;
  std::vector<std::array<double, 3>> m_points;
  long long m_frames = 0;
  std::unique_ptr<H5> m_h5;
};

}  // namespace pilcfd::cfd
