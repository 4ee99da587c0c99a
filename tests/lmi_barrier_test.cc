// The barrier method of lib/src/numerics/sdp/barrier.h on small SDPs with known optima: the
// exact line search against the damped steps (the same optimum, fewer Newton steps from a
// start next to the boundary), and its tridiagonal log-det derivatives against finite
// differences of a Cholesky log det.
#include "numerics/sdp/barrier.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include "adrcert/numerics/lyapunov.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double LogDetOfIPlus(const MatrixXd& X, double s) {
  const Eigen::LLT<MatrixXd> llt(MatrixXd::Identity(X.rows(), X.rows()) + s * X);
  return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}

TEST(LmiBarrier, TridiagonalLogDetDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(20261217);
  std::normal_distribution<double> z;
  for (int n : {1, 2, 3, 6, 9}) {
    MatrixXd X(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) X(i, j) = X(j, i) = z(rng);
    // The tridiagonal form is similar to X: the derivatives of log det(I + sX) itself.
    VectorXd a = X.diagonal(), b(std::max(n - 1, 0));
    if (n > 2) {
      const Eigen::Tridiagonalization<MatrixXd> td(X);
      a = td.diagonal();
      b = td.subDiagonal();
    } else if (n == 2) {
      b[0] = X(1, 0);
    }
    const double lmax =
        Eigen::SelfAdjointEigenSolver<MatrixXd>(X).eigenvalues().cwiseAbs().maxCoeff();
    for (double f : {0.05, 0.3, 0.9}) {
      const double s = f / lmax, e = 1e-5 / lmax;
      double h1 = 0.0, h2 = 0.0;
      ASSERT_TRUE(internal::AddTridiagonalLogDet(a, b, s, h1, h2)) << n << " " << f;
      const double fd1 = (LogDetOfIPlus(X, s + e) - LogDetOfIPlus(X, s - e)) / (2.0 * e);
      const double fd2 =
          (LogDetOfIPlus(X, s + e) - 2.0 * LogDetOfIPlus(X, s) + LogDetOfIPlus(X, s - e)) / (e * e);
      EXPECT_NEAR(h1, fd1, 1e-6 * (1.0 + std::abs(fd1))) << n << " " << f;
      EXPECT_NEAR(h2, fd2, 1e-3 * (1.0 + std::abs(fd2))) << n << " " << f;
    }
    // Outside the domain (I + sX indefinite): refused.
    double h1 = 0.0, h2 = 0.0;
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(X);
    const double lmin = es.eigenvalues().minCoeff(), lmx = es.eigenvalues().maxCoeff();
    if (lmin < 0.0) {
      EXPECT_FALSE(internal::AddTridiagonalLogDet(a, b, -1.5 / lmin, h1, h2)) << n;
    }
    if (lmx > 0.0) {
      EXPECT_FALSE(internal::AddTridiagonalLogDet(a, b, -1.5 / lmx, h1, h2)) << n;
    }
  }
}

