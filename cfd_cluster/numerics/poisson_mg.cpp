#include "numerics/poisson_mg.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pilcfd::cfd {
namespace {

constexpr int kG = 1;  // ghost width of every multigrid array

std::size_t cell_id(const std::array<int, 3>& n, int i, int j, int k) {
  return static_cast<std::size_t>(i) + static_cast<std::size_t>(n[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(k));
}

// The operator's data for row (j, k) of a level: strides, pointers to the
// row's first cell, and the separable factors of its y and z faces.
template <class Level>
struct Row {
  std::ptrdiff_t sy, sz;
  std::size_t b;
  const double *cx, *cy, *cz, *D, *iD, *R, *wx, *gx;
  double wy, wz, gy0, gy1, gz0, gz1, ayz;
  Row(const Level& L, int j, int k)
      : sy(L.p.stride(1)),
        sz(L.p.stride(2)),
        b(L.p.index(0, j, k)),
        cx(L.coef[0].data() + b),
        cy(L.coef[1].data() + b),
        cz(L.coef[2].data() + b),
        D(L.diag.data() + b),
        iD(L.inv_diag.data() + b),
        R(L.r.data() + b),
        wx(L.w[0].data() + 1),
        gx(L.gi[0].data() + 1),
        wy(L.w[1][static_cast<std::size_t>(j + 1)]),
        wz(L.w[2][static_cast<std::size_t>(k + 1)]),
        gy0(L.gi[1][static_cast<std::size_t>(j + 1)]),
        gy1(L.gi[1][static_cast<std::size_t>(j + 2)]),
        gz0(L.gi[2][static_cast<std::size_t>(k + 1)]),
        gz1(L.gi[2][static_cast<std::size_t>(k + 2)]),
        ayz(wy * wz) {}
};

// Global index of the first cell of every coarse cell along one axis, and the
// end (faces.size() - 1): cells c and c + 1 merge where both widths are at
// most `limit` and c + 1 does not start a rank's range.
std::vector<int> coarse_starts(const std::vector<double>& faces, const std::vector<unsigned char>& rank_start, double limit) {
  const int gn = static_cast<int>(faces.size()) - 1;
  auto width = [&](int c) { return faces[static_cast<std::size_t>(c) + 1] - faces[static_cast<std::size_t>(c)]; };
  std::vector<int> starts;
  int c = 0;
  while (c < gn) {
    starts.push_back(c);
    const bool pair = c + 1 < gn && !rank_start[static_cast<std::size_t>(c) + 1] && width(c) <= limit && width(c + 1) <= limit;
    c += pair ? 2 : 1;
  }
  starts.push_back(gn);
  return starts;
}

}  // namespace

MultigridPoisson::MultigridPoisson(const Block& block, const MaskField& mask,
                                   const std::array<std::array<PressureBc, 2>, 3>& bc,
                                   BlockComm& comm, MgSettings settings)
    : m_comm(comm), m_settings(settings), m_bc(bc) {
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s)
      m_physical[static_cast<std::size_t>(d)][static_cast<std::size_t>(s)] = comm.physical_boundary(d, s);

