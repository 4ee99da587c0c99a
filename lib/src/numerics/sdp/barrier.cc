#include "barrier.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <type_traits>
#include <vector>

#include "numerics/damped_newton.h"
#include "numerics/logdet_derivatives.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// The lower triangle of (X + Xᵀ)/2, column after column (entry (i, j), i ≥ j): F_b(y) is
// symmetric, so its assembly needs these N(N + 1)/2 of its N² entries. For an exactly
// symmetric X (every block here) the entries are X's own.
void LowerTriangle(const MatrixXd& X, VectorXd& v) {
  const Eigen::Index n = X.rows();
  v.resize(n * (n + 1) / 2);
  Eigen::Index r = 0;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j; i < n; ++i) v[r++] = 0.5 * (X(i, j) + X(j, i));
}

// X ← the symmetric matrix whose lower triangle is v (LowerTriangle's order).
void FromLowerTriangle(const VectorXd& v, Eigen::Index n, MatrixXd& X) {
  X.resize(n, n);
  Eigen::Index r = 0;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j; i < n; ++i) X(i, j) = X(j, i) = v[r++];
}

// A low-rank block's terms in one array, variable after variable in its support's order:
// the terms of support[a] are begin[a] … begin[a + 1] − 1, and owner[c] is the support position
// of term c's variable (the Hessian's inner loop then runs over one array).
struct FlatTerms {
  std::vector<int> x, y, owner, begin;
  std::vector<double> coef;
};

// The buffers of one path: the stacked Fk, the per-block work of Barrier, Derivatives,
// HessianRoot and ExactLineStep, and the Newton systems'. Owned by the solver
// (BarrierSdpSolver::Workspace) and kept from one path to the next: an SDP's sizes repeat
// along a bisection or an α search, and a 250-variable path (n = 6) allocated ~11 MB afresh,
// whose first touches were ~20 % of its time on the development VM (~2800 page faults). The
// price: a solver keeps the buffers, each at the size the last SDP to use it gave it, until it
// is destroyed.
struct PathBuffers {
  std::vector<MatrixXd> stack, F, work, Zh, G, X;
  std::vector<MatrixXd> half;            // per block, column k F_bk's LowerTriangle
  std::vector<VectorXd> f0_half, lower;  // F_b0's lower triangle; an assembled one
  std::vector<MatrixXd> root_X, root_W;  // HessianRoot's per-block n × nK work
  // Per block, the variables that enter it (nonzero F_bk; low-rank blocks: with terms), and
  // for a dense block that not all variables enter, its stack of those F_bk alone with the
  // derivatives over them (scattered into g, H).
  std::vector<std::vector<Eigen::Index>> support;
  std::vector<MatrixXd> support_stack, support_H;
  std::vector<VectorXd> support_g;
  std::vector<FlatTerms> flat;  // a low-rank block's terms over its support
  std::vector<MatrixXd> Gt;     // Gᵀ (G(i, j) = Gt(j, i) read along Gt's columns)
  VectorXd row;                 // Derivatives' per-row sums
  std::vector<VectorXd> diag, sub;
  std::vector<Eigen::Tridiagonalization<MatrixXd>> tridiag;
  VectorXd g, root_g, factored_at;
  MatrixXd H, root_J;
  std::vector<MatrixXd> factors;
  NewtonSystemWorkspace newton;  // the Newton systems' factorizations
  NewtonRootWorkspace root;      // the square-root route's scaled J and QR
  bool in_use = false;
};

// The solver's PathBuffers, or a set of its own when they are in use (a path inside a path's
// callback) or when there is no solver's (phase one's inner problem uses the same).
class PathBufferLease {
 public:
  explicit PathBufferLease(PathBuffers* preferred) {
    if (preferred == nullptr || preferred->in_use) {
      own_ = std::make_unique<PathBuffers>();
      buffers_ = own_.get();
    } else {
      buffers_ = preferred;
    }
    buffers_->in_use = true;
  }
  ~PathBufferLease() { buffers_->in_use = false; }
  PathBufferLease(const PathBufferLease&) = delete;
  PathBufferLease& operator=(const PathBufferLease&) = delete;
  PathBuffers& operator*() const { return *buffers_; }

 private:
  std::unique_ptr<PathBuffers> own_;
  PathBuffers* buffers_ = nullptr;
};

