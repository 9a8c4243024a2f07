#include "io/airwake_hdf5.hpp"

#include <hdf5.h>

#include <cmath>
#include <stdexcept>

#include "pilcfd/common/files.hpp"
#include "sources/sampler.hpp"

namespace pilcfd::cfd {

struct AirwakeWriter::H5 {
  hid_t file = -1, vel = -1, time = -1;
};

namespace {

void write_1d(hid_t file, const char* name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  const hid_t sp = H5Screate_simple(1, &n, nullptr);
  const hid_t ds = H5Dcreate2(file, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Sclose(sp);
}

hid_t extendible(hid_t file, const char* name, int rank, const hsize_t* frame) {
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), maxd(static_cast<std::size_t>(rank)), chunk(static_cast<std::size_t>(rank));
  for (int r = 0; r < rank; ++r) {
    dims[static_cast<std::size_t>(r)] = r == 0 ? 0 : frame[r];
    maxd[static_cast<std::size_t>(r)] = r == 0 ? H5S_UNLIMITED : frame[r];
    chunk[static_cast<std::size_t>(r)] = r == 0 ? 1 : frame[r];
  }
  const hid_t sp = H5Screate_simple(rank, dims.data(), maxd.data());
  const hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(pl, rank, chunk.data());
  const hid_t ds = H5Dcreate2(file, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
  H5Pclose(pl);
  H5Sclose(sp);
  return ds;
}

void append(hid_t ds, int rank, const hsize_t* frame, long long index, const double* data) {
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), start(static_cast<std::size_t>(rank), 0), count(static_cast<std::size_t>(rank));
  for (int r = 0; r < rank; ++r) {
    dims[static_cast<std::size_t>(r)] = r == 0 ? static_cast<hsize_t>(index + 1) : frame[r];
    count[static_cast<std::size_t>(r)] = r == 0 ? 1 : frame[r];
  }
  start[0] = static_cast<hsize_t>(index);
  H5Dset_extent(ds, dims.data());
  const hid_t fs = H5Dget_space(ds);
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  const hid_t ms = H5Screate_simple(rank, count.data(), nullptr);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, data);
  H5Sclose(ms);
  H5Sclose(fs);
}

}  // namespace

AirwakeWriter::AirwakeWriter(const std::filesystem::path& file, const AirwakeSpec& spec, int rank)
    : m_file(file), m_spec(spec), m_rank(rank), m_h5(std::make_unique<H5>()) {
  std::array<std::vector<double>, 3> c;
  for (int d = 0; d < 3; ++d) {
    const auto du = static_cast<std::size_t>(d);
    for (int i = 0; i < spec.points[du]; ++i)
      c[du].push_back(spec.min_m[du] + (spec.max_m[du] - spec.min_m[du]) * i / (spec.points[du] - 1));
  }
  for (double z : c[2])
    for (double y : c[1])
      for (double x : c[0]) m_points.push_back({x, y, z});
  if (m_rank != 0) return;
  std::filesystem::create_directories(file.parent_path());
  // HDF5 writes the file itself: into the temporary, committed by close().
  const auto tmp = files::temporary_for(file);
  m_h5->file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (m_h5->file < 0) throw std::runtime_error("cannot create " + tmp.string());
  write_1d(m_h5->file, "/x_m", c[0]);
  write_1d(m_h5->file, "/y_m", c[1]);
  write_1d(m_h5->file, "/z_m", c[2]);
  const hsize_t vframe[5] = {0, static_cast<hsize_t>(spec.points[2]), static_cast<hsize_t>(spec.points[1]),
                             static_cast<hsize_t>(spec.points[0]), 3};
  const hsize_t tframe[1] = {0};
  m_h5->vel = extendible(m_h5->file, "/velocity_mps", 5, vframe);
  m_h5->time = extendible(m_h5->file, "/time_s", 1, tframe);
  auto attr = [&](const char* name, const std::string& v) {
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, v.size());
    const hid_t sp = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(m_h5->file, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, v.c_str());
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
  };
  attr("frame", "CFD: x = -North, y = East, z = Up (m)");
  attr("format", "pilcfd-airwake v1");
  attr("rate_hz", std::to_string(spec.rate_hz));
}

AirwakeWriter::~AirwakeWriter() {
  try { close(); } catch (...) {}
}

void AirwakeWriter::maybe_sample(const FlowSolver& s) {
  const double t = s.time_s();
  if (t + 1e-9 < m_spec.start_s) return;
  const double next = m_spec.start_s + static_cast<double>(m_frames) / m_spec.rate_hz;
  if (t + 1e-9 < next) return;
  const auto v = sample_velocity(s, m_points);
  if (m_rank == 0 && m_h5->file >= 0) {
    std::vector<double> flat;
    flat.reserve(v.size() * 3);
    for (const auto& p : v) flat.insert(flat.end(), p.begin(), p.end());
    const hsize_t vframe[5] = {0, static_cast<hsize_t>(m_spec.points[2]), static_cast<hsize_t>(m_spec.points[1]),
                               static_cast<hsize_t>(m_spec.points[0]), 3};
    const hsize_t tframe[1] = {0};
    append(m_h5->vel, 5, vframe, m_frames, flat.data());
    append(m_h5->time, 1, tframe, m_frames, &t);
  }
  ++m_frames;
}

void AirwakeWriter::close() {
  if (!m_h5 || m_h5->file < 0) return;
  H5Dclose(m_h5->vel);
  H5Dclose(m_h5->time);
  H5Fclose(m_h5->file);
  m_h5->file = -1;
  files::commit(files::temporary_for(m_file), m_file);
}

}  // namespace pilcfd::cfd