  // Level 0 from the block and the mask (fluid with ghost cells for faces
  // at block interfaces).
  Level L0;
  for (int d = 0; d < 3; ++d) {
    const auto du = static_cast<std::size_t>(d);
    L0.n[du] = block.axis[du].n;
    L0.off[du] = block.axis[du].offset;
    L0.global_faces[du] = block.global_faces[du];
  }
  const auto& n = L0.n;
  L0.fluid.assign(static_cast<std::size_t>(n[0]) * n[1] * n[2], 0);
  for (int d = 0; d < 3; ++d) L0.area[static_cast<std::size_t>(d)] = Field3(n[0], n[1], n[2], kG);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) L0.fluid[cell_id(n, i, j, k)] = mask(i, j, k) == kFluid ? 1 : 0;
  const auto& ax = block.axis;
  for (int d = 0; d < 3; ++d) {
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    auto& A = L0.area[static_cast<std::size_t>(d)];
    for (int k = 0; k < n[2] + (d == 2); ++k)
      for (int j = 0; j < n[1] + (d == 1); ++j)
        for (int i = 0; i < n[0] + (d == 0); ++i) {
          int idx[3] = {i, j, k};
          int lo[3] = {i, j, k};
          lo[d] -= 1;
          const int a = idx[d];
          const bool low_bnd = a == 0 && m_physical[static_cast<std::size_t>(d)][0];
          const bool high_bnd = a == n[static_cast<std::size_t>(d)] && m_physical[static_cast<std::size_t>(d)][1];
          bool open;
          if (low_bnd) open = mask(i, j, k) == kFluid;
          else if (high_bnd) open = mask(lo[0], lo[1], lo[2]) == kFluid;
          else open = mask(i, j, k) == kFluid && mask(lo[0], lo[1], lo[2]) == kFluid;
          A(i, j, k) = open ? ax[static_cast<std::size_t>(d1)].width(idx[d1]) * ax[static_cast<std::size_t>(d2)].width(idx[d2]) : 0.0;
        }
  }
  m_levels.push_back(std::move(L0));
  build_coefficients(m_levels.back());
  m_levels.back().omega = m_settings.omega;

  double dirichlet = 0.0;
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s)
      if (m_bc[static_cast<std::size_t>(d)][static_cast<std::size_t>(s)] == PressureBc::dirichlet && m_physical[static_cast<std::size_t>(d)][static_cast<std::size_t>(s)]) dirichlet += 1.0;
  m_singular = m_comm.sum(dirichlet) == 0.0;

  // Coarser levels (see the header: pairs merged only where both cells are
  // small against the level's smallest width).
  double h0 = std::numeric_limits<double>::infinity();
  for (const auto& f : m_levels[0].global_faces)
    for (std::size_t q = 1; q < f.size(); ++q) h0 = std::min(h0, f[q] - f[q - 1]);
  const long long stop_cells = m_singular ? 8 : std::max(8LL, m_settings.coarse_max_cells);
  while (static_cast<int>(m_levels.size()) < m_settings.max_levels) {
    const Level& F = m_levels.back();
    long long global_cells = 1;
    for (const auto& f : F.global_faces) global_cells *= static_cast<long long>(f.size()) - 1;
    if (global_cells <= stop_cells) break;
    // The level's spacing: the finest width doubled once per level.
    const double h = h0 * std::ldexp(1.0, static_cast<int>(m_levels.size()) - 1);
    const double limit = m_settings.semi_coarsening_ratio > 0.0 ? m_settings.semi_coarsening_ratio * h * (1.0 + 1e-9)
                                                                : std::numeric_limits<double>::infinity();
    // Every rank's first cell along each axis: a pair never straddles ranks.
    const std::vector<double> mine = {double(F.off[0]), double(F.off[1]), double(F.off[2])};
    const std::vector<int> three(static_cast<std::size_t>(m_comm.size()), 3);
    std::vector<double> offsets;
    m_comm.allgather(mine, three, offsets);
    Level C;
    bool any = false;
    for (int d = 0; d < 3; ++d) {
      const auto du = static_cast<std::size_t>(d);
      const auto& faces = F.global_faces[du];
      const int gn = static_cast<int>(faces.size()) - 1;
      std::vector<unsigned char> rank_start(static_cast<std::size_t>(gn) + 1, 0);
      for (std::size_t r = 0; r < offsets.size(); r += 3) rank_start[static_cast<std::size_t>(offsets[r + du])] = 1;
      double lim = limit;
      if (m_bc[du][0] == PressureBc::periodic) {
        // Red-black colouring needs an even count around a periodic axis:
        // there every pair is merged, or none.
        const long long odd = F.n[du] % 2 != 0 ? 1 : 0;
        lim = m_comm.sum(odd) == 0 && gn >= 4 ? std::numeric_limits<double>::infinity() : -1.0;
      }
      const std::vector<int> starts = coarse_starts(faces, rank_start, lim);
      any = any || static_cast<int>(starts.size()) - 1 < gn;
      for (int q : starts) C.global_faces[du].push_back(faces[static_cast<std::size_t>(q)]);
      const auto lo = std::find(starts.begin(), starts.end(), F.off[du]);
      const auto hi = std::find(starts.begin(), starts.end(), F.off[du] + F.n[du]);
      C.off[du] = static_cast<int>(lo - starts.begin());
      C.n[du] = static_cast<int>(hi - lo);
      for (auto it = lo; it <= hi; ++it) C.first[du].push_back(*it - F.off[du]);
    }
    if (!any) break;
    const auto& cn = C.n;
    const auto& fi = C.first;
    C.fluid.assign(static_cast<std::size_t>(cn[0]) * cn[1] * cn[2], 0);
    for (int k = 0; k < cn[2]; ++k)
      for (int j = 0; j < cn[1]; ++j)
        for (int i = 0; i < cn[0]; ++i) {
          unsigned char any_fluid = 0;
          for (int c2 = fi[2][static_cast<std::size_t>(k)]; c2 < fi[2][static_cast<std::size_t>(k) + 1]; ++c2)
            for (int c1 = fi[1][static_cast<std::size_t>(j)]; c1 < fi[1][static_cast<std::size_t>(j) + 1]; ++c1)
              for (int c0 = fi[0][static_cast<std::size_t>(i)]; c0 < fi[0][static_cast<std::size_t>(i) + 1]; ++c0)
                any_fluid |= F.fluid[cell_id(F.n, c0, c1, c2)];
          C.fluid[cell_id(cn, i, j, k)] = any_fluid;
        }
    // Coarse face areas: the finer faces at the coarse cell's low face
    // along d, summed over the finer cells it spans along the other axes.
    for (int d = 0; d < 3; ++d) {
      const auto du = static_cast<std::size_t>(d);
      C.area[du] = Field3(cn[0], cn[1], cn[2], kG);
      const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
      const auto& f1 = fi[static_cast<std::size_t>(d1)];
      const auto& f2 = fi[static_cast<std::size_t>(d2)];
      for (int k = 0; k < cn[2] + (d == 2); ++k)
        for (int j = 0; j < cn[1] + (d == 1); ++j)
          for (int i = 0; i < cn[0] + (d == 0); ++i) {
            const int idx[3] = {i, j, k};
            double sum = 0.0;
            for (int q2 = f2[static_cast<std::size_t>(idx[d2])]; q2 < f2[static_cast<std::size_t>(idx[d2]) + 1]; ++q2)
              for (int q1 = f1[static_cast<std::size_t>(idx[d1])]; q1 < f1[static_cast<std::size_t>(idx[d1]) + 1]; ++q1) {
                int at[3];
                at[d] = fi[du][static_cast<std::size_t>(idx[d])];
                at[d1] = q1;
                at[d2] = q2;
                sum += F.area[du](at[0], at[1], at[2]);
              }
            C.area[du](i, j, k) = sum;
          }
    }
    // Prolongation weights: linear between the two nearest coarse centres
    // (physical coordinates; ghosts mirror the domain ends, as the ghost
    // values do); a cell carried over unmerged takes its coarse value.
    for (int d = 0; d < 3; ++d) {
      const auto du = static_cast<std::size_t>(d);
      const LocalAxis fa = make_local_axis(F.global_faces[du], F.off[du], F.n[du], kG);
      const LocalAxis ca = make_local_axis(C.global_faces[du], C.off[du], C.n[du], kG);
      for (int I = 0; I < cn[du]; ++I)
        for (int i = fi[du][static_cast<std::size_t>(I)]; i < fi[du][static_cast<std::size_t>(I) + 1]; ++i) {
          int other = I;
          double w = 1.0;
          if (fi[du][static_cast<std::size_t>(I) + 1] - fi[du][static_cast<std::size_t>(I)] == 2) {
            const double x = fa.centre(i), X = ca.centre(I);
            other = x < X ? I - 1 : I + 1;
            const double Xn = ca.centre(other);
            w = (Xn - x) / (Xn - X);
          }
          C.own[du].push_back(I);
          C.other[du].push_back(other);
          C.weight[du].push_back(w);
        }
    }
    m_levels.push_back(std::move(C));
    build_coefficients(m_levels.back());
  }

  if (m_settings.coarse_direct && !m_singular && m_levels.size() > 1) setup_coarse_direct();
}

MultigridPoisson::~MultigridPoisson() = default;

struct MultigridPoisson::CoarseDirect {
  std::array<int, 3> n{};                   // global cells of the coarsest level
  std::vector<int> counts;                  // cells per rank
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  std::vector<double> local, all;
  Eigen::VectorXd b, x;
  // Global cell index of each gathered value (rank order, then k, j, i).
  std::vector<int> order;
};