// minimize λ subject to λI − (A + yB) ≻ 0 over (y, λ): λ* = min_y λ_max(A + yB), a convex
// function of y (the reference by golden section). Started from λ0 = λ_max(A + y0B)(1 + 1e-9),
// an extreme point, both line searches reach λ* to the gap; the exact one in fewer steps.
TEST(LmiBarrier, TheExactLineSearchReachesTheSameOptimumInFewerSteps) {
  std::mt19937 rng(7);
  std::normal_distribution<double> z;
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 3 + trial % 3;
    MatrixXd A(n, n), B(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) {
        A(i, j) = A(j, i) = z(rng);
        B(i, j) = B(j, i) = z(rng);
      }
    auto lmax = [&](double y) {
      return Eigen::SelfAdjointEigenSolver<MatrixXd>(A + y * B).eigenvalues().maxCoeff();
    };
    double lo = -20.0, hi = 20.0;
    const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 200; ++it) {
      const double m1 = hi - phi * (hi - lo), m2 = lo + phi * (hi - lo);
      if (lmax(m1) < lmax(m2)) {
        hi = m2;
      } else {
        lo = m1;
      }
    }
    const double reference = lmax(0.5 * (lo + hi));
    internal::SdpProblem p;
    p.c = VectorXd::Unit(2, 1);
    internal::AffineLmiBlock b;
    b.F0 = -A;
    b.Fk = {-B, MatrixXd::Identity(n, n)};
    p.blocks.push_back(b);
    VectorXd y0(2);
    y0 << 1.0, lmax(1.0) * (1.0 + 1e-9) + 1e-9;
    internal::SdpOptions o;
    o.relative_gap = 1e-9;
    o.objective_floor = 1.0;
    const internal::SdpSummary damped = internal::BarrierSdpSolver().Solve(p, y0, o);
    o.line_search = internal::SdpLineSearch::kExact;
    const internal::SdpSummary exact = internal::BarrierSdpSolver().Solve(p, y0, o);
    ASSERT_TRUE(damped.converged() && exact.converged()) << trial;
    EXPECT_NEAR(exact.objective, reference, 1e-7 * (1.0 + std::abs(reference))) << trial;
    EXPECT_NEAR(damped.objective, reference, 1e-7 * (1.0 + std::abs(reference))) << trial;
    EXPECT_LT(exact.iterations, damped.iterations) << trial;
    EXPECT_TRUE(internal::LmiStrictlyFeasible(p, exact.y)) << trial;
  }
}

// minimize λ subject to −(PA + AᵀP) − I ≻ 0 and λI − P ≻ 0 over (P, λ), A Hurwitz: every
// feasible P is ⪰ P_L, the solution of AᵀP + PA = −I, so λ* = λ_max(P_L) (`reference`, by
// Bartels–Stewart). `dense` has the Lyapunov block's Fk, `low` also its low-rank form of
// SetLyapunovTerms (with the margin F − ε·Diag(F)); y0 is strictly feasible.
struct LyapunovSdp {
  internal::SdpProblem dense, low;
  std::vector<std::pair<int, int>> entries;
  VectorXd y0;
  double reference = 0.0;
};

LyapunovSdp MakeLyapunovSdp(const MatrixXd& A, double eps) {
  LyapunovSdp out;
  const int N = static_cast<int>(A.rows());
  const MatrixXd PL = SolveContinuousLyapunov(A, MatrixXd::Identity(N, N)).P;
  out.reference = Eigen::SelfAdjointEigenSolver<MatrixXd>(PL).eigenvalues().maxCoeff();
  for (int i = 0; i < N; ++i)
    for (int j = i; j < N; ++j) out.entries.emplace_back(i, j);
  const int K = static_cast<int>(out.entries.size()) + 1;  // P's entries, then λ
  internal::SdpProblem& p = out.dense;
  p.c = VectorXd::Unit(K, K - 1);
  internal::AffineLmiBlock lyap, upper;
  lyap.F0 = -MatrixXd::Identity(N, N);
  upper.F0 = MatrixXd::Zero(N, N);
  for (int k = 0; k < K - 1; ++k) {
    const auto [i, j] = out.entries[static_cast<std::size_t>(k)];
    MatrixXd E = MatrixXd::Zero(N, N);
    E(i, j) = E(j, i) = 1.0;
    MatrixXd F = -(E * A + A.transpose() * E);
    F -= eps * MatrixXd(F.diagonal().asDiagonal());
    lyap.Fk.push_back(F);
    upper.Fk.push_back(-E);
  }
  lyap.Fk.push_back(MatrixXd::Zero(N, N));
  upper.Fk.push_back(MatrixXd::Identity(N, N));
  p.blocks = {lyap, upper};
  out.low = p;
  internal::SetLyapunovTerms(A, out.entries, eps, K, out.low.blocks[0]);
  out.y0.resize(K);  // 2·P_L (the Lyapunov block at I ≻ 0 for ε = 0), λ above it
  for (int k = 0; k < K - 1; ++k) {
    const auto [i, j] = out.entries[static_cast<std::size_t>(k)];
    out.y0[k] = 2.0 * PL(i, j) * (1.0 + 3.0 * eps);
  }
  out.y0[K - 1] = 3.0 * out.reference * (1.0 + 3.0 * eps);
  return out;
}

