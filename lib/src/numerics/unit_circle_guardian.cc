#include "adrcert/numerics/unit_circle_guardian.h"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "common/check.h"

namespace adrcert {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
// Below the smallest normal number a product may lose bits: an absolute floor on every radius.
constexpr double kTiny = 16.0 * std::numeric_limits<double>::min();
}  // namespace

bool ExcludesUnitCircle(const EnclosedMatrix& box, const std::vector<int>& blocks_in) {
  internal::CheckSquare(box.mid, "A");
  internal::CheckSizeOf(box.rad, box.mid.rows(), "A.rad", "A");
  if (!box.mid.allFinite() || !box.rad.allFinite()) return false;
  const Index n = box.rows();
  const std::vector<int> blocks =
      blocks_in.empty() ? std::vector<int>{static_cast<int>(n)} : blocks_in;
  {
    long total = 0;
    for (const int b : blocks) {
      if (b < 1) internal::Fail("blocks", std::to_string(b), "block sizes >= 1");
      total += b;
    }
    if (total != n)
      internal::Fail("blocks", "sizes summing to " + std::to_string(total),
                     "sizes summing to the matrix's " + std::to_string(n) + " rows");
  }
  // D⁻¹ A D with D powers of 2: exact for the midpoint; the radius is scaled alike and kept
  // an upper bound where the scaling underflows.
  VectorXd d;
  const MatrixXd A = Balance(box.mid, &d);
  const MatrixXd R =
      (d.cwiseInverse().asDiagonal() * box.rad * d.asDiagonal()).array() * kRadiusInflation + kTiny;
  const MatrixXd Aa = A.cwiseAbs();
  // Coordinates of a symmetric X: x_ij = X_ij, i ≤ j, with X = Σ x_ij E_ij, E_ii = e_i e_iᵀ and
  // E_ij = e_i e_jᵀ + e_j e_iᵀ. The column of E_kl: (A E_kl Aᵀ)_ij = A_ik A_jl + A_il A_jk
  // (k < l), A_ik A_jk (k = l).
  const Index m = n * (n + 1) / 2;
  auto index = [n](Index i, Index j) { return i * n - i * (i - 1) / 2 + (j - i); };
  MatrixXd M(m, m), Rm(m, m);
  for (Index i = 0; i < n; ++i)
    for (Index j = i; j < n; ++j) {
      const Index p = index(i, j);
      for (Index k = 0; k < n; ++k)
        for (Index l = k; l < n; ++l) {
          const Index q = index(k, l);
          double s, err, rad;
          if (k < l) {
            const double t1 = A(i, k) * A(j, l), t2 = A(i, l) * A(j, k);
            s = t1 + t2;
            err = RoundingGamma(2.0) * (std::abs(t1) + std::abs(t2));
            rad = Aa(i, k) * R(j, l) + R(i, k) * (Aa(j, l) + R(j, l)) + Aa(i, l) * R(j, k) +
                  R(i, l) * (Aa(j, k) + R(j, k));
          } else {
            s = A(i, k) * A(j, k);
            err = RoundingGamma(1.0) * std::abs(s);
            rad = Aa(i, k) * R(j, k) + R(i, k) * (Aa(j, k) + R(j, k));
          }
          if (p == q) {
            s -= 1.0;
            err += RoundingGamma(1.0) * std::abs(s);
          }
          M(p, q) = s;
          Rm(p, q) = (rad + err) * kRadiusInflation + kTiny;
        }
    }
  if (!M.allFinite() || !Rm.allFinite()) return false;
  // X ≈ M_c⁻¹, block diagonal over groups of coordinates: the coordinates (i, j) whose block
  // pair (b(i), b(j)) agrees form one group (A block diagonal makes M block diagonal so).
  std::vector<Index> block_of(static_cast<std::size_t>(n), 0);
  {
    Index at = 0, b = 0;
    for (const int size : blocks) {
      for (int k = 0; k < size && at < n; ++k) block_of[static_cast<std::size_t>(at++)] = b;
      ++b;
    }
  }
  std::vector<std::vector<Index>> groups;
  {
    std::map<std::pair<Index, Index>, std::size_t> id;
    for (Index i = 0; i < n; ++i)
      for (Index j = i; j < n; ++j) {
        const auto key =
            std::pair{block_of[static_cast<std::size_t>(i)], block_of[static_cast<std::size_t>(j)]};
        auto [it, fresh] = id.try_emplace(key, groups.size());
        if (fresh) groups.emplace_back();
        groups[it->second].push_back(index(i, j));
      }
  }
  // E = I − X M_c row group by row group, with |E_exact − E| ≤ γ_{k+2}|X_g||M_g| + u|E|.
  MatrixXd Eb(m, m);
  std::vector<MatrixXd> Xa(groups.size());
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const std::vector<Index>& g = groups[gi];
    const Index k = static_cast<Index>(g.size());
    MatrixXd Mg(k, k), rows(k, m);
    for (Index a = 0; a < k; ++a) {
      rows.row(a) = M.row(g[static_cast<std::size_t>(a)]);
      for (Index b = 0; b < k; ++b)
        Mg(a, b) = M(g[static_cast<std::size_t>(a)], g[static_cast<std::size_t>(b)]);
    }
    const MatrixXd X = Mg.partialPivLu().inverse();
    if (!X.allFinite()) return false;
    MatrixXd E = -X * rows;
    for (Index a = 0; a < k; ++a) E(a, g[static_cast<std::size_t>(a)]) += 1.0;
    Xa[gi] = X.cwiseAbs();
    const MatrixXd bound =
        (E.cwiseAbs() * (1.0 + RoundingGamma(1.0)) +
         RoundingGamma(static_cast<double>(k) + 2.0) * (Xa[gi] * rows.cwiseAbs())) *
        (1.0 + RoundingGamma(static_cast<double>(k) + 4.0));
    for (Index a = 0; a < k; ++a) Eb.row(g[static_cast<std::size_t>(a)]) = bound.row(a);
  }
  if (!Eb.allFinite()) return false;
  // G = Eb + |X| R_m ≥ |I − X M′| for every M′ of the box; G v from matrix-vector products.
  const double g = RoundingGamma(static_cast<double>(m) + 8.0);
  const auto apply = [&](const VectorXd& v) {
    const VectorXd r = Rm * v;
    VectorXd w = Eb * v;
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
      const std::vector<Index>& grp = groups[gi];
      const Index k = static_cast<Index>(grp.size());
      VectorXd rg(k);
      for (Index a = 0; a < k; ++a) rg[a] = r[grp[static_cast<std::size_t>(a)]];
      const VectorXd xr = Xa[gi] * rg;
      for (Index a = 0; a < k; ++a) w[grp[static_cast<std::size_t>(a)]] += xr[a];
    }
    return VectorXd(((w * (1.0 + g)).array() + kTiny).matrix());
  };
  // A positive v with G v < v (then ρ(G) < 1): v = 1 first, then power iterates of G, which
  // approach its Perron vector. Collatz–Wielandt: min_i (Gv)_i / v_i ≤ ρ(G), so a minimum
  // ratio ≥ 1 ends the search.
  VectorXd v = VectorXd::Ones(m);
  for (int it = 0; it < 40; ++it) {
    const VectorXd w = apply(v);
    const VectorXd ratio = w.cwiseQuotient(v);
    if (!ratio.allFinite()) return false;
    if (ratio.maxCoeff() < 1.0) return true;
    if (ratio.minCoeff() >= 1.0) return false;
    const double top = w.maxCoeff();
    v = (w / top).array() + 1e-12;
  }
  return false;
}

}  // namespace adrcert