// The blocks with their Fk stacked once as lower triangles (`half`: N(N + 1)/2 × K, column
// k F_bk's LowerTriangle), so that F_b(y)'s lower triangle F_b0 + half·y is one matrix-vector
// product; a dense block also as [F_b1 … F_bK] (`stack`: N × N·K) for its derivatives. The
// work buffers, one per block, are the lease's (their sizes do not change from one Newton
// step to the next).
struct Prepared {
  const SdpProblem& p;
  PathBuffers& b;  // `stack`: dense blocks only (their derivatives')
  // b.F[i] of every low-rank block holds the Cholesky factor (lower triangle) of
  // F_b(b.factored_at) when `factored`: the line search's check of y + sΔ factors the point
  // the next Newton step starts from, which then reuses it.
  mutable bool factored = false;
  Prepared(const SdpProblem& problem, PathBuffers& buffers) : p(problem), b(buffers) {
    const std::size_t blocks = p.blocks.size();
    for (auto* v :
         {&b.stack, &b.half, &b.F, &b.work, &b.Zh, &b.G, &b.X, &b.support_stack, &b.support_H})
      v->resize(blocks);
    b.f0_half.resize(blocks);
    b.lower.resize(blocks);
    b.support.resize(blocks);
    b.support_g.resize(blocks);
    b.flat.resize(blocks);
    b.Gt.resize(blocks);
    b.diag.resize(blocks);
    b.sub.resize(blocks);
    if (b.tridiag.size() != blocks) b.tridiag.assign(blocks, Eigen::Tridiagonalization<MatrixXd>());
    for (std::size_t i = 0; i < blocks; ++i) {
      const AffineLmiBlock& blk = p.blocks[i];
      const Eigen::Index n = blk.F0.rows();
      const Eigen::Index K = static_cast<Eigen::Index>(blk.Fk.size());
      const bool low_rank = static_cast<Eigen::Index>(blk.terms.size()) == K;
      LowerTriangle(blk.F0, b.f0_half[i]);
      MatrixXd& h = b.half[i];
      h.resize(n * (n + 1) / 2, K);
      for (Eigen::Index k = 0; k < K; ++k) {
        VectorXd& col = b.lower[i];
        LowerTriangle(blk.Fk[static_cast<std::size_t>(k)], col);
        h.col(k) = col;
      }
      MatrixXd& m = b.stack[i];
      if (low_rank) {
        m.resize(0, 0);
      } else {
        m.resize(n, n * K);
        for (std::size_t k = 0; k < blk.Fk.size(); ++k)
          m.middleCols(static_cast<Eigen::Index>(k) * n, n) = blk.Fk[k];
      }
      std::vector<Eigen::Index>& s = b.support[i];
      s.clear();
      for (Eigen::Index k = 0; k < K; ++k)
        if (low_rank ? !blk.terms[static_cast<std::size_t>(k)].empty()
                     : !blk.Fk[static_cast<std::size_t>(k)].isZero(0.0))
          s.push_back(k);
      if (low_rank) {
        FlatTerms& f = b.flat[i];
        for (auto* v : {&f.x, &f.y, &f.owner, &f.begin}) v->clear();
        f.coef.clear();
        for (std::size_t a = 0; a < s.size(); ++a) {
          f.begin.push_back(static_cast<int>(f.x.size()));
          for (const LowRankTerm& t : blk.terms[static_cast<std::size_t>(s[a])]) {
            f.x.push_back(t.x);
            f.y.push_back(t.y);
            f.coef.push_back(t.coef);
            f.owner.push_back(static_cast<int>(a));
          }
        }
        f.begin.push_back(static_cast<int>(f.x.size()));
      }
      if (!low_rank && static_cast<Eigen::Index>(s.size()) < K) {
        MatrixXd& c = b.support_stack[i];
        c.resize(n, n * static_cast<Eigen::Index>(s.size()));
        for (std::size_t a = 0; a < s.size(); ++a)
          c.middleCols(static_cast<Eigen::Index>(a) * n, n) =
              blk.Fk[static_cast<std::size_t>(s[a])];
      }
    }
  }
};

// X ← (X + Xᵀ)/2 without a temporary.
void SymmetrizeInPlace(MatrixXd& X) {
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (Eigen::Index i = j + 1; i < X.rows(); ++i) X(i, j) = X(j, i) = 0.5 * (X(i, j) + X(j, i));
}

MatrixXd Assemble(const AffineLmiBlock& b, const VectorXd& y) {
  MatrixXd F = b.F0;
  for (std::size_t k = 0; k < b.Fk.size(); ++k)
    if (y[static_cast<Eigen::Index>(k)] != 0.0)
      F.noalias() += y[static_cast<Eigen::Index>(k)] * b.Fk[k];
  return 0.5 * (F + F.transpose());
}

// F_b(y) (its lower triangle is what the Cholesky factorizations read), from the stacked
// lower triangles: half the entries of the N² × K stack's product (at n = 6 that stack is
// 2.6 MB, streamed for every point the line search tries).
void Assemble(const Prepared& q, std::size_t b, const VectorXd& y, MatrixXd& F) {
  VectorXd& v = q.b.lower[b];
  v = q.b.f0_half[b];
  v.noalias() += q.b.half[b] * y;
  FromLowerTriangle(v, q.p.blocks[b].F0.rows(), F);
}

