#include "io/airwake_hdf5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "io/collective.hpp"
#include "pilcfd/common/files.hpp"
#include "sources/sampler.hpp"

namespace pilcfd::cfd {
namespace {

// HDF5's innermost reason for the last failure (its error stack, which
// H5Eset_auto2(nullptr) keeps from being printed), and the stack cleared.
std::string hdf5_reason() {
  std::pair<std::string, std::string> api_and_reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
        auto* p = static_cast<std::pair<std::string, std::string>*>(data);
        if (n == 0 && e->func_name != nullptr) p->first = e->func_name;
        if (e->desc != nullptr) p->second = e->desc;
        return 0;
      },
      &api_and_reason);
  H5Eclear2(H5E_DEFAULT);
  if (api_and_reason.second.empty()) return "no reason given";
  return api_and_reason.first.empty() ? api_and_reason.second : api_and_reason.first + ": " + api_and_reason.second;
}

// Checks one HDF5 call's result (a negative id or status is a failure).
struct Checked {
  const std::filesystem::path& file;
  template <class T>
  T operator()(T result, const char* what) const {
    if (result < 0) throw std::runtime_error(file.string() + ": HDF5 " + what + " failed (" + hdf5_reason() + ")");
    return result;
  }
};

void write_1d(const Checked& ok, hid_t file, const char* name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  const hid_t sp = ok(H5Screate_simple(1, &n, nullptr), "H5Screate_simple");
  const hid_t ds = H5Dcreate2(file, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Sclose(sp);
  ok(ds, "H5Dcreate2 of a coordinate");
  const herr_t w = H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  ok(w, "H5Dwrite of a coordinate");
}

hid_t extendible(const Checked& ok, hid_t file, const char* name, int rank, const hsize_t* frame) {
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), maxd(static_cast<std::size_t>(rank)), chunk(static_cast<std::size_t>(rank));
  for (int r = 0; r < rank; ++r) {
    dims[static_cast<std::size_t>(r)] = r == 0 ? 0 : frame[r];
    maxd[static_cast<std::size_t>(r)] = r == 0 ? H5S_UNLIMITED : frame[r];
    chunk[static_cast<std::size_t>(r)] = r == 0 ? 1 : frame[r];
  }
  const hid_t sp = ok(H5Screate_simple(rank, dims.data(), maxd.data()), "H5Screate_simple");
  const hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
  const herr_t c = pl < 0 ? -1 : H5Pset_chunk(pl, rank, chunk.data());
  const hid_t ds = c < 0 ? -1 : H5Dcreate2(file, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
  if (pl >= 0) H5Pclose(pl);
  H5Sclose(sp);
  return ok(ds, "H5Dcreate2 of an extendible dataset");
}

void append(const Checked& ok, hid_t ds, int rank, const hsize_t* frame, long long index, const double* data) {
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), start(static_cast<std::size_t>(rank), 0), count(static_cast<std::size_t>(rank));
  for (int r = 0; r < rank; ++r) {
    dims[static_cast<std::size_t>(r)] = r == 0 ? static_cast<hsize_t>(index + 1) : frame[r];
    count[static_cast<std::size_t>(r)] = r == 0 ? 1 : frame[r];
  }
  start[0] = static_cast<hsize_t>(index);
  ok(H5Dset_extent(ds, dims.data()), "H5Dset_extent");
  const hid_t fs = ok(H5Dget_space(ds), "H5Dget_space");
  const herr_t sel = H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  const hid_t ms = sel < 0 ? -1 : H5Screate_simple(rank, count.data(), nullptr);
  const herr_t w = ms < 0 ? -1 : H5Dwrite(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, data);
  if (ms >= 0) H5Sclose(ms);
  H5Sclose(fs);
  ok(w, "H5Dwrite of a frame");
}

// The number of frames (the first dimension) of dataset `name` in `file`.
long long frames_in(const Checked& ok, hid_t file, const char* name) {
  const hid_t ds = ok(H5Dopen2(file, name, H5P_DEFAULT), "H5Dopen2");
  const hid_t sp = H5Dget_space(ds);
  hsize_t dims[5] = {0, 0, 0, 0, 0};
  const int n = sp < 0 ? -1 : H5Sget_simple_extent_dims(sp, dims, nullptr);
  if (sp >= 0) H5Sclose(sp);
  H5Dclose(ds);
  ok(n, "H5Sget_simple_extent_dims");
  return static_cast<long long>(dims[0]);
}

}  // namespace

// The open in-memory file and its two extendible datasets; released (the
// file's image dropped) by the destructor.
struct AirwakeWriter::H5 {
  hid_t file = -1, vel = -1, time = -1;
  void release() {
    if (vel >= 0) H5Dclose(vel);
    if (time >= 0) H5Dclose(time);
    if (file >= 0) H5Fclose(file);
    H5Eclear2(H5E_DEFAULT);
    file = vel = time = -1;
  }
  ~H5() { release(); }
};