void MultigridPoisson::setup_coarse_direct() {
  const Level& C = m_levels.back();
  auto D = std::make_unique<CoarseDirect>();
  const int ranks = m_comm.size();
  for (int d = 0; d < 3; ++d) D->n[static_cast<std::size_t>(d)] = static_cast<int>(C.global_faces[static_cast<std::size_t>(d)].size()) - 1;
  // A periodic axis of fewer than 3 cells would couple a cell to itself.
  for (int d = 0; d < 3; ++d)
    if (m_bc[static_cast<std::size_t>(d)][0] == PressureBc::periodic && D->n[static_cast<std::size_t>(d)] < 3) {
      m_direct_failure = "a periodic axis of the coarsest level has fewer than 3 cells; the coarsest level is solved by Jacobi-CG";
      return;
    }
  std::vector<double> box = {double(C.off[0]), double(C.off[1]), double(C.off[2]), double(C.n[0]), double(C.n[1]), double(C.n[2])};
  std::vector<int> six(static_cast<std::size_t>(ranks), 6);
  std::vector<double> boxes;
  m_comm.allgather(box, six, boxes);
  // Per rank: its cell count, and the global index of each of its cells in
  // the order it sends them.
  D->counts.resize(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    int bx[6];
    for (int q = 0; q < 6; ++q) bx[q] = static_cast<int>(boxes[static_cast<std::size_t>(6 * r + q)]);
    D->counts[static_cast<std::size_t>(r)] = bx[3] * bx[4] * bx[5];
    for (int k = 0; k < bx[5]; ++k)
      for (int j = 0; j < bx[4]; ++j)
        for (int i = 0; i < bx[3]; ++i)
          D->order.push_back(bx[0] + i + D->n[0] * (bx[1] + j + D->n[1] * (bx[2] + k)));
  }
  const int N = D->n[0] * D->n[1] * D->n[2];
  if (static_cast<int>(D->order.size()) != N) throw std::logic_error("MultigridPoisson: coarse boxes do not tile the domain");
  // This rank's diagonal and low-face coefficients, gathered.
  std::vector<double> mine;
  for (int k = 0; k < C.n[2]; ++k)
    for (int j = 0; j < C.n[1]; ++j)
      for (int i = 0; i < C.n[0]; ++i) {
        mine.push_back(C.diag(i, j, k));
        for (int d = 0; d < 3; ++d) mine.push_back(C.coef[static_cast<std::size_t>(d)](i, j, k));
      }
  std::vector<int> four(D->counts);
  for (int& c : four) c *= 4;
  std::vector<double> all;
  m_comm.allgather(mine, four, all);
  // -A (symmetric positive definite): diagonal D, off-diagonal -a_f; a
  // solid cell (D = 0) becomes an identity row, its right-hand side is 0.
  std::vector<Eigen::Triplet<double>> t;
  const int stride[3] = {1, D->n[0], D->n[0] * D->n[1]};
  for (std::size_t q = 0; q < D->order.size(); ++q) {
    const int g = D->order[q];
    const double diag = all[4 * q];
    t.emplace_back(g, g, diag != 0.0 ? diag : 1.0);
    const int idx[3] = {g % D->n[0], (g / D->n[0]) % D->n[1], g / (D->n[0] * D->n[1])};
    for (int d = 0; d < 3; ++d) {
      const double a = all[4 * q + 1 + static_cast<std::size_t>(d)];
      if (a == 0.0) continue;
      int nb;
      if (idx[d] > 0) nb = g - stride[d];
      else if (m_bc[static_cast<std::size_t>(d)][0] == PressureBc::periodic) nb = g + (D->n[static_cast<std::size_t>(d)] - 1) * stride[d];
      else continue;  // domain boundary face (its coefficient is 0 anyway)
      t.emplace_back(g, nb, -a);
      t.emplace_back(nb, g, -a);
    }
  }
  Eigen::SparseMatrix<double> M(N, N);
  M.setFromTriplets(t.begin(), t.end());
  D->ldlt.compute(M);
  if (D->ldlt.info() != Eigen::Success) {
    m_direct_failure = "the sparse LDL^T factorisation of the coarsest level (" + std::to_string(N) +
                       " cells) failed (Eigen ComputationInfo " + std::to_string(static_cast<int>(D->ldlt.info())) +
                       "); the coarsest level is solved by Jacobi-CG";
    return;
  }
  D->b.resize(N);
  D->x.resize(N);
  m_direct = std::move(D);
}

void MultigridPoisson::coarse_solve_direct(Level& L) {
  CoarseDirect& D = *m_direct;
  D.local.clear();
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j) {
      const double* R = L.r.data() + L.r.index(0, j, k);
      D.local.insert(D.local.end(), R, R + L.n[0]);
    }
  m_comm.allgather(D.local, D.counts, D.all);
  // A p = r  <=>  (-A) p = -r.
  for (std::size_t q = 0; q < D.order.size(); ++q) D.b[D.order[q]] = -D.all[q];
  D.x = D.ldlt.solve(D.b);
  const auto& o = L.off;
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j) {
      double* P = L.p.data() + L.p.index(0, j, k);
      const int g0 = o[0] + D.n[0] * (o[1] + j + D.n[1] * (o[2] + k));
      for (int i = 0; i < L.n[0]; ++i) P[i] = D.x[g0 + i];
    }
  fill_ghosts(L, L.p);
}