// −Σ log det F_b(y), empty outside the domain.
template <class Problem>
std::optional<double> Barrier(const Problem& p, const VectorXd& y) {
  double sum = 0.0;
  MatrixXd local;
  std::size_t blocks = 0;
  if constexpr (std::is_same_v<Problem, Prepared>) {
    blocks = p.p.blocks.size();
  } else {
    blocks = p.blocks.size();
  }
  if constexpr (std::is_same_v<Problem, Prepared>) p.factored = false;
  for (std::size_t i = 0; i < blocks; ++i) {
    MatrixXd* F = &local;
    if constexpr (std::is_same_v<Problem, Prepared>) {
      F = &p.b.F[i];
      Assemble(p, i, y, *F);
    } else {
      local = Assemble(p.blocks[i], y);
    }
    Eigen::LLT<Eigen::Ref<MatrixXd>> llt(*F);
    if (llt.info() != Eigen::Success) return std::nullopt;
    const auto d = llt.matrixLLT().diagonal();
    for (Eigen::Index j = 0; j < d.size(); ++j) {
      if (!(d[j] > 0.0) || !std::isfinite(d[j])) return std::nullopt;
      sum -= 2.0 * std::log(d[j]);
    }
  }
  if constexpr (std::is_same_v<Problem, Prepared>) {
    p.b.factored_at = y;
    p.factored = true;
  }
  return sum;
}

// Gradient and Hessian of −Σ log det F_b at y (W_bk = L⁻¹ F_bk L⁻ᵀ: g_k = −Σ tr W_bk,
// H_kl = Σ ⟨W_bk, W_bl⟩): dense blocks by AddLogDetDerivatives on the stack, low-rank
// blocks from the Gram matrix of L⁻¹Z. `factors` receives each block's Cholesky factor
// (lower triangle) for the line search.
bool Derivatives(const Prepared& q, const VectorXd& y, VectorXd& g, MatrixXd& H,
                 std::vector<MatrixXd>& factors) {
  const SdpProblem& p = q.p;
  const Eigen::Index K = y.size();
  g.setZero(K);
  H.setZero(K, K);
  factors.resize(p.blocks.size());
  const bool reuse = q.factored && q.b.factored_at.size() == y.size() &&
                     (q.b.factored_at.array() == y.array()).all();
  q.factored = false;
  for (std::size_t bi = 0; bi < p.blocks.size(); ++bi) {
    const AffineLmiBlock& b = p.blocks[bi];
    MatrixXd &F = q.b.F[bi], &work = q.b.work[bi], &Zh = q.b.Zh[bi], &G = q.b.G[bi];
    const std::vector<Eigen::Index>& support = q.b.support[bi];
    const Eigen::Index S = static_cast<Eigen::Index>(support.size());
    if (static_cast<Eigen::Index>(b.terms.size()) != K) {
      Assemble(q, bi, y, F);
      if (S == K) {
        if (!AddLogDetDerivatives(F, q.b.stack[bi], -1.0, 1.0, g, H, work, nullptr, &factors[bi]))
          return false;
        continue;
      }
      // Only the variables that enter the block (a bound ρ > ρ_min enters through one of
      // 250): its derivatives over those, scattered (the others' are exact zeros).
      VectorXd& gs = q.b.support_g[bi];
      MatrixXd& Hs = q.b.support_H[bi];
      gs.setZero(S);
      Hs.setZero(S, S);
      if (!AddLogDetDerivatives(F, q.b.support_stack[bi], -1.0, 1.0, gs, Hs, work, nullptr,
                                &factors[bi]))
        return false;
      for (Eigen::Index a = 0; a < S; ++a) {
        const Eigen::Index k = support[static_cast<std::size_t>(a)];
        g[k] += gs[a];
        for (Eigen::Index c = 0; c < S; ++c) H(support[static_cast<std::size_t>(c)], k) += Hs(c, a);
      }
      continue;
    }
    if (!reuse) {  // else F holds the factor at y already (Barrier's)
      Assemble(q, bi, y, F);
      if (Eigen::LLT<Eigen::Ref<MatrixXd>>(F).info() != Eigen::Success) return false;
    }
    factors[bi] = F;  // L in the lower triangle
    const auto L = F.triangularView<Eigen::Lower>();
    {
      Zh = b.Z;
      L.solveInPlace(Zh);
      G.noalias() = Zh.transpose().lazyProduct(Zh);
      // Over the variables with terms alone (a P ≻ 0 block's: 78 or 171 of 250), in the
      // same order: the others add exact zeros. Row k's sums over every later term at once
      // (one loop over the flat terms, Gt's columns contiguous), each sum in the order of a
      // term-by-term double loop.
      const FlatTerms& f = q.b.flat[bi];
      MatrixXd& Gt = q.b.Gt[bi];
      Gt = G.transpose();
      VectorXd& row = q.b.row;
      row.resize(S);
      const int T = f.begin.back();
      for (Eigen::Index ka = 0; ka < S; ++ka) {
        const Eigen::Index k = support[static_cast<std::size_t>(ka)];
        const int a0 = f.begin[static_cast<std::size_t>(ka)];
        const int a1 = f.begin[static_cast<std::size_t>(ka) + 1];
        double tr = 0.0;
        for (int a = a0; a < a1; ++a) tr += 2.0 * f.coef[a] * G(f.x[a], f.y[a]);
        g[k] -= tr;
        row.segment(ka, S - ka).setZero();
        for (int a = a0; a < a1; ++a) {
          const double* gx = Gt.col(f.x[a]).data();  // gx[i] = G(x_a, i)
          const double* gy = Gt.col(f.y[a]).data();
          const double ca = 2.0 * f.coef[a];
          for (int c = a0; c < T; ++c) {
            const int cx = f.x[c], cy = f.y[c];
            row[f.owner[c]] += ca * f.coef[c] * (gx[cx] * gy[cy] + gx[cy] * gy[cx]);
          }
        }
        for (Eigen::Index la = ka; la < S; ++la) {
          const Eigen::Index l = support[static_cast<std::size_t>(la)];
          H(k, l) += row[la];
          if (l != k) H(l, k) += row[la];
        }
      }
    }
  }
  q.b.factored_at = y;  // the low-rank blocks' factors at y (the dense ones are not cached)
  q.factored = true;
  return true;
}

