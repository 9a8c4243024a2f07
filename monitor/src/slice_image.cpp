#include "pilcfd/monitor/slice_image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

namespace pilcfd::monitor {

namespace {

constexpr long long k_max_cells = 16'000'000;  // 4 blocks of doubles: 512 MB would be absurd for a live slice

[[noreturn]] void fail(const std::filesystem::path& file, int line, const std::string& what) {
  throw SliceError(file.string() + ":" + std::to_string(line) + ": " + what);
}

// Reads `n` numbers from the line (strtod: "nan" and "-nan" are NaN).
std::vector<double> numbers(const std::string& text, std::size_t n, const std::filesystem::path& file, int line) {
  std::vector<double> v;
  v.reserve(n);
  const char* p = text.c_str();
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    double x = std::strtod(p, &end);
    if (end == p) fail(file, line, "not a number: '" + std::string(p).substr(0, 20) + "'");
    v.push_back(x);
    p = end;
  }
  if (v.size() != n) {
    fail(file, line, "expected " + std::to_string(n) + " values, found " + std::to_string(v.size()));
  }
  return v;
}

// Cell faces from cell centres (midpoints; the outer faces mirror the first and last half-widths).
std::vector<double> faces(const std::vector<double>& c) {
  std::vector<double> f(c.size() + 1);
  if (c.size() == 1) {
    f[0] = c[0] - 0.5;
    f[1] = c[0] + 0.5;
    return f;
  }
  for (std::size_t i = 1; i < c.size(); ++i) f[i] = 0.5 * (c[i - 1] + c[i]);
  f[0] = c[0] - (f[1] - c[0]);
  f[c.size()] = c.back() + (c.back() - f[c.size() - 1]);
  return f;
}

int cell_of(const std::vector<double>& f, double x) {
  auto it = std::upper_bound(f.begin(), f.end(), x);
  return std::clamp(static_cast<int>(it - f.begin()) - 1, 0, static_cast<int>(f.size()) - 2);
}

}  // namespace