void MultigridPoisson::build_coefficients(Level& L) {
  const auto& n = L.n;
  std::array<LocalAxis, 3> ax;
  for (int d = 0; d < 3; ++d) {
    const auto du = static_cast<std::size_t>(d);
    ax[du] = make_local_axis(L.global_faces[du], L.off[du], n[du], kG);
  }
  L.p = Field3(n[0], n[1], n[2], kG);
  L.r = Field3(n[0], n[1], n[2], kG);
  L.res = Field3(n[0], n[1], n[2], kG);
  L.diag = Field3(n[0], n[1], n[2], kG);
  L.inv_diag = Field3(n[0], n[1], n[2], kG);
  for (int d = 0; d < 3; ++d) {
    const auto du = static_cast<std::size_t>(d);
    L.coef[du] = Field3(n[0], n[1], n[2], kG);
    for (int k = 0; k < n[2] + (d == 2); ++k)
      for (int j = 0; j < n[1] + (d == 1); ++j)
        for (int i = 0; i < n[0] + (d == 0); ++i) {
          const int idx[3] = {i, j, k};
          const int a = idx[d];
          const bool low_bnd = a == 0 && m_physical[du][0];
          const bool high_bnd = a == n[du] && m_physical[du][1];
          const double A = L.area[du](i, j, k);
          if (low_bnd || high_bnd) {
            const int side = low_bnd ? 0 : 1;
            if (m_bc[du][static_cast<std::size_t>(side)] == PressureBc::dirichlet && A > 0.0) {
              const int cell = low_bnd ? a : a - 1;
              int ci[3] = {i, j, k};
              ci[d] = cell;
              L.diag(ci[0], ci[1], ci[2]) += A / (0.5 * ax[du].width(cell));
            }
            L.coef[du](i, j, k) = 0.0;
          } else {
            L.coef[du](i, j, k) = A / ax[du].centre_distance(a);
          }
        }
  }
  L.fluid_cells = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        double D = L.diag(i, j, k);
        D += L.coef[0](i, j, k) + L.coef[0](i + 1, j, k) + L.coef[1](i, j, k) + L.coef[1](i, j + 1, k) +
             L.coef[2](i, j, k) + L.coef[2](i, j, k + 1);
        const bool fl = L.fluid[cell_id(n, i, j, k)] != 0;
        L.diag(i, j, k) = fl ? D : 0.0;
        L.inv_diag(i, j, k) = (fl && D > 0.0) ? 1.0 / D : 0.0;
        if (fl) ++L.fluid_cells;
      }
  // Separable when every owned cell is fluid and every face is open (the
  // face areas equal the products of widths).
  bool sep = L.fluid_cells == 1LL * n[0] * n[1] * n[2];
  for (int d = 0; d < 3 && sep; ++d) {
    const auto du = static_cast<std::size_t>(d);
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    for (int k = 0; k < n[2] + (d == 2) && sep; ++k)
      for (int j = 0; j < n[1] + (d == 1) && sep; ++j)
        for (int i = 0; i < n[0] + (d == 0); ++i) {
          const int idx[3] = {i, j, k};
          const double full = ax[static_cast<std::size_t>(d1)].width(idx[d1]) * ax[static_cast<std::size_t>(d2)].width(idx[d2]);
          if (std::fabs(L.area[du](i, j, k) - full) > 1e-12 * full) { sep = false; break; }
        }
  }
  L.separable = sep;
  for (int d = 0; d < 3; ++d) {
    const auto du = static_cast<std::size_t>(d);
    L.w[du].assign(static_cast<std::size_t>(n[du] + 2), 0.0);
    L.gi[du].assign(static_cast<std::size_t>(n[du] + 2), 0.0);
    for (int i = -1; i <= n[du]; ++i) L.w[du][static_cast<std::size_t>(i + 1)] = ax[du].width(i);
    for (int i = 0; i <= n[du]; ++i) {
      const bool bnd = (i == 0 && m_physical[du][0]) || (i == n[du] && m_physical[du][1]);
      L.gi[du][static_cast<std::size_t>(i + 1)] = bnd ? 0.0 : 1.0 / ax[du].centre_distance(i);
    }
  }
}

void MultigridPoisson::fill_ghosts(Level& L, Field3& f) {
  Field3* fs[1] = {&f};
  for (int d = 0; d < 3; ++d) {
    m_comm.exchange(fs, d);
    const auto du = static_cast<std::size_t>(d);
    for (int s = 0; s < 2; ++s) {
      if (!m_physical[du][static_cast<std::size_t>(s)]) continue;
      const double sign = m_bc[du][static_cast<std::size_t>(s)] == PressureBc::dirichlet ? -1.0 : 1.0;
      const int gi = s == 0 ? -1 : L.n[du];
      const int ii = s == 0 ? 0 : L.n[du] - 1;
      // Ghost layer = sign x the adjacent owned layer, over the whole plane
      // (ghosts of the other axes included); rows along x where the plane
      // contains x.
      if (d == 0) {
        for (int k = -kG; k <= L.n[2] + kG - 1; ++k)
          for (int j = -kG; j <= L.n[1] + kG - 1; ++j) {
            double* row = f.data() + f.index(0, j, k);
            row[gi] = sign * row[ii];
          }
      } else {
        const int other = d == 1 ? 2 : 1;
        const int len = L.n[0] + 2 * kG;
        for (int b = -kG; b <= L.n[static_cast<std::size_t>(other)] + kG - 1; ++b) {
          double* dst = f.data() + (d == 1 ? f.index(-kG, gi, b) : f.index(-kG, b, gi));
          const double* src = f.data() + (d == 1 ? f.index(-kG, ii, b) : f.index(-kG, b, ii));
          for (int i = 0; i < len; ++i) dst[i] = sign * src[i];
        }
      }
    }
  }
}

void MultigridPoisson::apply_level(const Level& L, const Field3& p, Field3& out) {
  if (L.separable) apply_impl<true, false>(L, p, out);
  else apply_impl<false, false>(L, p, out);
}

// out = A p on owned cells; with kResidual, out = r - A p on fluid cells (0 in
// solid cells) and the return value is the local sum of out^2 (the fluid
// 2-norm squared, since solid cells hold 0).
template <bool kSep, bool kResidual, bool kStore>
double MultigridPoisson::apply_row(const Level& L, const double* P, double* O, int j, int k) {
  const auto& n = L.n;
  const Row<Level> row(L, j, k);
  const auto [sy, sz, b, cx, cy, cz, D, iD, R, wx, gx, wy, wz, gy0, gy1, gz0, gz1, ayz] = row;
  P += b;
  if constexpr (kStore) O += b;
  double sum = 0.0;
  for (int i = 0; i < n[0]; ++i) {
    double ap;
    if constexpr (kSep) {
      ap = ayz * (gx[i] * P[i - 1] + gx[i + 1] * P[i + 1]) +
           wx[i] * (wz * (gy0 * P[i - sy] + gy1 * P[i + sy]) + wy * (gz0 * P[i - sz] + gz1 * P[i + sz])) - D[i] * P[i];
    } else {
      ap = cx[i] * P[i - 1] + cx[i + 1] * P[i + 1] + cy[i] * P[i - sy] + cy[i + sy] * P[i + sy] + cz[i] * P[i - sz] +
           cz[i + sz] * P[i + sz] - D[i] * P[i];
    }
    if constexpr (kResidual) {
      const double v = iD[i] != 0.0 ? R[i] - ap : 0.0;
      if constexpr (kStore) O[i] = v;
      sum += v * v;
    } else {
      O[i] = ap;
    }
  }
  return sum;
}

