#include "adrcert/numerics/lyapunov.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "common/check.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;

struct Block {
  Eigen::Index start, size;
};

// Diagonal blocks of a real quasi-upper-triangular Schur factor.
std::vector<Block> SchurBlocks(const MatrixXd& S) {
  std::vector<Block> blocks;
  const Eigen::Index N = S.rows();
  for (Eigen::Index i = 0; i < N;) {
    const bool pair = i + 1 < N && S(i + 1, i) != 0.0;
    blocks.push_back({i, pair ? 2 : 1});
    i += pair ? 2 : 1;
  }
  return blocks;
}

std::vector<std::complex<double>> BlockEigenvalues(const MatrixXd& S,
                                                   const std::vector<Block>& blocks) {
  std::vector<std::complex<double>> ev;
  for (const Block& b : blocks) {
    if (b.size == 1) {
      ev.emplace_back(S(b.start, b.start), 0.0);
    } else {
      const double a = S(b.start, b.start), bb = S(b.start, b.start + 1);
      const double c = S(b.start + 1, b.start), d = S(b.start + 1, b.start + 1);
      const double tr = 0.5 * (a + d), det = a * d - bb * c;
      const std::complex<double> disc = std::sqrt(std::complex<double>(tr * tr - det));
      ev.push_back(tr + disc);
      ev.push_back(tr - disc);
    }
  }
  return ev;
}

// Q of H's size, finite and symmetric (to 1e-12 relative).
void CheckRightSide(const Eigen::Ref<const MatrixXd>& Q, Eigen::Index N) {
  internal::CheckSizeOf(Q, N, "Q", "H");
  if (!Q.allFinite()) internal::Fail("Q", "a matrix with non-finite entries", "finite entries");
  const double qnorm = Q.norm();
  const double asym = (Q - Q.transpose()).norm();
  if (asym > 1e-12 * qnorm)
    internal::Fail("Q", "a matrix with ||Q - Q^T|| / ||Q|| = " + internal::Num(asym / qnorm),
                   "a symmetric matrix");
}
}  // namespace

ContinuousLyapunovSolver::ContinuousLyapunovSolver(const Eigen::Ref<const MatrixXd>& H, Unchecked)
    : H_(H) {
  internal::CheckSquare(H, "H");
  if (!H.allFinite()) internal::Fail("H", "a matrix with non-finite entries", "finite entries");
  // Real Schur form H = U S Uᵀ (Bartels & Stewart 1972, step 1; SLICOT SB03MD).
  const Eigen::RealSchur<MatrixXd> schur(H);
  S_ = schur.matrixT();
  U_ = schur.matrixU();
  const std::vector<Block> blocks = SchurBlocks(S_);
  for (const Block& b : blocks) blocks_.emplace_back(b.start, b.size);
}

std::string ContinuousLyapunovSolver::SingularPair() const {
  // Unique solvability: λi + λj ≠ 0 for all pairs, judged relative to ‖H‖.
  const auto ev = BlockEigenvalues(S_, SchurBlocks(S_));
  const double tol = 1e3 * std::numeric_limits<double>::epsilon() * H_.norm();
  auto text = [](std::complex<double> z) {
    return internal::Num(z.real()) + (z.imag() >= 0 ? "+" : "") + internal::Num(z.imag()) + "i";
  };
  for (std::size_t i = 0; i < ev.size(); ++i)
    for (std::size_t j = i; j < ev.size(); ++j)
      if (std::abs(ev[i] + ev[j]) <= tol) return text(ev[i]) + " and " + text(ev[j]);
  return {};
}

ContinuousLyapunovSolver::ContinuousLyapunovSolver(const Eigen::Ref<const MatrixXd>& H)
    : ContinuousLyapunovSolver(H, Unchecked{}) {
  const std::string pair = SingularPair();
  if (!pair.empty())
    internal::Fail("H", "a matrix with eigenvalues " + pair + " summing to ~0",
                   "lambda_i + lambda_j != 0 for all eigenvalue pairs (e.g. H Hurwitz)");
}

std::optional<ContinuousLyapunovSolver> ContinuousLyapunovSolver::TryFactor(
    const Eigen::Ref<const MatrixXd>& H) {
  ContinuousLyapunovSolver solver(H, Unchecked{});
  if (!solver.SingularPair().empty()) return std::nullopt;
  return solver;
}

