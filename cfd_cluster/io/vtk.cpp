#include "io/vtk.hpp"

#include <cmath>
#include <cstdint>
#include <ostream>
#include <vector>

#include "io/collective.hpp"
#include "pilcfd/common/files.hpp"

namespace pilcfd::cfd {
namespace {

template <class T>
void append(std::vector<char>& blob, const std::vector<T>& v) {
  const std::uint64_t bytes = v.size() * sizeof(T);
  const char* b = reinterpret_cast<const char*>(&bytes);
  blob.insert(blob.end(), b, b + sizeof(bytes));
  const char* d = reinterpret_cast<const char*>(v.data());
  blob.insert(blob.end(), d, d + bytes);
}

}  // namespace

void write_vtk(const std::filesystem::path& dir, const std::string& name, const FlowSolver& s) {
  collectively(s.comm(), [&] { std::filesystem::create_directories(dir); });
  const Block& b = s.block();
  const auto& ax = b.axis;
  const int nx = b.nx(), ny = b.ny(), nz = b.nz();
  const double rho = s.settings().density_kgpm3;
  auto uc = [&](int c, int i, int j, int k) {
    const auto& u = s.velocity(c);
    return c == 0 ? 0.5 * (u(i, j, k) + u(i + 1, j, k)) : c == 1 ? 0.5 * (u(i, j, k) + u(i, j + 1, k)) : 0.5 * (u(i, j, k) + u(i, j, k + 1));
  };
  std::vector<double> vel, pres, vort;
  std::vector<std::uint8_t> solid;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        for (int c = 0; c < 3; ++c) vel.push_back(uc(c, i, j, k));
        pres.push_back(rho * s.pressure()(i, j, k));
        solid.push_back(s.mask()(i, j, k));
        // d(u_c)/d(x_d) by central differences of centred values (ghosts valid).
        auto dd = [&](int c, int d) {
          int p[3] = {i, j, k}, m[3] = {i, j, k};
          p[d] += 1;
          m[d] -= 1;
          const auto& a = ax[static_cast<std::size_t>(d)];
          const int id = d == 0 ? i : d == 1 ? j : k;
          return (uc(c, p[0], p[1], p[2]) - uc(c, m[0], m[1], m[2])) / (a.centre(id + 1) - a.centre(id - 1));
        };
        const double wx = dd(2, 1) - dd(1, 2), wy = dd(0, 2) - dd(2, 0), wz = dd(1, 0) - dd(0, 1);
        vort.push_back(std::sqrt(wx * wx + wy * wy + wz * wz));
      }
  std::vector<char> blob;
  std::vector<std::size_t> offs;
  std::array<std::vector<double>, 3> coords;
  for (int d = 0; d < 3; ++d)
    for (int i = 0; i <= ax[static_cast<std::size_t>(d)].n; ++i) coords[static_cast<std::size_t>(d)].push_back(ax[static_cast<std::size_t>(d)].face(i));
  auto add = [&](const auto& v) { offs.push_back(blob.size()); append(blob, v); };
  add(vel); add(pres); add(vort); add(solid); add(coords[0]); add(coords[1]); add(coords[2]);
  const int o[3] = {ax[0].offset, ax[1].offset, ax[2].offset};
  const std::string ext = std::to_string(o[0]) + " " + std::to_string(o[0] + nx) + " " + std::to_string(o[1]) + " " +
                          std::to_string(o[1] + ny) + " " + std::to_string(o[2]) + " " + std::to_string(o[2] + nz);
  const std::string whole = "0 " + std::to_string(ax[0].global_n) + " 0 " + std::to_string(ax[1].global_n) + " 0 " +
                            std::to_string(ax[2].global_n);
  const int rank = s.comm().rank();
  const std::string piece = name + "_r" + std::to_string(rank) + ".vtr";
  collectively(s.comm(), [&] {
    files::write_atomically(dir / piece, [&](std::ostream& f) {
      f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n<RectilinearGrid WholeExtent=\"" << ext << "\">\n<Piece Extent=\"" << ext
        << "\">\n<CellData Vectors=\"velocity_mps\" Scalars=\"pressure_Pa\">\n"
        << "<DataArray type=\"Float64\" Name=\"velocity_mps\" NumberOfComponents=\"3\" format=\"appended\" offset=\"" << offs[0] << "\"/>\n"
        << "<DataArray type=\"Float64\" Name=\"pressure_Pa\" format=\"appended\" offset=\"" << offs[1] << "\"/>\n"
        << "<DataArray type=\"Float64\" Name=\"vorticity_magnitude_per_s\" format=\"appended\" offset=\"" << offs[2] << "\"/>\n"
        << "<DataArray type=\"UInt8\" Name=\"solid\" format=\"appended\" offset=\"" << offs[3] << "\"/>\n"
        << "</CellData>\n<Coordinates>\n"
        << "<DataArray type=\"Float64\" Name=\"x_m\" format=\"appended\" offset=\"" << offs[4] << "\"/>\n"
        << "<DataArray type=\"Float64\" Name=\"y_m\" format=\"appended\" offset=\"" << offs[5] << "\"/>\n"
        << "<DataArray type=\"Float64\" Name=\"z_m\" format=\"appended\" offset=\"" << offs[6] << "\"/>\n"
        << "</Coordinates>\n</Piece>\n</RectilinearGrid>\n<AppendedData encoding=\"raw\">\n_";
      f.write(blob.data(), static_cast<std::streamsize>(blob.size()));
      f << "\n</AppendedData>\n</VTKFile>\n";
    });
  });
  // Extents of every piece for the index.
  std::vector<double> all(static_cast<std::size_t>(6 * s.comm().size()), 0.0);
  for (int d = 0; d < 3; ++d) {
    all[static_cast<std::size_t>(6 * rank + 2 * d)] = o[d];
    all[static_cast<std::size_t>(6 * rank + 2 * d + 1)] = o[d] + ax[static_cast<std::size_t>(d)].n;
  }
  s.comm().sum_in_place(all);
  // The index last: once it is in place every piece it names is.
  collectively(s.comm(), [&] {
    if (rank != 0) return;
    files::write_atomically(dir / (name + ".pvtr"), [&](std::ostream& f) {
      f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PRectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n<PRectilinearGrid WholeExtent=\"" << whole << "\" GhostLevel=\"0\">\n"
        << "<PCellData Vectors=\"velocity_mps\" Scalars=\"pressure_Pa\">\n"
        << "<PDataArray type=\"Float64\" Name=\"velocity_mps\" NumberOfComponents=\"3\"/>\n"
        << "<PDataArray type=\"Float64\" Name=\"pressure_Pa\"/>\n<PDataArray type=\"Float64\" Name=\"vorticity_magnitude_per_s\"/>\n"
        << "<PDataArray type=\"UInt8\" Name=\"solid\"/>\n</PCellData>\n<PCoordinates>\n"
        << "<PDataArray type=\"Float64\" Name=\"x_m\"/>\n<PDataArray type=\"Float64\" Name=\"y_m\"/>\n<PDataArray type=\"Float64\" Name=\"z_m\"/>\n"
        << "</PCoordinates>\n";
      for (int r = 0; r < s.comm().size(); ++r) {
        f << "<Piece Extent=\"";
        for (int q = 0; q < 6; ++q) f << static_cast<long long>(all[static_cast<std::size_t>(6 * r + q)]) << (q < 5 ? " " : "");
        f << "\" Source=\"" << name << "_r" << r << ".vtr\"/>\n";
      }
      f << "</PRectilinearGrid>\n</VTKFile>\n";
    });
  });
}

}  // namespace pilcfd::cfd