template <bool kSep, bool kResidual>
double MultigridPoisson::apply_impl(const Level& L, const Field3& p, Field3& out) {
  double sum = 0.0;
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j) sum += apply_row<kSep, kResidual>(L, p.data(), out.data(), j, k);
  return sum;
}

void MultigridPoisson::apply(const Field3& p, Field3& out) const { apply_level(m_levels[0], p, out); }

template <bool kSep>
void MultigridPoisson::relax_row(const Level& L, double* P, int j, int k, int colour, bool from_zero) {
  const auto& n = L.n;
  const Row<Level> row(L, j, k);
  const auto [sy, sz, b, cx, cy, cz, D, iD, R, wx, gx, wy, wz, gy0, gy1, gz0, gz1, ayz] = row;
  (void)D;
  P += b;
  const int parity = (L.off[0] + L.off[1] + j + L.off[2] + k + colour) & 1;
  const double omega = L.omega;
  if (from_zero) {
    // From p = 0 the first colour's neighbours are all zero: p need not be
    // cleared, and the second colour reads only the first (its six
    // neighbours have the other parity).
    for (int i = parity; i < n[0]; i += 2) P[i] = omega * ((0.0 - R[i]) * iD[i]);
    return;
  }
  for (int i = parity; i < n[0]; i += 2) {
    double nb;
    if constexpr (kSep) {
      nb = ayz * (gx[i] * P[i - 1] + gx[i + 1] * P[i + 1]) +
           wx[i] * (wz * (gy0 * P[i - sy] + gy1 * P[i + sy]) + wy * (gz0 * P[i - sz] + gz1 * P[i + sz]));
    } else {
      nb = cx[i] * P[i - 1] + cx[i + 1] * P[i + 1] + cy[i] * P[i - sy] + cy[i + sy] * P[i + sy] + cz[i] * P[i - sz] +
           cz[i + sz] * P[i + sz];
    }
    if (omega == 1.0) P[i] = (nb - R[i]) * iD[i];
    else P[i] += omega * ((nb - R[i]) * iD[i] - P[i]);
  }
}

bool MultigridPoisson::can_fuse() const {
  // Ghosts along x and z are read only through zero coefficients where
  // those faces are physical; a halo there (a neighbour rank, or a periodic
  // wrap) would have to be refreshed between the colours.
  return m_settings.fused_smoother && m_physical[0][0] && m_physical[0][1] && m_physical[2][0] && m_physical[2][1];
}

double MultigridPoisson::smooth(Level& L, int sweeps, const SmoothOptions& options) {
  if (sweeps <= 0) return options.leave_residual ? residual(L, L.p, L.res) : 0.0;
  if (can_fuse()) {
    double sum = 0.0;
    for (int s = 0; s < sweeps; ++s) {
      // The first sweep starts where the caller said (and measures), the
      // last leaves the residual.
      const SmoothOptions sweep{.from_zero = options.from_zero && s == 0,
                                .leave_residual = options.leave_residual && s + 1 == sweeps,
                                .initial_sums = s == 0 ? options.initial_sums : nullptr};
      sum = L.separable ? smooth_fused<true>(L, sweep) : smooth_fused<false>(L, sweep);
    }
    return sum;
  }
  if (options.initial_sums != nullptr) throw std::logic_error("MultigridPoisson::smooth: initial norms need the fused pass");
  if (L.separable) smooth_two_pass<true>(L, sweeps, options.from_zero);
  else smooth_two_pass<false>(L, sweeps, options.from_zero);
  return options.leave_residual ? residual(L, L.p, L.res) : 0.0;
}

template <bool kSep>
void MultigridPoisson::smooth_two_pass(Level& L, int sweeps, bool from_zero) {
  for (int s = 0; s < sweeps; ++s)
    for (int colour = 0; colour < 2; ++colour) {
      const bool colour_from_zero = from_zero && s == 0 && colour == 0;
      for (int k = 0; k < L.n[2]; ++k)
        for (int j = 0; j < L.n[1]; ++j) relax_row<kSep>(L, L.p.data(), j, k, colour, colour_from_zero);
      fill_ghosts(L, L.p);
    }
}

// One red-black sweep as a single pass along z. Step m relaxes the red cells
// of plane m, then the black cells of plane m - 1 (their red neighbours in
// planes m - 2 .. m are new, as in the two-pass sweep, and the red cells of
// plane m read only black cells not yet relaxed), then, when asked, the
// residual of plane m - 2 (every neighbour final). Each cell gets the same
// update from the same values as in the two-pass sweep (cells of one colour
// are independent), so the result is bitwise the same; the planes in flight
// stay in cache, so the level is read once instead of twice. A row beside a
// y halo reads red values of the neighbour rank: its black cells wait until
// the pass ends and the halo is exchanged, and so do the residual rows next
// to them.
template <bool kSep>
double MultigridPoisson::smooth_fused(Level& L, const SmoothOptions& options) {
  const bool with_residual = options.leave_residual;
  double* initial = options.initial_sums;
  const int ny = L.n[1], nz = L.n[2];
  const bool halo_lo = !m_physical[1][0], halo_hi = !m_physical[1][1];
  auto late_black = [&](int j) { return (halo_lo && j == 0) || (halo_hi && j == ny - 1); };
  auto late_residual = [&](int j) {
    return late_black(j) || (j > 0 && late_black(j - 1)) || (j + 1 < ny && late_black(j + 1));
  };
  double* P = L.p.data();
  double* O = L.res.data();
  double sum = 0.0;
  // Plane q of the guess the pass starts from, read before red(q - 1)
  // changes plane q - 1: sum of rhs^2 and of the residual^2 (not stored).
  auto measure = [&](int q) {
    for (int j = 0; j < ny; ++j) {
      initial[0] += fluid_row_sq(L, L.r, j, q);
      initial[1] += apply_row<kSep, true, false>(L, P, nullptr, j, q);
    }
  };
  for (int m = 0; m < nz + 2; ++m) {
    if (initial != nullptr) {
      if (m == 0) measure(0);
      if (m + 1 < nz) measure(m + 1);
    }
    if (m < nz)
      for (int j = 0; j < ny; ++j) relax_row<kSep>(L, P, j, m, 0, options.from_zero);
    if (m >= 1 && m - 1 < nz)
      for (int j = 0; j < ny; ++j)
        if (!late_black(j)) relax_row<kSep>(L, P, j, m - 1, 1, false);
    if (with_residual && m >= 2)
      for (int j = 0; j < ny; ++j)
        if (!late_residual(j)) sum += apply_row<kSep, true>(L, P, O, j, m - 2);
  }
  fill_ghosts(L, L.p);
  if (!halo_lo && !halo_hi) return sum;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      if (late_black(j)) relax_row<kSep>(L, P, j, k, 1, false);
  fill_ghosts(L, L.p);
  if (with_residual)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        if (late_residual(j)) sum += apply_row<kSep, true>(L, P, O, j, k);
  return sum;
}