// The square root of the barrier Hessian: J = [svec W_b1 … svec W_bK] stacked over the
// blocks (svec: the lower triangle, off-diagonal entries ×√2; Σ_b N_b(N_b + 1)/2 rows), so
// that H = JᵀJ (H_kl = Σ_b ⟨W_bk, W_bl⟩), and the gradient g as in Derivatives, from its
// Cholesky `factors` at y. Only for the steps where the Hessian's own factorization fails,
// right after Derivatives at the same y: a low-rank block's W_bk = Σ coef·(ẑ_x ẑ_yᵀ + ẑ_y ẑ_xᵀ)
// comes from the Ẑ = L⁻¹Z that Derivatives left in q.b.Zh (O(N_b² r_k) per column, r_k terms),
// a dense block's from two triangular solves of its whole stack (O(K N_b³)).
bool HessianRoot(const Prepared& q, const std::vector<MatrixXd>& factors, Eigen::Index K,
                 VectorXd& g, MatrixXd& J) {
  const SdpProblem& p = q.p;
  Eigen::Index rows = 0;
  for (const AffineLmiBlock& b : p.blocks) rows += b.F0.rows() * (b.F0.rows() + 1) / 2;
  g = VectorXd::Zero(K);
  J.resize(rows, K);
  Eigen::Index r0 = 0;
  const double root2 = std::sqrt(2.0);
  for (std::size_t bi = 0; bi < p.blocks.size(); ++bi) {
    const AffineLmiBlock& b = p.blocks[bi];
    const Eigen::Index n = b.F0.rows();
    if (static_cast<Eigen::Index>(b.terms.size()) == K && q.b.Zh[bi].rows() == n) {
      const MatrixXd& Zh = q.b.Zh[bi];
      for (Eigen::Index k = 0; k < K; ++k) {
        auto col = J.col(k).segment(r0, n * (n + 1) / 2);
        col.setZero();
        for (const LowRankTerm& a : b.terms[static_cast<std::size_t>(k)]) {
          const auto zx = Zh.col(a.x), zy = Zh.col(a.y);
          g[k] -= 2.0 * a.coef * zx.dot(zy);  // tr W_bk
          Eigen::Index r = 0;
          for (Eigen::Index j = 0; j < n; ++j) {
            col[r++] += 2.0 * a.coef * zx[j] * zy[j];
            const double cx = root2 * a.coef * zy[j], cy = root2 * a.coef * zx[j];
            for (Eigen::Index i = j + 1; i < n; ++i) col[r++] += cx * zx[i] + cy * zy[i];
          }
        }
      }
      r0 += n * (n + 1) / 2;
      continue;
    }
    const auto L = factors[bi].triangularView<Eigen::Lower>();  // F_b(y) = LLᵀ
    if (q.b.root_X.size() != p.blocks.size()) {
      q.b.root_X.resize(p.blocks.size());
      q.b.root_W.resize(p.blocks.size());
    }
    MatrixXd& X = q.b.root_X[bi];
    MatrixXd& W = q.b.root_W[bi];
    X = q.b.stack[bi];
    L.solveInPlace(X);  // [L⁻¹F_1 …]
    W.resize(n, n * K);
    for (Eigen::Index k = 0; k < K; ++k)
      W.middleCols(k * n, n) = X.middleCols(k * n, n).transpose();
    L.solveInPlace(W);  // [W_1 … W_K]
    for (Eigen::Index k = 0; k < K; ++k) {
      const auto Wk = W.middleCols(k * n, n);
      Eigen::Index r = r0;
      for (Eigen::Index j = 0; j < n; ++j) {
        J(r++, k) = Wk(j, j);
        for (Eigen::Index i = j + 1; i < n; ++i) J(r++, k) = std::sqrt(2.0) * Wk(i, j);
      }
      g[k] -= Wk.trace();
    }
    r0 += n * (n + 1) / 2;
  }
  return true;
}