AirwakeWriter::AirwakeWriter(const std::filesystem::path& file, const AirwakeSpec& spec, BlockComm& comm)
    : m_file(file), m_spec(spec), m_comm(comm), m_h5(std::make_unique<H5>()) {
  std::array<std::vector<double>, 3> c;
  for (int d = 0; d < 3; ++d) {
    const auto du = static_cast<std::size_t>(d);
    for (int i = 0; i < spec.points[du]; ++i)
      c[du].push_back(spec.min_m[du] + (spec.max_m[du] - spec.min_m[du]) * i / (spec.points[du] - 1));
  }
  for (double z : c[2])
    for (double y : c[1])
      for (double x : c[0]) m_points.push_back({x, y, z});
  collectively(m_comm, [&] {
    if (m_comm.rank() != 0) return;
    const Checked ok{m_file};
    // Failures are reported here, once, with HDF5's reason: not printed by HDF5.
    ok(H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr), "H5Eset_auto2");
    std::filesystem::create_directories(file.parent_path());
    // An earlier run's database under this name would pass for this run's.
    std::filesystem::remove(m_file);
    // The core driver: the file lives in memory (grown by about 16 frames
    // at a time) until close() writes its image.
    const double frame_bytes = 24.0 * static_cast<double>(m_points.size());
    const auto increment = static_cast<std::size_t>(std::clamp(16.0 * frame_bytes, 1048576.0, 268435456.0));
    const hid_t fapl = ok(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate");
    const herr_t core = H5Pset_fapl_core(fapl, increment, 0);
    m_h5->file = core < 0 ? -1 : H5Fcreate(m_file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    ok(m_h5->file, "H5Fcreate (in memory)");
    write_1d(ok, m_h5->file, "/x_m", c[0]);
    write_1d(ok, m_h5->file, "/y_m", c[1]);
    write_1d(ok, m_h5->file, "/z_m", c[2]);
    const hsize_t vframe[5] = {0, static_cast<hsize_t>(spec.points[2]), static_cast<hsize_t>(spec.points[1]),
                               static_cast<hsize_t>(spec.points[0]), 3};
    const hsize_t tframe[1] = {0};
    m_h5->vel = extendible(ok, m_h5->file, "/velocity_mps", 5, vframe);
    m_h5->time = extendible(ok, m_h5->file, "/time_s", 1, tframe);
    auto attr = [&](const char* name, const std::string& v) {
      const hid_t t = ok(H5Tcopy(H5T_C_S1), "H5Tcopy");
      const herr_t size = H5Tset_size(t, v.size());
      const hid_t sp = size < 0 ? -1 : H5Screate(H5S_SCALAR);
      const hid_t a = sp < 0 ? -1 : H5Acreate2(m_h5->file, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
      const herr_t w = a < 0 ? -1 : H5Awrite(a, t, v.c_str());
      if (a >= 0) H5Aclose(a);
      if (sp >= 0) H5Sclose(sp);
      H5Tclose(t);
      ok(w, "writing an attribute");
    };
    attr("frame", "CFD: x = -North, y = East, z = Up (m)");
    attr("format", "pilcfd-airwake v1");
    attr("rate_hz", std::to_string(spec.rate_hz));
  });
}

AirwakeWriter::~AirwakeWriter() { discard(); }

void AirwakeWriter::discard() {
  if (m_h5) m_h5->release();
}

void AirwakeWriter::maybe_sample(const FlowSolver& s) {
  const double t = s.time_s();
  if (t + 1e-9 < m_spec.start_s) return;
  const double next = m_spec.start_s + static_cast<double>(m_frames) / m_spec.rate_hz;
  if (t + 1e-9 < next) return;
  const auto v = sample_velocity(s, m_points);
  collectively(m_comm, [&] {
    if (m_comm.rank() != 0 || m_h5->file < 0) return;
    const Checked ok{m_file};
    std::vector<double> flat;
    flat.reserve(v.size() * 3);
    for (const auto& p : v) flat.insert(flat.end(), p.begin(), p.end());
    const hsize_t vframe[5] = {0, static_cast<hsize_t>(m_spec.points[2]), static_cast<hsize_t>(m_spec.points[1]),
                               static_cast<hsize_t>(m_spec.points[0]), 3};
    const hsize_t tframe[1] = {0};
    append(ok, m_h5->vel, 5, vframe, m_frames, flat.data());
    append(ok, m_h5->time, 1, tframe, m_frames, &t);
  });
  ++m_frames;
}

void AirwakeWriter::close() {
  try {
    collectively(m_comm, [&] {
      if (m_comm.rank() != 0 || m_h5->file < 0) return;
      const Checked ok{m_file};
      // 1. The in-memory file holds every frame.
      for (const char* name : {"/velocity_mps", "/time_s"})
        if (frames_in(ok, m_h5->file, name) != m_frames)
          throw std::runtime_error(m_file.string() + ": " + name + " holds " + std::to_string(frames_in(ok, m_h5->file, name)) +
                                   " frames, the run sampled " + std::to_string(m_frames));
      // 2. Its image, into place.
      ok(H5Fflush(m_h5->file, H5F_SCOPE_GLOBAL), "H5Fflush");
      const ssize_t size = ok(H5Fget_file_image(m_h5->file, nullptr, 0), "H5Fget_file_image");
      std::vector<unsigned char> image(static_cast<std::size_t>(size));
      ok(H5Fget_file_image(m_h5->file, image.data(), image.size()), "H5Fget_file_image");
      m_h5->release();
      files::write_bytes_atomically(m_file, {{image.data(), image.size()}});
      // 3. The file under its final name opens and holds every frame.
      try {
        const hid_t f = ok(H5Fopen(m_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "H5Fopen (re-open to check)");
        long long n = -1, nt = -1;
        try {
          n = frames_in(ok, f, "/velocity_mps");
          nt = frames_in(ok, f, "/time_s");
        } catch (...) {
          H5Fclose(f);
          throw;
        }
        ok(H5Fclose(f), "H5Fclose (re-open to check)");
        if (n != m_frames || nt != m_frames)
          throw std::runtime_error(m_file.string() + ": re-opened, it holds " + std::to_string(n) + " frames, the run sampled " +
                                   std::to_string(m_frames));
      } catch (...) {
        std::error_code ec;
        std::filesystem::remove(m_file, ec);
        throw;
      }
    });
  } catch (...) {
    discard();
    throw;
  }
  discard();
}

}  // namespace pilcfd::cfd