double MultigridPoisson::residual(const Level& L, const Field3& p, Field3& out) {
  return L.separable ? apply_impl<true, true>(L, p, out) : apply_impl<false, true>(L, p, out);
}

double MultigridPoisson::fluid_row_sq(const Level& L, const Field3& f, int j, int k) {
  const std::size_t b = f.index(0, j, k);
  const double* F = f.data() + b;
  const double* iD = L.inv_diag.data() + b;
  double s = 0.0;
  for (int i = 0; i < L.n[0]; ++i) s += iD[i] != 0.0 ? F[i] * F[i] : 0.0;
  return s;
}

double MultigridPoisson::fluid_norm(const Level& L, const Field3& f) const {
  double s = 0.0;
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j) s += fluid_row_sq(L, f, j, k);
  return std::sqrt(m_comm.sum(s));
}

void MultigridPoisson::remove_mean(Level& L, Field3& f) {
  double s = 0.0;
  const auto& n = L.n;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) {
      const std::size_t b = f.index(0, j, k);
      const double* F = f.data() + b;
      const double* iD = L.inv_diag.data() + b;
      for (int i = 0; i < n[0]; ++i) s += iD[i] != 0.0 ? F[i] : 0.0;
    }
  s = m_comm.sum(s);
  const long long c = m_comm.sum(L.fluid_cells);
  if (c == 0) return;
  const double mean = s / static_cast<double>(c);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) {
      const std::size_t b = f.index(0, j, k);
      double* F = f.data() + b;
      const double* iD = L.inv_diag.data() + b;
      for (int i = 0; i < n[0]; ++i)
        if (iD[i] != 0.0) F[i] -= mean;
    }
}

double MultigridPoisson::owned_dot(const Level& L, const Field3& a, const Field3& b) const {
  double s = 0.0;
  const double* A = a.data();
  const double* B = b.data();
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j) {
      const std::size_t b0 = a.index(0, j, k);
      for (int i = 0; i < L.n[0]; ++i) s += A[b0 + static_cast<std::size_t>(i)] * B[b0 + static_cast<std::size_t>(i)];
    }
  return m_comm.sum(s);
}

// Preconditioned conjugate gradients on level L's layout, the one CG of the
// solver: the outer iteration (A, one V-cycle as the preconditioner,
// flexible beta) and the coarsest level's solve (-A, Jacobi, classical beta)
// differ only in `steps`:
//   steps.apply(d, q)          q = the operator applied to d (fills d's ghosts)
//   steps.precondition(v)      v.z = the preconditioner applied to v.r
//   steps.breakdown(dq, rz)    stop before the update: (d, q) or (r, z) unusable
//   steps.converged(rr)        stop after the update; rr = ||r||^2 over all ranks
// Enters with v.x the initial guess and v.r its residual (0 in solid cells);
// leaves the solution in v.x. Stops once `options.max_iterations`
// preconditioner applications have run. With a flexible preconditioner,
// beta = (z_new, r_new - r_old) / (z_old, r_old), with r_new - r_old =
// -alpha q (Polak-Ribiere, so the non-symmetric V(1,2) cycle is a valid
// preconditioner); otherwise beta = (z_new, r_new) / (z_old, r_old).
template <class Steps>
int MultigridPoisson::pcg(const Level& L, Krylov& v, const CgOptions& options, Steps&& steps) {
  const auto& n = L.n;
  auto owned = [&](auto&& fn) {
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j) {
        const std::size_t b0 = v.x.index(0, j, k);
        for (int i = 0; i < n[0]; ++i) fn(b0 + static_cast<std::size_t>(i));
      }
  };
  int applications = 1;
  steps.precondition(v);
  v.d.raw() = v.z.raw();
  double rz = owned_dot(L, v.r, v.z);
  while (true) {
    steps.apply(v.d, v.q);
    const double dq = owned_dot(L, v.d, v.q);
    if (steps.breakdown(dq, rz)) break;
    const double alpha = rz / dq;
    double* X = v.x.data();
    double* R = v.r.data();
    const double* D = v.d.data();
    const double* Q = v.q.data();
    const double* iD = L.inv_diag.data();
    double rr = 0.0;
    owned([&](std::size_t q) {
      X[q] += alpha * D[q];
      R[q] = iD[q] != 0.0 ? R[q] - alpha * Q[q] : 0.0;
      rr += R[q] * R[q];
    });
    if (steps.converged(m_comm.sum(rr)) || applications >= options.max_iterations) break;
    steps.precondition(v);
    ++applications;
    const double* Z = v.z.data();
    double beta;
    if (options.flexible) {
      double zq = 0.0, rz_new = 0.0;
      owned([&](std::size_t q) {
        zq += Z[q] * Q[q];
        rz_new += Z[q] * R[q];
      });
      double both[2] = {zq, rz_new};
      m_comm.sum_in_place(both);
      beta = -alpha * both[0] / rz;
      rz = both[1];
    } else {
      const double rz_new = owned_dot(L, v.r, v.z);
      beta = rz_new / rz;
      rz = rz_new;
    }
    double* Dw = v.d.data();
    owned([&](std::size_t q) { Dw[q] = Z[q] + beta * Dw[q]; });
  }
  return applications;
}