// Exact line search along a Newton direction Δ of φ(y) = −(t cᵀy + barrier(y)). With
// F_b(y) = LLᵀ (`factors`, from Derivatives at y) and X_b = L⁻¹ΔF_bL⁻ᵀ (ΔF_b = Σ_k Δ_k F_bk)
// reduced to a tridiagonal T_b by Householder similarity, log det F_b(y + sΔ) = log det F_b(y) +
// log det(I + sT_b), so G(s) = φ(y) − φ(y + sΔ) = s·t·cᵀΔ − Σ_b log det(I + sT_b) costs O(Σ N_b)
// per s with G', G'' (AddTridiagonalLogDet). Its minimizer (G convex, G'(0) = −λ² < 0) by
// safeguarded Newton, to 1e-4 relative. The damped step 1/(1 + λ) of DampedStepAlong is safe but
// short far from the centre: from an extreme-point start (the robust SDP's Riccati solution) the
// first centering took its whole 60 steps at λ² ≈ 5. The step is taken (y updated, true) only if φ
// rises at y + s*Δ, as re-evaluated by Cholesky.
bool ExactLineStep(const Prepared& q, const std::vector<MatrixXd>& factors, double t, double phi_y,
                   const VectorXd& d,
                   const std::function<std::optional<double>(const VectorXd&)>& phi, VectorXd& y) {
  const SdpProblem& p = q.p;
  for (std::size_t bi = 0; bi < p.blocks.size(); ++bi) {
    MatrixXd& X = q.b.X[bi];
    const Eigen::Index n = p.blocks[bi].F0.rows();
    const auto L = factors[bi].triangularView<Eigen::Lower>();  // F_b(y) = LLᵀ
    VectorXd& v = q.b.lower[bi];
    v.noalias() = q.b.half[bi] * d;
    FromLowerTriangle(v, n, X);  // ΔF_b
    L.solveInPlace(X);
    X.transposeInPlace();
    L.solveInPlace(X);  // L⁻¹ΔF_bL⁻ᵀ (symmetric up to round-off)
    SymmetrizeInPlace(X);
    VectorXd &a = q.b.diag[bi], &b = q.b.sub[bi];  // the tridiagonal form's diagonals
    if (n <= 2) {
      a = X.diagonal();
      b.resize(n - 1);
      if (n == 2) b[0] = X(1, 0);
    } else {
      q.b.tridiag[bi].compute(X);
      a = q.b.tridiag[bi].diagonal();
      b = q.b.tridiag[bi].subDiagonal();
    }
  }
  const double lin = t * p.c.dot(d);
  auto derivatives = [&](double s, double& g1, double& g2) {
    double h1 = 0.0, h2 = 0.0;
    for (std::size_t bi = 0; bi < p.blocks.size(); ++bi)
      if (!AddTridiagonalLogDet(q.b.diag[bi], q.b.sub[bi], s, h1, h2)) return false;
    g1 = lin - h1;
    g2 = -h2;
    return std::isfinite(g1) && std::isfinite(g2);
  };
  double lo = 0.0, hi = std::numeric_limits<double>::infinity(), s = 1.0;
  for (int it = 0; it < 40; ++it) {
    double g1 = 0.0, g2 = 0.0;
    if (!derivatives(s, g1, g2)) {  // outside the domain
      hi = s;
      s = 0.5 * (lo + hi);
      continue;
    }
    if (g1 < 0.0) {
      lo = s;
    } else {
      hi = s;
    }
    double next = g2 > 0.0 ? s - g1 / g2 : -1.0;
    if (!(next > lo && next < hi)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * s;
    const bool done = std::abs(next - s) <= 1e-4 * s;
    s = next;
    if (done) break;
  }
  double g1 = 0.0, g2 = 0.0;
  if (!derivatives(s, g1, g2)) s = lo;
  if (!(s > 0.0)) return false;
  VectorXd y1 = y + s * d;
  const std::optional<double> phi1 = phi(y1);
  if (!phi1 || !(*phi1 > phi_y)) return false;
  y = std::move(y1);
  return true;
}

int TotalSize(const SdpProblem& p) {
  int m = 0;
  for (const AffineLmiBlock& b : p.blocks) m += static_cast<int>(b.F0.rows());
  return m;
}

// The pure Newton step is taken below λ² = 0.15² (its bound (λ/(1 − λ))⁴ on the next λ² is
// then below 1e-3, the centering test of the gap bound); at most 8 regularized directions in
// one centering.
constexpr double kPureNewtonDecrement = 0.0225;
constexpr int kMaxRegularizedSteps = 8;

// Path following from a strictly feasible y. `stop` ends it early (phase one: s < 0);
// `cancel` (may be empty), polled before each Newton step, ends it and sets `cancelled`.
template <class Gap, class Stop>
double PathFollow(PathBuffers* workspace, const SdpProblem& p, VectorXd& y, double t,
                  Gap gap_target, int max_steps, int& steps, bool& converged, Stop stop,
                  const std::function<bool()>& cancel, bool& cancelled,
                  double centering_decrement = 1e-9,
                  SdpLineSearch line_search = SdpLineSearch::kDamped) {
  const double total = TotalSize(p);
  const PathBufferLease lease(workspace);
  PathBuffers& buffers = *lease;
  const Prepared q(p, buffers);
  converged = false;
  cancelled = false;
  VectorXd& g = buffers.g;
  MatrixXd& H = buffers.H;
  std::vector<MatrixXd>& factors = buffers.factors;
  NewtonSystemWorkspace& ldlt = buffers.newton;
  ldlt.cholesky_only = false;
  VectorXd& root_g = buffers.root_g;  // the square-root route's gradient, J and QR
  MatrixXd& root_J = buffers.root_J;
  NewtonRootWorkspace& root_work = buffers.root;
  root_work.factored = false;  // no preconditioner from an earlier path
  // φ(x) = −(t cᵀx + barrier(x)) at the current t, wrapped once (not per Newton step).
  const std::function<std::optional<double>(const VectorXd&)> phi =
      [&](const VectorXd& x) -> std::optional<double> {
    const auto b = Barrier(q, x);
    if (!b) return std::nullopt;
    return -(t * p.c.dot(x) + *b);
  };
  while (steps < max_steps) {
    // Centering: maximize φ(y) = −(t cᵀy + barrier(y)). `centered`: the last Newton
    // decrement was below 1e-3 (the gap bound m/t holds up to a factor 1 + O(λ)).
    bool centered = false;
    int regularized = 0;
    for (int it = 0; it < 60 && steps < max_steps; ++it) {
      if (cancel && cancel()) {
        cancelled = true;
        return t;
      }
      if (!Derivatives(q, y, g, H, factors)) return t;
      g += t * p.c;  // the gradient of −φ
      // φ(y) from the factors just computed (the same Cholesky factorizations as Barrier's).
      double barrier_y = 0.0;
      for (const MatrixXd& L : factors)
        for (Eigen::Index j = 0; j < L.rows(); ++j) {
          if (!(L(j, j) > 0.0) || !std::isfinite(L(j, j))) return t;
          barrier_y -= 2.0 * std::log(L(j, j));
        }
      const double phi_y = -(t * p.c.dot(y) + barrier_y);
      ++steps;
      NewtonDirection dir = SolveNewtonSystem(-g, H, 1.0, /*positive_pivots=*/true, &ldlt);
      bool approximate = false;  // dir from the regularized H: λ² only a lower bound
      // After the first Hessian on this path that the Cholesky factorization could not
      // solve, no LDLᵀ retries (their rank-one updates cost a dozen Cholesky factorizations
      // of 250 variables; the condition only grows along the path).
      const bool large = y.size() >= kBlockedCholeskyMinSize;
      if (!dir.solved && large) ldlt.cholesky_only = true;
      if (!dir.solved) {
        // Late on the path H's condition passes 1/ε. Far from the centre (a regularized λ²,
        // a lower bound on the true one, of at least 1) the regularized direction serves the
        // line search for one Cholesky factorization; else, and after kMaxRegularizedSteps of
        // them in one centering (a bound on the steps they could waste), the step from H's
        // square root, whose λ² the centering test and the gap bound can rest on.
        if (large && regularized < kMaxRegularizedSteps) {
          NewtonDirection reg = SolveRegularizedNewtonSystem(-g, H, 1.0, &ldlt);
          if (reg.solved && reg.decrement >= 1.0) {
            dir = std::move(reg);
            approximate = true;
            ++regularized;
          }
        }
        if (!dir.solved && HessianRoot(q, factors, y.size(), root_g, root_J))
          dir = SolveNewtonSystemFromRoot(-(t * p.c + root_g), root_J, 1.0, &root_work);
      }
      // In the region of quadratic convergence the pure Newton step: −φ is self-concordant,
      // so for λ < 1 it stays in the domain and λ(y + Δ) ≤ (λ/(1 − λ))² (Nesterov,
      // Introductory Lectures on Convex Optimization, 2004, Thm 4.1.14). Where that bound on
      // the new λ² is below centering_decrement the centering ends there, without one more
      // Newton system to learn what the bound already says.
      if (!approximate && dir.solved && dir.decrement > 1e-14 &&
          dir.decrement < kPureNewtonDecrement) {
        VectorXd y1 = y + dir.step;
        const std::optional<double> phi1 = phi(y1);
        if (phi1 && *phi1 >= phi_y + 0.25 * dir.decrement) {  // the Armijo test at length 1
          y = std::move(y1);
          if (stop(y)) return t;
          const double lambda = std::sqrt(dir.decrement);
          const double next = std::pow(lambda / (1.0 - lambda), 4);  // ≥ λ² at the new y
          centered = dir.decrement < 1e-3 || next < 1e-3;
          if (next < centering_decrement) break;
          continue;
        }
      }
      NewtonStep s;
      if (line_search == SdpLineSearch::kExact && dir.solved && dir.decrement > 1e-14 &&
          ExactLineStep(q, factors, t, phi_y, dir.step, phi, y)) {
        s.status = NewtonStep::Status::kMoved;
        s.decrement = dir.decrement;
      } else {
        s = DampedStepAlong(y, phi_y, dir, phi, 1.0,
                            /*full_step_first=*/line_search == SdpLineSearch::kBacktracking);
      }
      if (stop(y)) return t;
      // H does not depend on t: a Hessian that cannot be solved (by either route) stays so
      // on the rest of the path, and raising t from the same point only spends steps.
      if (s.status == NewtonStep::Status::kSingularHessian) return t;
      centered = s.status == NewtonStep::Status::kStationary ||
                 (s.status == NewtonStep::Status::kMoved && s.decrement < 1e-3);
      if (s.status != NewtonStep::Status::kMoved || s.decrement < centering_decrement) break;
    }
    if (centered && total / t < gap_target(y)) {
      converged = true;
      return t;
    }
    t *= 50.0;
  }
  return t;
}

}  // namespace

