#include "grid/derived_grids.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "grid/axis.hpp"

namespace pilcfd::cfd {
namespace {

constexpr double kFt = 0.3048;

// Fractional node index of coordinate 0 (linear between the two nodes
// around it): x, y a node, z a cell centre (the rotor plane).
double index_of_origin(const std::vector<double>& nodes) {
  if (!(nodes.front() <= 0.0 && 0.0 <= nodes.back())) throw std::invalid_argument("derived grid: the base axis does not contain 0");
  const auto upper = std::upper_bound(nodes.begin(), nodes.end(), 0.0);
  const std::size_t j = upper == nodes.end() ? nodes.size() - 2 : static_cast<std::size_t>(upper - nodes.begin()) - 1;
  if (nodes[j] == 0.0) return static_cast<double>(j);
  const double slope = 1.0 / (nodes[j + 1] - nodes[j]);
  return slope * (0.0 - nodes[j]) + static_cast<double>(j);
}

std::vector<double> extend_side(std::vector<double> a, double target, bool low, std::optional<double> growth) {
  if (a.size() < 3) throw std::invalid_argument("derived grid: an axis needs at least 3 nodes to be extended");
  if (low) {
    double w = a[1] - a[0];
    const double r = growth ? *growth : (a[1] - a[0]) / (a[2] - a[1]);
    std::vector<double> added;
    double first = a[0];
    while (first > target) {
      w *= r;
      first -= w;
      added.push_back(first);
    }
    a.insert(a.begin(), added.rbegin(), added.rend());
    return a;
  }
  const std::size_t m = a.size();
  double w = a[m - 1] - a[m - 2];
  const double r = growth ? *growth : (a[m - 1] - a[m - 2]) / (a[m - 2] - a[m - 3]);
  while (a.back() < target) {
    w *= r;
    a.push_back(a.back() + w);
  }
  return a;
}

// Every axis of `base` remapped by the factor cells / 72 in cell count.
NodeAxes refined(const NodeAxes& base, int cells_per_72) {
  NodeAxes out;
  for (std::size_t d = 0; d < 3; ++d) {
    const auto& a = base[d];
    const double anchor = index_of_origin(a);
    const int cells = static_cast<int>(std::nearbyint(static_cast<double>((static_cast<long long>(a.size()) - 1) * cells_per_72) / 72.0));
    out[d] = remap_axis(a, cells, anchor);
  }
  return out;
}

NodeAxes extended(const NodeAxes& base, double half_ft, std::optional<double> growth = {}) {
  NodeAxes out;
  for (std::size_t d = 0; d < 3; ++d) out[d] = extend_axis(base[d], half_ft, growth);
  return out;
}

// z from the ground at -h_ft up: uniform cells of the core spacing, then the
// base's z nodes above its core.
NodeAxes ground(const NodeAxes& base, double h_ft) {
  NodeAxes out = base;
  const auto& z = base[2];
  double h = z[1] - z[0];
  for (std::size_t q = 1; q + 1 < z.size(); ++q) h = std::min(h, z[q + 1] - z[q]);
  std::size_t last_core = 0;
  for (std::size_t q = 0; q + 1 < z.size(); ++q)
    if (std::fabs((z[q + 1] - z[q]) - h) < 1e-6 * h) last_core = q;
  const double top = z[last_core + 1];  // the top face of the uniform core
  const double g = -h_ft * kFt;
  if (!(g < top)) throw std::invalid_argument("derived grid: the ground is not below the top of the core");
  const int n = static_cast<int>(std::nearbyint((top - g) / h));
  std::vector<double> zz;
  for (int k = 0; k <= n; ++k) zz.push_back(g + (top - g) * static_cast<double>(k) / static_cast<double>(n));
  for (double v : z)
    if (v > top + 1e-9) zz.push_back(v);
  out[2] = zz;
  return out;
}

}  // namespace

NodeAxes read_base_grid(const std::string& path) {
  const auto axes = read_node_file(path);
  return {axes[0], axes[1], axes[2]};
}

std::vector<double> pchip(const std::vector<double>& xk, const std::vector<double>& yk, const std::vector<double>& at) {
  const std::size_t n = xk.size();
  if (n < 2 || yk.size() != n) throw std::invalid_argument("pchip: need matching x and y with at least 2 points");
  std::vector<double> h(n - 1), d(n - 1), m(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = xk[i + 1] - xk[i];
    d[i] = (yk[i + 1] - yk[i]) / h[i];
  }
  // Interior slopes: the weighted harmonic mean of the neighbouring secants
  // where they have one sign, 0 at an extremum; the ends take their secant.
  for (std::size_t i = 1; i + 1 < n; ++i)
    if (d[i - 1] * d[i] > 0.0) {
      const double w1 = 2.0 * h[i] + h[i - 1], w2 = h[i] + 2.0 * h[i - 1];
      m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
    }
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  std::vector<double> out(at.size());
  for (std::size_t q = 0; q < at.size(); ++q) {
    const double x = at[q];
    // The interval: the first node >= x, less one, clipped to the intervals.
    const auto first_not_below = std::lower_bound(xk.begin(), xk.end(), x);
    const long long raw = static_cast<long long>(first_not_below - xk.begin()) - 1;
    const auto i = static_cast<std::size_t>(std::clamp(raw, 0LL, static_cast<long long>(n) - 2));
    const double t = (x - xk[i]) / h[i];
    const double t2 = t * t, t3 = t * t * t;
    const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t, h01 = -2.0 * t3 + 3.0 * t2, h11 = t3 - t2;
    out[q] = h00 * yk[i] + h10 * h[i] * m[i] + h01 * yk[i + 1] + h11 * h[i] * m[i + 1];
  }
  return out;
}

std::vector<double> remap_axis(const std::vector<double>& a, int n, double anchor) {
  const int old = static_cast<int>(a.size()) - 1;
  if (n < 2) throw std::invalid_argument("derived grid: a remapped axis needs at least 2 cells");
  const double half = std::fmod(anchor, 1.0);
  const double new_anchor = std::nearbyint(anchor * n / old - half) + half;
  if (!(new_anchor > 0.0 && new_anchor < n)) throw std::invalid_argument("derived grid: the origin leaves the remapped axis");
  std::vector<double> index(static_cast<std::size_t>(old) + 1), s_old(static_cast<std::size_t>(n) + 1);
  for (int q = 0; q <= old; ++q) index[static_cast<std::size_t>(q)] = q;
  for (int q = 0; q <= n; ++q) {
    const double s = q;
    s_old[static_cast<std::size_t>(q)] =
        s <= new_anchor ? s * anchor / new_anchor : anchor + (s - new_anchor) * (old - anchor) / (n - new_anchor);
  }
  std::vector<double> out = pchip(index, a, s_old);
  out.front() = a.front();
  out.back() = a.back();
  return out;
}

std::vector<double> extend_axis(const std::vector<double>& a, double half_ft, std::optional<double> growth) {
  const double L = half_ft * kFt;
  const std::vector<double> lo = extend_side(a, -L, true, growth);
  const std::size_t added_lo = lo.size() - a.size();
  std::vector<double> both = extend_side(lo, L, false, growth);
  const std::size_t added_hi = both.size() - lo.size();
  // The last added cell on each side overshoots: the added cells are scaled
  // so that the faces end on -L and +L exactly.
  if (added_lo > 0) {
    const double first = both[added_lo], outer = both[0];
    for (std::size_t q = 0; q < added_lo; ++q) both[q] = first + (both[q] - first) * (first + L) / (first - outer);
  }
  if (added_hi > 0) {
    const std::size_t m = both.size();
    const double last = both[m - added_hi - 1], outer = both[m - 1];
    for (std::size_t q = m - added_hi; q < m; ++q) both[q] = last + (both[q] - last) * (L - last) / (outer - last);
  }
  return both;
}

NodeAxes derived_grid(const NodeAxes& base_grid, const DerivedGridSpec& spec) {
  if (spec.kind == DerivedGridKind::extended) return extended(base_grid, spec.value);
  const NodeAxes base = spec.extend_ft ? extended(base_grid, *spec.extend_ft) : base_grid;
  if (spec.kind == DerivedGridKind::refined) {
    const NodeAxes out = refined(base, static_cast<int>(spec.value));
    return spec.grow_ft ? extended(out, *spec.grow_ft, kGrowthRatio) : out;
  }
  NodeAxes cut_base = spec.refine_cells ? refined(base, *spec.refine_cells) : base;
  if (spec.grow_ft) cut_base = extended(cut_base, *spec.grow_ft, kGrowthRatio);
  return ground(cut_base, spec.value);
}

std::string node_file_text(const NodeAxes& axes, const std::string& comment) {
  std::string out;
  std::size_t start = 0;
  while (start < comment.size()) {
    const std::size_t end = std::min(comment.find('\n', start), comment.size());
    out += "# " + comment.substr(start, end - start) + "\n";
    start = end + 1;
  }
  const char names[3] = {'x', 'y', 'z'};
  char buf[64];
  for (std::size_t d = 0; d < 3; ++d) {
    out += std::string("# ") + names[d] + " nodes, " + std::to_string(axes[d].size() - 1) + " cells\n";
    for (std::size_t q = 0; q < axes[d].size(); ++q) {
      std::snprintf(buf, sizeof buf, "%.5f", axes[d][q]);
      if (q > 0) out += ' ';
      out += buf;
    }
    out += '\n';
  }
  return out;
}

std::string derived_grid_arguments(const DerivedGridSpec& spec) {
  auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  std::string out;
  if (spec.extend_ft) out += "--extend " + number(*spec.extend_ft) + " ";
  if (spec.refine_cells) out += "--refine " + std::to_string(*spec.refine_cells) + " ";
  if (spec.grow_ft) out += "--grow " + number(*spec.grow_ft) + " ";
  switch (spec.kind) {
    case DerivedGridKind::refined: out += "refined " + std::to_string(static_cast<int>(spec.value)); break;
    case DerivedGridKind::extended: out += "extended " + number(spec.value); break;
    case DerivedGridKind::ground: out += "ground " + number(spec.value); break;
  }
  return out;
}

}  // namespace pilcfd::cfd