// A Hurwitz N × N matrix with ~60 % zero entries (as the balanced loop matrices are).
MatrixXd SparseHurwitz(int N, std::mt19937& rng) {
  MatrixXd A = MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      if (i == j || testing::Uniform(rng, 0.0, 1.0) < 0.4) A(i, j) = testing::Uniform(rng, -2, 2);
  A.diagonal().array() -= Eigen::EigenSolver<MatrixXd>(A).eigenvalues().real().maxCoeff() + 0.5;
  return A;
}

internal::SdpSummary SolveExact(internal::BarrierSdpSolver& solver, const internal::SdpProblem& p,
                                const VectorXd& y0,
                                const std::function<bool(const VectorXd&)>& stop = {}) {
  internal::SdpOptions o;
  o.relative_gap = 1e-9;
  o.objective_floor = 1.0;
  o.stop = stop;
  o.line_search = internal::SdpLineSearch::kExact;
  return solver.Solve(p, y0, o);
}

// The low-rank form of SetLyapunovTerms and the dense Fk give λ* = λ_max(P_L), and with a
// margin ε the two forms agree with each other; the margin terms of zero A entries are left
// out of the form (they add exactly nothing). The dense form's λ enters only the second
// block, the low-rank form's λ has no terms in the first: both forms' derivatives run over
// the variables that enter a block.
TEST(LmiBarrier, TheLowRankLyapunovFormMatchesTheDenseOneAndTheLyapunovBound) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    const MatrixXd A = SparseHurwitz(4 + trial % 3, rng);
    for (double eps : {0.0, 0.01}) {
      const LyapunovSdp sdp = MakeLyapunovSdp(A, eps);
      std::size_t terms = 0, expected = 0;
      for (const auto& t : sdp.low.blocks[0].terms) terms += t.size();
      for (const auto& [i, j] : sdp.entries)
        expected +=
            1 + (eps != 0.0 && A(j, i) != 0.0) + (i != j ? 1 + (eps != 0.0 && A(i, j) != 0.0) : 0);
      EXPECT_EQ(terms, expected) << trial;
      internal::BarrierSdpSolver solver;
      const internal::SdpSummary dense = SolveExact(solver, sdp.dense, sdp.y0);
      const internal::SdpSummary lowrank = SolveExact(solver, sdp.low, sdp.y0);
      ASSERT_TRUE(dense.converged() && lowrank.converged()) << trial << " eps " << eps;
      const double reference = sdp.reference;
      EXPECT_NEAR(lowrank.objective, dense.objective, 1e-8 * reference) << trial << " " << eps;
      if (eps == 0.0) {
        EXPECT_NEAR(lowrank.objective, reference, 1e-7 * reference) << trial;
      } else {
        EXPECT_GT(lowrank.objective, reference) << trial;  // a margin costs
      }
      EXPECT_TRUE(internal::LmiStrictlyFeasible(sdp.dense, lowrank.y)) << trial;
    }
  }
}

// LyapunovBasisTerm is −(BA + AᵀB) for B = e_ie_jᵀ + e_je_iᵀ (e_ie_iᵀ on the diagonal) to the
// last bit: the two products' entries are single terms, A's entries themselves.
TEST(LmiBarrier, TheLyapunovBasisTermIsTheProductForm) {
  std::mt19937 rng(3);
  MatrixXd A(5, 5);
  for (Eigen::Index k = 0; k < A.size(); ++k) A.data()[k] = testing::Uniform(rng, -3, 3);
  for (int i = 0; i < 5; ++i)
    for (int j = i; j < 5; ++j) {
      MatrixXd B = MatrixXd::Zero(5, 5);
      B(i, j) = B(j, i) = 1.0;
      const MatrixXd F = internal::LyapunovBasisTerm(A, i, j);
      EXPECT_TRUE(F == -(B * A + A.transpose() * B)) << i << " " << j;
      EXPECT_TRUE(F == F.transpose()) << i << " " << j;
    }
}