// The pivots of I + sT = LDLᵀ, d_1 = 1 + s·a_1, d_k = 1 + s·a_k − s²b²_{k−1}/d_{k−1}
// (h = Σ log d_k), differentiated along the recurrence.
bool AddTridiagonalLogDet(const VectorXd& a, const VectorXd& b, double s, double& h1, double& h2) {
  double d = 1.0 + s * a[0], d1 = a[0], d2 = 0.0;  // d_k and its first two derivatives
  for (Eigen::Index k = 0;; ++k) {
    if (!(d > 0.0)) return false;
    h1 += d1 / d;
    h2 += d2 / d - (d1 / d) * (d1 / d);
    if (k + 1 == a.size()) return true;
    // v = u/d with u = s²β: v' = (u' − v d')/d, v'' = (u'' − 2v'd' − v d'')/d.
    const double beta = b[k] * b[k];
    const double u = s * s * beta, u1 = 2.0 * s * beta, u2 = 2.0 * beta;
    const double v = u / d, v1 = (u1 - v * d1) / d, v2 = (u2 - 2.0 * v1 * d1 - v * d2) / d;
    d = 1.0 + s * a[k + 1] - v;
    d1 = a[k + 1] - v1;
    d2 = -v2;
  }
}

MatrixXd LyapunovBasisTerm(const MatrixXd& A, int i, int j) {
  MatrixXd BA = MatrixXd::Zero(A.rows(), A.cols());
  BA.row(i) = A.row(j);
  BA.row(j) = A.row(i);
  return -(BA + BA.transpose());
}