LyapunovSolution ContinuousLyapunovSolver::Solve(const Eigen::Ref<const MatrixXd>& Q) const {
  const Eigen::Index N = H_.rows();
  CheckRightSide(Q, N);
  const double qnorm = Q.norm();

  // Step 2: Sᵀ X + X S = −C, C = Uᵀ Q U, solved block by block in lexicographic order of
  // (k, l ≥ k); X is symmetric, so X_lk = X_klᵀ is filled as we go. The blocks are 1×1 or
  // 2×2: their systems live on the stack (at most 4×4).
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  using SmallBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;
  const MatrixXd C = U_.transpose() * Q * U_;
  MatrixXd X = MatrixXd::Zero(N, N);
  for (std::size_t bk = 0; bk < blocks_.size(); ++bk) {
    const auto [rk, pk] = blocks_[bk];
    for (std::size_t bl = bk; bl < blocks_.size(); ++bl) {
      const auto [cl, ql] = blocks_[bl];
      // R = −C_kl − Σ_{i<k} S_ikᵀ X_il − Σ_{j<l} X_kj S_jl
      SmallBlock R = -C.block(rk, cl, pk, ql);
      if (rk > 0) R.noalias() -= S_.block(0, rk, rk, pk).transpose() * X.block(0, cl, rk, ql);
      if (cl > 0) R.noalias() -= X.block(rk, 0, pk, cl) * S_.block(0, cl, cl, ql);
      // S_kkᵀ Y + Y S_ll = R  ⇔  (I_q ⊗ S_kkᵀ + S_llᵀ ⊗ I_p) vec(Y) = vec(R).
      const Eigen::Index m = pk * ql;
      Small K = Small::Zero(m, m);
      const auto Skk = S_.block(rk, rk, pk, pk);
      const auto Sll = S_.block(cl, cl, ql, ql);
      for (Eigen::Index b = 0; b < ql; ++b)
        for (Eigen::Index a = 0; a < pk; ++a) {
          const Eigen::Index row = b * pk + a;
          for (Eigen::Index a2 = 0; a2 < pk; ++a2) K(row, b * pk + a2) += Skk(a2, a);
          for (Eigen::Index b2 = 0; b2 < ql; ++b2) K(row, b2 * pk + a) += Sll(b2, b);
        }
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> y = K.fullPivLu().solve(R.reshaped());
      const auto Y = y.reshaped(pk, ql);
      X.block(rk, cl, pk, ql) = Y;
      X.block(cl, rk, ql, pk) = Y.transpose();
    }
  }

  LyapunovSolution sol;
  sol.P = U_ * X * U_.transpose();
  sol.P = 0.5 * (sol.P + sol.P.transpose()).eval();
  const MatrixXd res = H_.transpose() * sol.P + sol.P * H_ + Q;
  sol.relative_residual = qnorm > 0.0 ? res.norm() / qnorm : res.norm();
  return sol;
}

LyapunovSolution SolveContinuousLyapunov(const Eigen::Ref<const MatrixXd>& H,
                                         const Eigen::Ref<const MatrixXd>& Q) {
  internal::CheckSquare(H, "H");
  internal::CheckSizeOf(Q, H.rows(), "Q", "H");
  if (!H.allFinite()) internal::Fail("H", "a matrix with non-finite entries", "finite entries");
  CheckRightSide(Q, H.rows());  // before the Schur form, as the messages' order promises
  return ContinuousLyapunovSolver(H).Solve(Q);
}

LyapunovSolution SolveDiscreteLyapunov(const Eigen::Ref<const MatrixXd>& A,
                                       const Eigen::Ref<const MatrixXd>& Q) {
  const Eigen::Index N = A.rows();
  internal::CheckSquare(A, "A");
  internal::CheckSizeOf(Q, N, "Q", "A");
  if (!A.allFinite()) internal::Fail("A", "a matrix with non-finite entries", "finite entries");
  const MatrixXd I = MatrixXd::Identity(N, N);
  const Eigen::PartialPivLU<MatrixXd> lu(A + I);
  // Singular A + I (an eigenvalue at −1) to working precision: no Cayley transform.
  const double rcond = lu.rcond();
  if (!(rcond > 1e3 * std::numeric_limits<double>::epsilon()))
    internal::Fail(
        "A",
        "a matrix with A + I singular to working precision (rcond " + internal::Num(rcond) + ")",
        "no eigenvalue at -1");
  // Hᵀ = (A + I)⁻ᵀ (A − I)ᵀ and X = (A + I)⁻¹: solves, no explicit inverse of A + I formed
  // beyond X.
  const MatrixXd X = lu.solve(I);
  const MatrixXd H = (A - I) * X;
  MatrixXd Qc = 2.0 * X.transpose() * Q * X;
  Qc = (0.5 * (Qc + Qc.transpose())).eval();  // eval: Qc aliases its transpose
  LyapunovSolution out = SolveContinuousLyapunov(H, Qc);
  const double qnorm = Q.norm();
  out.relative_residual =
      qnorm > 0.0 ? (A.transpose() * out.P * A - out.P + Q).norm() / qnorm : 0.0;
  return out;
}

}  // namespace adrcert