void MultigridPoisson::coarse_solve(Level& L) {
  if (m_direct) {
    coarse_solve_direct(L);
    return;
  }
  // Jacobi-preconditioned CG on A p = r (A is negative semi-definite: solve
  // -A p = -r, from p = 0).
  const auto& n = L.n;
  if (m_singular) remove_mean(L, L.r);
  Krylov& v = m_coarse_cg;
  if (v.x.size() != L.p.size())
    for (Field3* f : {&v.x, &v.r, &v.z, &v.d, &v.q}) *f = Field3(n[0], n[1], n[2], kG);
  v.x.fill(0.0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) v.r(i, j, k) = L.inv_diag(i, j, k) != 0.0 ? -L.r(i, j, k) : 0.0;
  const double r0 = std::sqrt(owned_dot(L, v.r, v.r));
  if (r0 > 0.0 && m_settings.coarse_max_iterations > 0) {
    struct {
      MultigridPoisson& mg;
      Level& L;
      double stop_norm;
      void apply(Field3& d, Field3& q) {
        mg.fill_ghosts(L, d);
        apply_level(L, d, q);
        for (double& x : q.raw()) x = -x;
      }
      void precondition(Krylov& w) const {
        for (int k = 0; k < L.n[2]; ++k)
          for (int j = 0; j < L.n[1]; ++j)
            for (int i = 0; i < L.n[0]; ++i) w.z(i, j, k) = w.r(i, j, k) * L.inv_diag(i, j, k);
      }
      // -A is positive semi-definite: (d, -A d) <= 0 ends the iteration.
      static bool breakdown(double dq, double) { return dq <= 0.0; }
      bool converged(double rr) const { return std::sqrt(rr) <= stop_norm; }
    } steps{*this, L, m_settings.coarse_rel_tol * r0};
    pcg(L, v, {.max_iterations = m_settings.coarse_max_iterations, .flexible = false}, steps);
  }
  if (m_singular) remove_mean(L, v.x);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) L.p(i, j, k) = v.x(i, j, k);
  fill_ghosts(L, L.p);
}

double MultigridPoisson::vcycle(int l, const CycleOptions& options) {
  Level& L = m_levels[static_cast<std::size_t>(l)];
  if (l + 1 == static_cast<int>(m_levels.size())) {
    coarse_solve(L);
    return options.leave_residual ? residual(L, L.p, L.res) : 0.0;
  }
  // The residual to restrict: after pre-smoothing, or without it the
  // right-hand side itself (from p = 0) or the one the caller left in L.res.
  // zero_guess: L.p is still taken as 0 (no pre-smoothing from zero).
  bool zero_guess = options.start == CycleStart::zero;
  const Field3* res = &L.res;
  if (m_settings.pre_sweeps > 0 && options.start != CycleStart::presmoothed) {
    smooth(L, m_settings.pre_sweeps, {.from_zero = zero_guess, .leave_residual = true});
    zero_guess = false;
  } else if (zero_guess) {
    res = &L.r;
  }
  Level& C = m_levels[static_cast<std::size_t>(l + 1)];
  const auto& fx = C.first[0];
  const auto& fy = C.first[1];
  const auto& fz = C.first[2];
  // Summed restriction, row by row: the finer rows of a coarse row summed
  // over y and z into one row, then its cells along x.
  m_restrict_row.resize(static_cast<std::size_t>(L.n[0]));
  double* srow = m_restrict_row.data();
  for (int K = 0; K < C.n[2]; ++K)
    for (int J = 0; J < C.n[1]; ++J) {
      bool first_row = true;
      for (int k = fz[static_cast<std::size_t>(K)]; k < fz[static_cast<std::size_t>(K) + 1]; ++k)
        for (int j = fy[static_cast<std::size_t>(J)]; j < fy[static_cast<std::size_t>(J) + 1]; ++j) {
          const double* F = res->data() + res->index(0, j, k);
          if (first_row) std::copy(F, F + L.n[0], srow);
          else
            for (int i = 0; i < L.n[0]; ++i) srow[i] += F[i];
          first_row = false;
        }
      double* Cr = C.r.data() + C.r.index(0, J, K);
      const double* CiD = C.inv_diag.data() + C.inv_diag.index(0, J, K);
      for (int I = 0; I < C.n[0]; ++I) {
        const int i0 = fx[static_cast<std::size_t>(I)];
        const double sum = srow[i0] + (fx[static_cast<std::size_t>(I) + 1] - i0 == 2 ? srow[i0 + 1] : 0.0);
        Cr[I] = CiD[I] != 0.0 ? sum : 0.0;
      }
    }
  vcycle(l + 1, {.start = CycleStart::zero});
  m_prolong_row.resize(static_cast<std::size_t>(C.n[0]) + 2);
  fill_ghosts(C, C.p);
  // Prolongation, row by row: the four coarse rows a finer row reads are
  // fixed by (j, k); they are combined into one coarse row t (ghosts
  // included), then interpolated along x. Solid cells take no correction (a
  // select on the diagonal).
  const int* ox = C.own[0].data();
  const int* px = C.other[0].data();
  const double* wx = C.weight[0].data();
  for (int k = 0; k < L.n[2]; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const int K0 = C.own[2][ku], K1 = C.other[2][ku];
    const double wk = C.weight[2][ku], ck = 1.0 - wk;
    for (int j = 0; j < L.n[1]; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const int J0 = C.own[1][ju], J1 = C.other[1][ju];
      const double wj = C.weight[1][ju], cj = 1.0 - wj;
      const double* a00 = C.p.data() + C.p.index(0, J0, K0);
      const double* a10 = C.p.data() + C.p.index(0, J1, K0);
      const double* a01 = C.p.data() + C.p.index(0, J0, K1);
      const double* a11 = C.p.data() + C.p.index(0, J1, K1);
      double* P = L.p.data() + L.p.index(0, j, k);
      const double* iD = L.inv_diag.data() + L.inv_diag.index(0, j, k);
      double* t = m_prolong_row.data() + 1;
      if (ck != 0.0) {
#pragma GCC ivdep
        for (int I = -1; I <= C.n[0]; ++I) t[I] = wk * (wj * a00[I] + cj * a10[I]) + ck * (wj * a01[I] + cj * a11[I]);
      } else {
#pragma GCC ivdep
        for (int I = -1; I <= C.n[0]; ++I) t[I] = wj * a00[I] + cj * a10[I];
      }
      // From a zero guess (no pre-smoothing) the correction is the value.
      if (zero_guess) {
#pragma GCC ivdep
        for (int i = 0; i < L.n[0]; ++i) P[i] = iD[i] != 0.0 ? wx[i] * t[ox[i]] + (1.0 - wx[i]) * t[px[i]] : 0.0;
      } else {
#pragma GCC ivdep
        for (int i = 0; i < L.n[0]; ++i) P[i] += iD[i] != 0.0 ? wx[i] * t[ox[i]] + (1.0 - wx[i]) * t[px[i]] : 0.0;
      }
    }
  }
  fill_ghosts(L, L.p);
  const int post = l > 0 && m_settings.coarse_post_sweeps > 0 ? m_settings.coarse_post_sweeps : m_settings.post_sweeps;
  return smooth(L, post, {.leave_residual = options.leave_residual});
}

