#pragma once
// hypre PFMG (Struct interface) on the same discrete Poisson operator as the
// geometric multigrid: the cross-check of numerics/poisson_mg in the MPI
// tests (CfdMpi.MultigridAgreesWithHyprePfmg). Test support only: the
// product links no hypre. hypre wants a positive definite matrix, so it
// solves (-A) p = -rhs; solid cells are identity rows.

#include <mpi.h>

#include "grid/block.hpp"
#include "numerics/poisson_mg.hpp"

namespace pilcfd::cfd {

class HyprePfmgPoisson {
 public:
  HyprePfmgPoisson(MPI_Comm comm, const Block& block, const MultigridPoisson& op, const std::array<bool, 3>& periodic);
  ~HyprePfmgPoisson();
  HyprePfmgPoisson(const HyprePfmgPoisson&) = delete;
  HyprePfmgPoisson& operator=(const HyprePfmgPoisson&) = delete;
  // Solves for owned cells of p (ghosts untouched).
  PoissonResult solve(Field3& p, const Field3& rhs, double rel_tol, int max_iterations);

 private:
  struct Impl;
  Impl* m_impl;
};

}  // namespace pilcfd::cfd