// The work buffers a solver keeps between SDPs carry nothing from one to the next: an SDP
// solved again after one of other sizes takes the same steps to the same point, bit for bit,
// and so does one whose callback solves another SDP on the same solver (which then gets
// buffers of its own) — with that inner SDP's answer its own, and equal to a fresh solver's.
TEST(LmiBarrier, TheSolversWorkBuffersCarryNothingBetweenSdps) {
  std::mt19937 rng(5);
  const LyapunovSdp a = MakeLyapunovSdp(SparseHurwitz(6, rng), 0.01);
  const LyapunovSdp b = MakeLyapunovSdp(SparseHurwitz(3, rng), 0.0);
  internal::BarrierSdpSolver solver;
  const internal::SdpSummary first = SolveExact(solver, a.low, a.y0);
  const internal::SdpSummary other = SolveExact(solver, b.dense, b.y0);
  ASSERT_TRUE(first.converged() && other.converged());
  const internal::SdpSummary again = SolveExact(solver, a.low, a.y0);
  EXPECT_EQ(again.iterations, first.iterations);
  EXPECT_TRUE(again.y == first.y);
  internal::BarrierSdpSolver fresh;
  const internal::SdpSummary alone = SolveExact(fresh, a.low, a.y0);
  EXPECT_TRUE(alone.y == first.y);
  int inner_calls = 0;
  internal::SdpSummary inner;
  const internal::SdpSummary nested = SolveExact(solver, a.low, a.y0, [&](const VectorXd&) {
    if (inner_calls++ == 0) inner = SolveExact(solver, b.dense, b.y0);
    return false;
  });
  EXPECT_GT(inner_calls, 0);
  EXPECT_EQ(nested.iterations, first.iterations);
  EXPECT_TRUE(nested.y == first.y);
  EXPECT_EQ(inner.iterations, other.iterations);
  EXPECT_TRUE(inner.y == other.y);
}

// SdpOptions::cancel ends a solve before a Newton step. Cut before each step of a full solve
// in turn, the summary is kCancelled after exactly that many steps, with no gap bound, its
// iterate strictly feasible and its objective (a minimum's) no better than the optimum; a
// phase one (an infeasible start) is cancelled alike, with no iterate.
TEST(LmiBarrier, TheCancelEndsTheSolveBeforeANewtonStep) {
  std::mt19937 rng(11);
  const LyapunovSdp a = MakeLyapunovSdp(SparseHurwitz(4, rng), 0.0);
  internal::BarrierSdpSolver solver;
  const internal::SdpSummary full = SolveExact(solver, a.low, a.y0);
  ASSERT_TRUE(full.converged());
  internal::SdpOptions o;
  o.relative_gap = 1e-9;
  o.objective_floor = 1.0;
  o.line_search = internal::SdpLineSearch::kExact;
  int checked = 0;
  for (int k = 0; k < full.iterations; ++k) {
    int polls = 0;
    o.cancel = [&] { return polls++ >= k; };
    const internal::SdpSummary r = solver.Solve(a.low, a.y0, o);
    EXPECT_TRUE(r.cancelled()) << k;
    EXPECT_EQ(r.iterations, k);
    EXPECT_FALSE(std::isfinite(r.gap_bound)) << k;
    EXPECT_TRUE(internal::LmiStrictlyFeasible(a.low, r.y)) << k;
    EXPECT_GE(r.objective, full.objective - full.gap_bound) << k;
    ++checked;
  }
  EXPECT_GE(checked, 10);
  VectorXd infeasible = a.y0;
  infeasible[infeasible.size() - 1] = -1.0;  // λ < 0: λI − P is not ≻ 0
  ASSERT_FALSE(internal::LmiStrictlyFeasible(a.low, infeasible));
  int polls = 0;
  o.cancel = [&] { return polls++ >= 2; };
  const internal::SdpSummary r = solver.Solve(a.low, infeasible, o);
  EXPECT_TRUE(r.cancelled());
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.y.size(), 0);
  EXPECT_EQ(internal::ToString(r.termination), "cancelled");
}

}  // namespace
}  // namespace adrcert