void SetLyapunovTerms(const MatrixXd& A, const std::vector<std::pair<int, int>>& entries,
                      double eps, int variables, AffineLmiBlock& b) {
  const int N = static_cast<int>(A.rows());
  b.Z.resize(N, 2 * N);
  b.Z << MatrixXd::Identity(N, N), A.transpose();
  b.terms.assign(static_cast<std::size_t>(variables), {});
  // A margin term with a zero coefficient (ε = 0 or a zero entry of A) adds exactly nothing:
  // it is left out (the balanced ADRC loop matrices are ~80 % zeros, and each term enters
  // the Hessian's inner loop for every pair of variables).
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const auto [i, j] = entries[k];
    auto& t = b.terms[k];
    t.push_back({i, N + j, -1.0});
    if (const double c = eps * A(j, i); c != 0.0) t.push_back({i, i, c});
    if (i != j) {
      t.push_back({j, N + i, -1.0});
      if (const double c = eps * A(i, j); c != 0.0) t.push_back({j, j, c});
    }
  }
}

bool LmiStrictlyFeasible(const SdpProblem& p, const VectorXd& y) {
  return Barrier(p, y).has_value();
}

struct BarrierSdpSolver::Workspace : PathBuffers {};

BarrierSdpSolver::BarrierSdpSolver() : workspace_(std::make_unique<Workspace>()) {}
BarrierSdpSolver::~BarrierSdpSolver() = default;