std::array<std::uint8_t, 3> viridis(double t) {
  // matplotlib's viridis at 0, 1/8, ..., 1, linearly interpolated.
  static constexpr std::uint8_t k_knots[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 82, 139},
                                                  {44, 113, 142}, {33, 145, 140}, {39, 173, 129},
                                                  {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
  double x = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 8.0;
  int i = std::min(static_cast<int>(x), 7);
  double f = x - i;
  std::array<std::uint8_t, 3> rgb{};
  for (int c = 0; c < 3; ++c) {
    rgb[static_cast<std::size_t>(c)] =
        static_cast<std::uint8_t>(std::lround(k_knots[i][c] + f * (k_knots[i + 1][c] - k_knots[i][c])));
  }
  return rgb;
}

Slice read_slice(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw SliceError(file.string() + ": cannot open");
  Slice s;
  s.file = file;
  std::string text;
  int line = 1;
  if (!std::getline(in, text)) fail(file, line, "empty file");
  static const std::regex header(
      R"(# pilcfd-slice v1 normal=([xyz]) at_m=(\S+) layer=(\S+) time_s=(\S+) step=(\d+)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, header)) fail(file, line, "not a pilcfd-slice v1 header");
  s.normal = m[1].str()[0];
  s.at_m = std::strtod(m[2].str().c_str(), nullptr);
  s.time_s = std::strtod(m[4].str().c_str(), nullptr);
  s.step = std::stoll(m[5].str());
  ++line;
  if (!std::getline(in, text) || text.empty() || text[0] != '#') fail(file, line, "expected the blocks comment line");
  ++line;
  if (!std::getline(in, text)) fail(file, line, "missing the axes line");
  std::istringstream axes(text);
  std::string a1, a2;
  long long n1 = 0, n2 = 0;
  if (!(axes >> a1 >> a2 >> n1 >> n2) || a1.size() != 1 || a2.size() != 1) {
    fail(file, line, "expected '<axis1> <axis2> <n1> <n2>'");
  }
  if (n1 < 1 || n2 < 1 || n1 * n2 > k_max_cells) {
    fail(file, line, "grid " + std::to_string(n1) + " x " + std::to_string(n2) + " outside 1 .. " +
                         std::to_string(k_max_cells) + " cells");
  }
  s.axis1 = a1[0];
  s.axis2 = a2[0];
  s.n1 = static_cast<int>(n1);
  s.n2 = static_cast<int>(n2);
  ++line;
  if (!std::getline(in, text)) fail(file, line, "missing the axis-1 centres");
  s.centres1 = numbers(text, static_cast<std::size_t>(n1), file, line);
  ++line;
  if (!std::getline(in, text)) fail(file, line, "missing the axis-2 centres");
  s.centres2 = numbers(text, static_cast<std::size_t>(n2), file, line);
  if (!std::is_sorted(s.centres1.begin(), s.centres1.end()) || !std::is_sorted(s.centres2.begin(), s.centres2.end())) {
    fail(file, line, "cell centres are not ascending");
  }
  s.speed_mps.reserve(static_cast<std::size_t>(n1 * n2));
  for (long long r = 0; r < n2; ++r) {
    ++line;
    if (!std::getline(in, text)) fail(file, line, "the speed block ends after " + std::to_string(r) + " rows");
    auto row = numbers(text, static_cast<std::size_t>(n1), file, line);
    s.speed_mps.insert(s.speed_mps.end(), row.begin(), row.end());
  }
  return s;
}

std::vector<SliceFile> newest_slices(const std::filesystem::path& dir) {
  std::vector<SliceFile> newest;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return newest;
  static const std::regex name(R"(slice(\d+)_step(\d+)\.txt)");
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    std::smatch m;
    std::string fname = e.path().filename().string();
    if (!std::regex_match(fname, m, name)) continue;  // .tmp files of a slice being written, anything else
    SliceFile f{e.path(), std::stoi(m[1].str()), std::stoll(m[2].str())};
    auto it = std::find_if(newest.begin(), newest.end(), [&](const SliceFile& g) { return g.plane == f.plane; });
    if (it == newest.end()) {
      newest.push_back(f);
    } else if (f.step > it->step) {
      *it = f;
    }
  }
  std::sort(newest.begin(), newest.end(), [](const SliceFile& a, const SliceFile& b) { return a.plane < b.plane; });
  return newest;
}

SliceImage render_slice(const Slice& s, int width_px) {
  const auto f1 = faces(s.centres1), f2 = faces(s.centres2);
  const double w_m = f1.back() - f1.front(), h_m = f2.back() - f2.front();
  SliceImage img;
  img.width = std::max(width_px, 16);
  const int map_h = std::clamp(static_cast<int>(std::lround(img.width * h_m / w_m)), 8, 4 * img.width);
  const int bar_gap = 4, bar_h = 14;
  img.height = map_h + bar_gap + bar_h;
  double vmax = 0.0, vmin = std::numeric_limits<double>::infinity();
  for (double v : s.speed_mps) {
    if (std::isfinite(v)) {
      vmax = std::max(vmax, v);
      vmin = std::min(vmin, v);
    }
  }
  img.speed_max_mps = vmax;
  img.speed_min_mps = std::isfinite(vmin) ? vmin : 0.0;
  const double scale = vmax > 0 ? 1.0 / vmax : 0.0;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(img.width * img.height * 3), 255);
  auto put = [&](int x, int y, std::array<std::uint8_t, 3> c) {
    std::copy(c.begin(), c.end(), rgb.begin() + 3 * (static_cast<std::ptrdiff_t>(y) * img.width + x));
  };
  std::vector<int> col(static_cast<std::size_t>(img.width));
  for (int x = 0; x < img.width; ++x) col[static_cast<std::size_t>(x)] = cell_of(f1, f1.front() + (x + 0.5) * w_m / img.width);
  for (int y = 0; y < map_h; ++y) {
    const int row = cell_of(f2, f2.back() - (y + 0.5) * h_m / map_h);  // top of the image = largest axis-2 coordinate
    for (int x = 0; x < img.width; ++x) {
      double v = s.speed_mps[static_cast<std::size_t>(row) * static_cast<std::size_t>(s.n1) +
                             static_cast<std::size_t>(col[static_cast<std::size_t>(x)])];
      put(x, y, std::isfinite(v) ? viridis(v * scale) : std::array<std::uint8_t, 3>{128, 128, 128});
    }
  }
  for (int y = map_h + bar_gap; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) put(x, y, viridis((x + 0.5) / img.width));
  }
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(img.width);
  image.height = static_cast<png_uint_32>(img.height);
  image.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb.data(), 0, nullptr)) {
    throw SliceError(s.file.string() + ": PNG encoding failed: " + image.message);
  }
  img.png.resize(size);
  if (!png_image_write_to_memory(&image, img.png.data(), &size, 0, rgb.data(), 0, nullptr)) {
    throw SliceError(s.file.string() + ": PNG encoding failed: " + image.message);
  }
  img.png.resize(size);
  return img;
}

}  // namespace pilcfd::monitor
