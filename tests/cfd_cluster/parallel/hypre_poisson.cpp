#include "hypre_poisson.hpp"

#include <HYPRE_struct_ls.h>

#include <vector>

namespace pilcfd::cfd {

struct HyprePfmgPoisson::Impl {
  HYPRE_StructGrid grid = nullptr;
  HYPRE_StructStencil stencil = nullptr;
  HYPRE_StructMatrix A = nullptr;
  int lo[3], hi[3], n[3];
  MPI_Comm comm;
};

HyprePfmgPoisson::HyprePfmgPoisson(MPI_Comm comm, const Block& b, const MultigridPoisson& op,
                                   const std::array<bool, 3>& periodic)
    : m_impl(new Impl) {
  Impl& m = *m_impl;
  m.comm = comm;
  for (int d = 0; d < 3; ++d) {
    const auto& a = b.axis[static_cast<std::size_t>(d)];
    m.lo[d] = a.offset;
    m.hi[d] = a.offset + a.n - 1;
    m.n[d] = a.n;
  }
  HYPRE_StructGridCreate(comm, 3, &m.grid);
  HYPRE_StructGridSetExtents(m.grid, m.lo, m.hi);
  int per[3];
  for (int d = 0; d < 3; ++d) per[d] = periodic[static_cast<std::size_t>(d)] ? b.axis[static_cast<std::size_t>(d)].global_n : 0;
  HYPRE_StructGridSetPeriodic(m.grid, per);
  HYPRE_StructGridAssemble(m.grid);
  int offs[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  HYPRE_StructStencilCreate(3, 7, &m.stencil);
  for (int e = 0; e < 7; ++e) HYPRE_StructStencilSetElement(m.stencil, e, offs[e]);
  HYPRE_StructMatrixCreate(comm, m.grid, m.stencil, &m.A);
  HYPRE_StructMatrixInitialize(m.A);
  std::vector<double> vals;
  for (int k = 0; k < m.n[2]; ++k)
    for (int j = 0; j < m.n[1]; ++j)
      for (int i = 0; i < m.n[0]; ++i) {
        const double D = op.diagonal()(i, j, k);
        const bool fluid = D > 0.0;
        vals.push_back(fluid ? D : 1.0);
        const Field3& cx = op.coefficient(0);
        const Field3& cy = op.coefficient(1);
        const Field3& cz = op.coefficient(2);
        const double c[6] = {cx(i, j, k), cx(i + 1, j, k), cy(i, j, k), cy(i, j + 1, k), cz(i, j, k), cz(i, j, k + 1)};
        for (double v : c) vals.push_back(fluid ? -v : 0.0);
      }
  int idx[7] = {0, 1, 2, 3, 4, 5, 6};
  HYPRE_StructMatrixSetBoxValues(m.A, m.lo, m.hi, 7, idx, vals.data());
  HYPRE_StructMatrixAssemble(m.A);
}

HyprePfmgPoisson::~HyprePfmgPoisson() {
  HYPRE_StructMatrixDestroy(m_impl->A);
  HYPRE_StructStencilDestroy(m_impl->stencil);
  HYPRE_StructGridDestroy(m_impl->grid);
  delete m_impl;
}

PoissonResult HyprePfmgPoisson::solve(Field3& p, const Field3& rhs, double rel_tol, int max_iterations) {
  Impl& m = *m_impl;
  HYPRE_StructVector b = nullptr, x = nullptr;
  HYPRE_StructVectorCreate(m.comm, m.grid, &b);
  HYPRE_StructVectorCreate(m.comm, m.grid, &x);
  HYPRE_StructVectorInitialize(b);
  HYPRE_StructVectorInitialize(x);
  std::vector<double> bv, xv;
  for (int k = 0; k < m.n[2]; ++k)
    for (int j = 0; j < m.n[1]; ++j)
      for (int i = 0; i < m.n[0]; ++i) {
        bv.push_back(-rhs(i, j, k));
        xv.push_back(p(i, j, k));
      }
  HYPRE_StructVectorSetBoxValues(b, m.lo, m.hi, bv.data());
  HYPRE_StructVectorSetBoxValues(x, m.lo, m.hi, xv.data());
  HYPRE_StructVectorAssemble(b);
  HYPRE_StructVectorAssemble(x);
  HYPRE_StructSolver solver;
  HYPRE_StructPFMGCreate(m.comm, &solver);
  HYPRE_StructPFMGSetTol(solver, rel_tol);
  HYPRE_StructPFMGSetMaxIter(solver, max_iterations);
  HYPRE_StructPFMGSetRelChange(solver, 0);
  HYPRE_StructPFMGSetRelaxType(solver, 2);  // red-black Gauss-Seidel
  HYPRE_StructPFMGSetNumPreRelax(solver, 2);
  HYPRE_StructPFMGSetNumPostRelax(solver, 2);
  HYPRE_StructPFMGSetup(solver, m.A, b, x);
  HYPRE_StructPFMGSolve(solver, m.A, b, x);
  PoissonResult r;
  HYPRE_StructPFMGGetNumIterations(solver, &r.cycles);
  HYPRE_StructPFMGGetFinalRelativeResidualNorm(solver, &r.rel_residual);
  HYPRE_StructPFMGDestroy(solver);
  HYPRE_StructVectorGetBoxValues(x, m.lo, m.hi, xv.data());
  std::size_t q = 0;
  for (int k = 0; k < m.n[2]; ++k)
    for (int j = 0; j < m.n[1]; ++j)
      for (int i = 0; i < m.n[0]; ++i) p(i, j, k) = xv[q++];
  HYPRE_StructVectorDestroy(b);
  HYPRE_StructVectorDestroy(x);
  return r;
}

}  // namespace pilcfd::cfd
