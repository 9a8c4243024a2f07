// Participation factors and the naming rules: see fdm/trim/modes.hpp.
#include "fdm/trim/modes.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>

#include "pilcfd/common/units.hpp"

namespace pilcfd::fdm {

namespace {

enum State { u, v, w, p, q, r, phi, theta, psi };

// A rate and its angle are one motion: u v w p q r.
std::array<double, 6> motions(const std::array<double, 9>& s) {
  return {s[u], s[v], s[w], s[p] + s[phi], s[q] + s[theta], s[r] + s[psi]};
}

std::string mode_name(const Mode& m, bool hover) {
  const std::complex<double> e = m.eigenvalue;
  const std::array<double, 9>& s = m.shares;
  const std::array<double, 6> mo = motions(s);
  if (std::abs(e) < 1e-3) return s[psi] >= 0.5 ? "heading (neutral)" : "neutral";
  if (std::abs(e.imag()) > 1e-3) {
    if (m.longitudinal_share >= m.lateral_share) {
      if (mo[u] + mo[q] >= mo[w]) return hover ? "longitudinal hover oscillation (phugoid-like)" : "phugoid";
      return "short-period pitch";
    }
    if (hover) return "lateral hover oscillation";
    return mo[v] + mo[r] >= mo[p] ? "Dutch roll" : "lateral oscillation";
  }
  if (!hover && m.lateral_share >= 0.6 && std::abs(e.real()) < 0.3) return "spiral";
  // The dominant motion (the first of equal ones, in the order u v w p q r).
  const auto first = static_cast<int>(std::max_element(mo.begin(), mo.end()) - mo.begin());
  switch (first) {
    case w: return "heave subsidence";
    case p: return "roll subsidence";
    case q: return "pitch subsidence";
    case r: return "yaw subsidence";
    case u: return "speed subsidence";
    default: return "sideslip subsidence";
  }
}

}  // namespace

std::vector<Mode> identify_modes(const Eigen::Matrix<double, 9, 9>& a, double speed_kt) {
  const Eigen::EigenSolver<Eigen::Matrix<double, 9, 9>> es(a, true);
  const Eigen::Matrix<std::complex<double>, 9, 1> lambda = es.eigenvalues();
  const Eigen::Matrix<std::complex<double>, 9, 9> right = es.eigenvectors();
  const Eigen::Matrix<std::complex<double>, 9, 9> left = right.inverse();
  std::array<int, 9> order{};
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int k) {
    return lambda[i].real() != lambda[k].real() ? lambda[i].real() < lambda[k].real()
                                                : lambda[i].imag() < lambda[k].imag();
  });
  const bool hover = speed_kt < 15.0;
  std::vector<Mode> out;
  std::set<std::pair<long long, long long>> seen;  // a conjugate pair is one mode
  for (int i : order) {
    const std::complex<double> e = lambda[i];
    const std::pair<long long, long long> key{std::llround(e.real() * 1e6), std::llround(std::abs(e.imag()) * 1e6)};
    if (!seen.insert(key).second) continue;
    Mode m;
    m.eigenvalue = {e.real(), std::abs(e.imag())};
    double sum = 0.0;
    for (int k = 0; k < 9; ++k) {
      m.shares[static_cast<std::size_t>(k)] = std::abs(right(k, i) * left(i, k));
      sum += m.shares[static_cast<std::size_t>(k)];
    }
    for (double& s : m.shares) s /= std::max(sum, 1e-300);
    const auto& s = m.shares;
    m.longitudinal_share = s[u] + s[w] + s[q] + s[theta];
    m.lateral_share = 1.0 - m.longitudinal_share;
    std::array<int, 9> by_share{};
    std::iota(by_share.begin(), by_share.end(), 0);
    std::stable_sort(by_share.begin(), by_share.end(), [&](int x, int y) {
      return s[static_cast<std::size_t>(x)] > s[static_cast<std::size_t>(y)];
    });
    std::copy_n(by_share.begin(), 3, m.largest.begin());
    if (std::abs(e.imag()) > 1e-3) {
      m.period_s = 2.0 * units::pi / std::abs(e.imag());
      m.damping_ratio = -e.real() / std::abs(e);
    } else if (std::abs(e.real()) > 1e-6) {
      m.time_constant_s = -1.0 / e.real();
    }
    m.name = mode_name(m, hover);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace pilcfd::fdm