SdpSummary BarrierSdpSolver::Solve(const SdpProblem& p, const VectorXd& y0,
                                   const SdpOptions& options) {
  SdpSummary out;
  int& steps = out.iterations;
  const int max_newton_steps = options.max_iterations;
  const Eigen::Index K = p.c.size();
  VectorXd y = y0;
  if (!LmiStrictlyFeasible(p, y)) {
    // Phase one: variables (y, s), blocks F_b(y) + sI ≻ 0 and s + 1 > 0, minimize s.
    SdpProblem p1;
    double s0 = 1.0;
    for (const AffineLmiBlock& b : p.blocks) {
      AffineLmiBlock b1;
      b1.F0 = b.F0;
      b1.Fk = b.Fk;
      const Eigen::Index nb = b.F0.rows();
      b1.Fk.push_back(MatrixXd::Identity(nb, nb));
      if (static_cast<Eigen::Index>(b.terms.size()) == K) {  // + sI = Σ ½(e_i e_iᵀ + e_i e_iᵀ)
        b1.Z.resize(nb, b.Z.cols() + nb);
        b1.Z << b.Z, MatrixXd::Identity(nb, nb);
        b1.terms = b.terms;
        std::vector<LowRankTerm> s_terms;
        for (Eigen::Index i = 0; i < nb; ++i) {
          const int c = static_cast<int>(b.Z.cols() + i);
          s_terms.push_back({c, c, 0.5});
        }
        b1.terms.push_back(std::move(s_terms));
      }
      const MatrixXd F = Assemble(b, y);
      const double lmin = F.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff();
      s0 = std::max(s0, 1.0 - lmin + 1e-3 * std::abs(lmin));
      p1.blocks.push_back(std::move(b1));
    }
    AffineLmiBlock bound;
    bound.F0 = MatrixXd::Constant(1, 1, 1.0);
    bound.Fk.assign(static_cast<std::size_t>(K), MatrixXd::Zero(1, 1));
    bound.Fk.push_back(MatrixXd::Constant(1, 1, 1.0));
    p1.blocks.push_back(std::move(bound));
    p1.c = VectorXd::Zero(K + 1);
    p1.c[K] = 1.0;
    VectorXd ys(K + 1);
    ys << y, s0;
    bool conv = false, cancelled = false;
    PathFollow(
        workspace_.get(), p1, ys, TotalSize(p1) / s0, [](const VectorXd&) { return 1e-9; },
        max_newton_steps, steps, conv, [&](const VectorXd& x) { return x[K] < 0.0; },
        options.cancel, cancelled);
    if (cancelled) {
      out.termination = SdpTermination::kCancelled;
      out.message = "cancelled in phase one";
      return out;
    }
    out.termination = SdpTermination::kInfeasible;
    out.message = "phase one found no strictly feasible point";
    if (!(ys[K] < 0.0)) return out;  // no strictly feasible point found
    y = ys.head(K);
    if (!LmiStrictlyFeasible(p, y)) return out;
  }
  out.feasible = true;
  if (p.c.isZero(0.0)) {  // a feasibility problem: done at the first strictly feasible y
    out.termination = SdpTermination::kFeasiblePoint;
    out.message = "feasible";
    out.y = y;
    return out;
  }
  const double floor = options.objective_floor;
  const double t0 = options.initial_gap > 0.0
                        ? TotalSize(p) / options.initial_gap
                        : TotalSize(p) / std::max({std::abs(p.c.dot(y)), floor, 1e-300});
  bool stopped = false, converged = false, cancelled = false;
  const double t_end = PathFollow(
      workspace_.get(), p, y, t0,
      [&](const VectorXd& x) {
        return options.relative_gap * std::max(std::abs(p.c.dot(x)), floor);
      },
      max_newton_steps, steps, converged,
      [&](const VectorXd& x) {
        stopped = options.stop && options.stop(x);
        return stopped;
      },
      options.cancel, cancelled, options.centering_decrement, options.line_search);
  out.termination = stopped     ? SdpTermination::kStopped
                    : converged ? SdpTermination::kConverged
                    : cancelled ? SdpTermination::kCancelled
                                : SdpTermination::kIterationLimit;
  out.message = stopped     ? "stopped"
                : converged ? "converged"
                : cancelled ? "cancelled"
                            : "iteration limit";
  if (converged) out.gap_bound = 2.0 * TotalSize(p) / t_end;
  out.y = y;
  out.objective = p.c.dot(y);
  out.feasible = LmiStrictlyFeasible(p, y);
  return out;
}

}  // namespace adrcert::internal
