// pilcfd-grid: writes the node file of a grid derived from the benchmark grid
// (grid/derived_grids.hpp says what each kind is). Run from the repository
// root, or name the base grid with --base:
//
//   pilcfd-grid refined 104 OUT.txt
//   pilcfd-grid extended 500 OUT.txt
//   pilcfd-grid --extend 500 ground 19.59 OUT.txt
//   pilcfd-grid --grow 500 refined 144 OUT.txt
//   pilcfd-grid --refine 144 --grow 500 ground 19.59 OUT.txt
//
// Prints the grid's cell counts, smallest widths and largest neighbour ratio.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include "grid/axis.hpp"
#include "grid/derived_grids.hpp"
#include "pilcfd/common/cli.hpp"
#include "pilcfd/common/files.hpp"

namespace {

using namespace pilcfd::cfd;

// 1234567 -> "1,234,567".
std::string with_thousands(long long v) {
  std::string digits = std::to_string(v), out;
  for (std::size_t q = 0; q < digits.size(); ++q) {
    if (q > 0 && (digits.size() - q) % 3 == 0) out += ',';
    out += digits[q];
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pilcfd-grid: node files of the grids derived from the benchmark grid"};
  std::string base = "data/bench/hover_4ft_grid_nodes.txt", kind, out_path;
  double value = 0.0;
  DerivedGridSpec spec;
  app.add_option("--base", base, "the base node file (default: the benchmark grid, from the repository root)");
  // The ranges (docs/cfd.md, "Running it"): lengths 1 - 100000 ft, cell
  // counts 8 - 1000 per 72 base cells; the value's range depends on the kind.
  app.add_option("--extend", spec.extend_ft, "L (ft, 1 - 100000): extend the base to +-L first (refined, ground)")
      ->check(pilcfd::cli::finite_range(1.0, 1e5));
  app.add_option("--refine", spec.refine_cells, "N (8 - 1000): refine the base to N cells per 72 first (ground)")
      ->check(CLI::Range(8, 1000));
  app.add_option("--grow", spec.grow_ft, "L (ft, 1 - 100000): continue the grid to +-L with cells growing by 1.1 (refined, ground)")
      ->check(pilcfd::cli::finite_range(1.0, 1e5));
  const std::map<std::string, DerivedGridKind> kinds = {
      {"refined", DerivedGridKind::refined}, {"extended", DerivedGridKind::extended}, {"ground", DerivedGridKind::ground}};
  app.add_option("kind", kind, "refined | extended | ground")->required()->check(CLI::IsMember({"refined", "extended", "ground"}));
  app.add_option("value", value, "refined: N cells per 72 (8 - 1000); extended: L (ft, 1 - 100000); ground: H (ft below the rotor plane, 1 - 10000)")
      ->required()
      ->check(pilcfd::cli::finite_range(1.0, 1e5));
  app.add_option("out", out_path, "the node file to write")->required();
  if (int rc = 0; !pilcfd::cli::parse(app, argc, argv, rc)) return rc;
  const std::map<std::string, std::pair<double, double>> value_range = {
      {"refined", {8.0, 1000.0}}, {"extended", {1.0, 1e5}}, {"ground", {1.0, 1e4}}};
  if (const auto [lo, hi] = value_range.at(kind); !(value >= lo && value <= hi)) {
    std::fprintf(stderr, "pilcfd-grid: value: %g is outside [%g, %g] for %s\n", value, lo, hi, kind.c_str());
    return pilcfd::cli::k_bad_input;
  }
  spec.kind = kinds.at(kind);
  spec.value = value;
  try {
    if (spec.kind == DerivedGridKind::extended && (spec.extend_ft || spec.refine_cells || spec.grow_ft))
      throw std::invalid_argument("extended takes none of --extend, --refine, --grow");
    if (spec.kind == DerivedGridKind::refined && spec.refine_cells)
      throw std::invalid_argument("refined takes its cell count as the value, not --refine");
    const NodeAxes axes = derived_grid(read_base_grid(base), spec);
    const std::string comment = "Derived from the benchmark grid " + base + " by\npilcfd-grid " +
                                derived_grid_arguments(spec) + "; nodes in m.";
    pilcfd::files::write_text_atomically(out_path, node_file_text(axes, comment));
    long long cells = 1;
    std::string counts, widths;
    double ratio = 1.0;
    for (std::size_t d = 0; d < 3; ++d) {
      const auto& a = axes[d];
      cells *= static_cast<long long>(a.size()) - 1;
      double smallest = a[1] - a[0];
      for (std::size_t q = 1; q + 1 < a.size(); ++q) smallest = std::min(smallest, a[q + 1] - a[q]);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3f", smallest / 0.3048);
      counts += (d > 0 ? " x " : "") + std::to_string(a.size() - 1);
      widths += (d > 0 ? ", " : "") + std::string(buf);
      ratio = std::max(ratio, max_width_ratio(a));
    }
    std::printf("%s: %s = %s cells; smallest widths %s ft; largest ratio %.4f\n", out_path.c_str(), counts.c_str(),
                with_thousands(cells).c_str(), widths.c_str(), ratio);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pilcfd-grid: %s\n", e.what());
    return 1;
  }
  return 0;
}
