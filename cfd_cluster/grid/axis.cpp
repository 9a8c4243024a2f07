#include "grid/axis.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pilcfd::cfd {
namespace {

// Cells growing outward from width h: returns widths summing to length.
std::vector<double> stretch_side(double length, double h, double max_ratio) {
  std::vector<double> widths;
  if (length <= 1e-9 * h) return widths;
  // Fewest cells n with h * sum_{k=1..n} max_ratio^k >= length.
  int n = 0;
  double sum = 0.0, w = h;
  while (sum < length * (1.0 - 1e-12)) {
    w *= max_ratio;
    sum += w;
    ++n;
    if (n > 100000) throw std::invalid_argument("stretched_axis: too many cells");
  }
  auto total = [&](double r) {
    double s = 0.0, c = h;
    for (int k = 0; k < n; ++k) { c *= r; s += c; }
    return s;
  };
  // total(r) increases with r; find r in (0, max_ratio] with total(r) = length.
  double lo = 1e-3, hi = max_ratio;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (total(mid) < length ? lo : hi) = mid;
  }
  const double r = 0.5 * (lo + hi);
  double c = h;
  for (int k = 0; k < n; ++k) { c *= r; widths.push_back(c); }
  // Remove the bisection residue from the outermost cell so the end is exact.
  double s = 0.0;
  for (double x : widths) s += x;
  widths.back() += length - s;
  return widths;
}

}  // namespace

std::vector<double> stretched_axis(const AxisSpec& a) {
  if (!(a.max_m > a.min_m) || !(a.spacing_m > 0.0) || a.core_min_m < a.min_m - 1e-9 ||
      a.core_max_m > a.max_m + 1e-9 || !(a.core_max_m > a.core_min_m) || a.max_ratio < 1.0) {
    throw std::invalid_argument("stretched_axis: need min <= core_min < core_max <= max, spacing > 0, ratio >= 1");
  }
  const int n_core = std::max(1, static_cast<int>(std::lround((a.core_max_m - a.core_min_m) / a.spacing_m)));
  const double core_hi = std::min(a.max_m, a.core_min_m + n_core * a.spacing_m);
  const auto low = stretch_side(a.core_min_m - a.min_m, a.spacing_m, std::max(a.max_ratio, 1.0 + 1e-12));
  const auto high = stretch_side(a.max_m - core_hi, a.spacing_m, std::max(a.max_ratio, 1.0 + 1e-12));
  std::vector<double> f;
  f.push_back(a.min_m);
  double x = a.min_m;
  for (auto it = low.rbegin(); it != low.rend(); ++it) { x += *it; f.push_back(x); }
  f.back() = a.core_min_m;
  if (low.empty()) f.back() = a.min_m;
  const double c0 = f.back();
  for (int i = 1; i <= n_core; ++i) f.push_back(c0 + i * a.spacing_m);
  x = f.back();
  for (double w : high) { x += w; f.push_back(x); }
  f.back() = high.empty() ? f.back() : a.max_m;
  return f;
}

std::vector<std::vector<double>> read_node_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("cannot open grid node file " + file.string());
  std::vector<std::vector<double>> axes;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v;
    double x;
    while (ss >> x) v.push_back(x);
    if (v.size() < 2) throw std::invalid_argument("grid node file " + file.string() + ": a line with < 2 nodes");
    for (std::size_t i = 1; i < v.size(); ++i)
      if (!(v[i] > v[i - 1])) throw std::invalid_argument("grid node file " + file.string() + ": nodes not increasing");
    axes.push_back(std::move(v));
  }
  if (axes.size() == 2) axes.insert(axes.begin() + 1, axes[0]);
  if (axes.size() != 3) throw std::invalid_argument("grid node file " + file.string() + ": need 2 or 3 node lines");
  return axes;
}

double max_width_ratio(const std::vector<double>& f) {
  double r = 1.0;
  for (std::size_t i = 2; i < f.size(); ++i) {
    const double a = f[i - 1] - f[i - 2], b = f[i] - f[i - 1];
    r = std::max(r, std::max(a / b, b / a));
  }
  return r;
}

}  // namespace pilcfd::cfd
