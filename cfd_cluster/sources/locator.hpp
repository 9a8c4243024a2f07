#pragma once
// Finds, for a point, the grid cell whose centre is nearest (coupling.md's
// search): an O(1) index computation inside the uniform core, a nanoflann
// k-d tree over this rank's cell centres (owned plus two halo layers, built
// once: the grid is fixed) elsewhere.

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "grid/block.hpp"

namespace pilcfd::cfd {

class CellLocator {
 public:
  explicit CellLocator(const Block& block);
  ~CellLocator();
  CellLocator(const CellLocator&) = delete;
  CellLocator& operator=(const CellLocator&) = delete;

  // Local cell index (-2 .. n + 1 along each axis) of the nearest centre, or
  // nothing if the point is outside this rank's search region (the box of
  // the centres of two halo layers).
  std::optional<std::array<int, 3>> locate(const std::array<double, 3>& x_m) const;
  // Same, forcing the k-d tree (for tests and the benchmark of both paths).
  std::optional<std::array<int, 3>> locate_tree(const std::array<double, 3>& x_m) const;
  bool in_core(const std::array<double, 3>& x_m) const;

 private:
  struct Tree;
  const Block& m_block;
  std::array<double, 3> m_core_lo{}, m_core_hi{}, m_h{};
  std::array<int, 3> m_core_first{};  // global index of the first core cell
  std::array<double, 3> m_lo{}, m_hi{};
  std::unique_ptr<Tree> m_tree;
};

}  // namespace pilcfd::cfd