PoissonResult MultigridPoisson::solve(Field3& p, const Field3& rhs, double rel_tol, int max_cycles) {
  Level& L = m_levels[0];
  if (p.ghost() != kG || rhs.ghost() != kG || p.size() != L.p.size() || rhs.size() != L.r.size())
    throw std::invalid_argument("MultigridPoisson::solve: p and rhs need the block's shape with ghost width 1");
  // Same layout as the level arrays: the right-hand side is copied, p's
  // storage is swapped in (and back out on return). Solid cells hold zeros
  // in both (the operator never writes them).
  L.r.raw() = rhs.raw();
  std::swap(L.p.raw(), p.raw());
  if (m_singular) remove_mean(L, L.r);
  fill_ghosts(L, L.p);
  PoissonResult out;
  // Stationary cycles with the fused pass: the first pre-smoothing also
  // measures ||rhs|| and the initial residual (two passes fewer); the same
  // iterates as checking first, except that a guess already within the
  // tolerance is returned pre-smoothed.
  const bool measure_in_pass = !m_settings.krylov && m_settings.pre_sweeps > 0 && can_fuse();
  double bnorm = 1.0, local = 0.0;
  bool presmoothed = false;
  if (measure_in_pass) {
    double sums[2] = {0.0, 0.0};
    local = smooth(L, m_settings.pre_sweeps, {.leave_residual = true, .initial_sums = sums});
    m_comm.sum_in_place(sums);
    bnorm = std::sqrt(sums[0]);
    if (bnorm != 0.0) {
      // A warm start already within the tolerance takes no cycle: the loop
      // below reports the pre-smoothed residual and stops.
      presmoothed = std::sqrt(sums[1]) / bnorm > rel_tol && max_cycles > 0;
      if (!presmoothed) max_cycles = 0;
    }
  } else {
    bnorm = fluid_norm(L, L.r);
  }
  if (bnorm == 0.0) {
    L.p.fill(0.0);
  } else if (m_settings.krylov) {
    krylov(bnorm, rel_tol, max_cycles, out);
  } else {
    // Each cycle leaves its residual in L.res (the next cycle's, when it has
    // no pre-smoothing) with its norm from the last smoothing pass.
    if (!measure_in_pass) local = residual(L, L.p, L.res);
    for (;;) {
      if (!presmoothed) {
        out.rel_residual = std::sqrt(m_comm.sum(local)) / bnorm;
        if (out.rel_residual <= rel_tol || out.cycles >= max_cycles) break;
      }
      local = vcycle(0, {.start = presmoothed ? CycleStart::presmoothed : CycleStart::guess_with_residual,
                         .leave_residual = true});
      presmoothed = false;
      ++out.cycles;
    }
  }
  if (m_singular && bnorm != 0.0) {
    remove_mean(L, L.p);
    fill_ghosts(L, L.p);
  }
  out.converged = out.rel_residual <= rel_tol;
  std::swap(L.p.raw(), p.raw());
  return out;
}

// Flexible CG around one V-cycle (pcg). A and the cycle are both negative
// definite, which leaves the CG coefficients unchanged. Enters with L.p = x0
// (ghosts filled) and L.r = b; leaves x in L.p.
void MultigridPoisson::krylov(double bnorm, double rel_tol, int max_cycles, PoissonResult& out) {
  Level& L = m_levels[0];
  Krylov& K = m_krylov;
  if (K.x.size() != L.p.size()) {
    for (Field3* f : {&K.x, &K.r, &K.z, &K.d, &K.q}) *f = Field3(L.n[0], L.n[1], L.n[2], kG);
  }
  // The level-0 arrays and the CG vectors share one layout: storage is
  // swapped, not copied (x takes the initial guess, ghosts filled).
  std::swap(K.x.raw(), L.p.raw());
  // r = b - A x (L.r holds b until the first preconditioning; 0 in solid cells).
  out.rel_residual = std::sqrt(m_comm.sum(residual(L, K.x, K.r))) / bnorm;
  if (out.rel_residual > rel_tol && max_cycles > 0) {
    struct {
      MultigridPoisson& mg;
      Level& L;
      double bnorm, rel_tol;
      PoissonResult& out;
      void apply(Field3& d, Field3& q) {
        mg.fill_ghosts(L, d);
        apply_level(L, d, q);
      }
      // z = M r: one V-cycle from zero on the right-hand side r. The cycle
      // only reads level 0's right-hand side, so r is lent to it.
      void precondition(Krylov& v) {
        std::swap(L.r.raw(), v.r.raw());
        mg.vcycle(0, {.start = CycleStart::zero});
        if (mg.m_singular) mg.remove_mean(L, L.p);
        std::swap(L.r.raw(), v.r.raw());
        std::swap(v.z.raw(), L.p.raw());
      }
      static bool breakdown(double dq, double rz) { return dq == 0.0 || rz == 0.0; }
      bool converged(double rr) {
        out.rel_residual = std::sqrt(rr) / bnorm;
        return out.rel_residual <= rel_tol;
      }
    } steps{*this, L, bnorm, rel_tol, out};
    out.cycles = pcg(L, K, {.max_iterations = max_cycles, .flexible = true}, steps);
  }
  std::swap(L.p.raw(), K.x.raw());
  fill_ghosts(L, L.p);
}

}  // namespace pilcfd::cfd
