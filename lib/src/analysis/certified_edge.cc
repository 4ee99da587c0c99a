// The optimized certificate's ω set from one SDP (certificate_search.h, OptimizedCertifiedEdge).
//
// Why one SDP suffices (MATH.md §4, §6, §7). In the scaled coordinates ζ̄ = [ē; z̄; ũ] of §4,
// substitute û = ω⁻²ũ. Every block of A_s then carries exactly one factor ω:
//   ē' = ω(κH̄c ē + κ⁻¹W̄1Δ3(κ) z̄ + κ⁻¹C2B û),   z̄' = ω(H̄o z̄ + C0B û),
//   û' = ω(−(ωT)⁻¹û + B⁻¹(κ³K̄cH̄c ē + (κK̄cW̄1Δ3(κ) + W̄2Δ3(κ)H̄o) z̄)),
// so A_s(ω) = ω·D⁻¹(Â0 − ω⁻¹E)D with D = diag(I, I, ω⁻²I), E = diag(0, 0, T⁻¹) and Â0
// independent of ω. The certificate P = diag(P̄c, P̄o, γI) is, in û, P̂ = diag(P̄c, P̄o, γ̂I)
// (γ̂ = γω⁴: block-diagonal with a scalar ũ block again), and PA_s + A_sᵀP ≺ 0 iff
//   G(P̂) + 2ω⁻¹γ̂E ≻ 0,   G(P̂) = −(P̂Â0 + Â0ᵀP̂),   P̂ ≻ 0,
// with P̂E = γ̂E since E lives on the ũ block. The condition is homogeneous in P̂: fix γ̂ = 1.
// It is then affine in (P̄c, P̄o, λ = ω⁻¹), and λE ⪰ 0: a certificate at λ is one at every
// λ' ≥ λ (the same P̂). The set of ω with a block-diagonal certificate is therefore the
// interval (0, ω_c), ω_c = 1/λ*, λ* = inf λ over the LMI — one linear SDP in (P̄c, P̄o, λ).
// (The monotonicity in T of §6 is the same fact read at fixed ω.) The robust and sampled
// sets do not inherit this: a friction slope (units 1/s) or a sample period does not scale
// with ω, so those sets keep their scans (robust_certificate.h, sampled_loop.h).
//
// The SDP is solved by the barrier method of numerics/lmi_barrier.h (with its exact line
// search) in balanced coordinates, with λ = ρ/ω0 around a reference ω0 so that ρ is of order one.
// The end point is a candidate: the P̄c, P̄o of the last iterate are re-verified by VerifyCertificate
// at the reported ω (backed off by growing factors where the margin test is too close to call), so
// the reported end is a verified certificate and, by the argument above, so is every smaller ω. The
// barrier's duality-gap bound gives the upper bracket: no block-diagonal certificate exists above
// ω0/(ρ − gap) (up to the solver's accuracy, as Feasibility's kInfeasible).

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/spectral.h"
#include "check.h"
#include "numerics/lmi_barrier.h"

namespace adrcert {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Â0 of the comment above, from A_s at ω0: Â0 = D A_s(ω0) D⁻¹/ω0 + ω0⁻¹E.
MatrixXd OmegaFreeDynamics(const Plant& plant, const ScaledGains& gains, double omega0) {
  const int n = plant.n();
  ScaledGains g = gains;
  g.omega = omega0;
  MatrixXd A = ScaledErrorDynamicsMatrix(plant, g) / omega0;
  // D = diag(I, I, ω0⁻²I): rows of û scaled by ω0⁻², columns by ω0².
  A.bottomRows(n) /= omega0 * omega0;
  A.rightCols(n) *= omega0 * omega0;
  for (int i = 0; i < n; ++i) A(5 * n + i, 5 * n + i) += 1.0 / (omega0 * plant.T[i]);
  return A;
}

}  // namespace

std::string_view ToString(CertifiedEdge::Status s) {
  return NameByIndex(s, {"found", "empty", "undecided", "not_applicable"});
}

CertifiedEdge OptimizedCertifiedEdge(const Plant& plant, const ScaledGains& gains, double omega_hi,
                                     double omega_ref) {
  internal::CheckGainsMatchPlant(gains.n(), plant.n());
  internal::CheckPositive(omega_hi, "omega_hi");
  CertifiedEdge out;
  if (!plant.model_matches()) return out;  // kNotApplicable
  const int n = plant.n(), N = 6 * n;
  const double omega0 = omega_ref > 0.0 && std::isfinite(omega_ref)
                            ? std::min(omega_ref, omega_hi)
                            : std::min(1.0 / plant.T.maxCoeff(), omega_hi);
  const MatrixXd A0 = OmegaFreeDynamics(plant, gains, omega0);

  VectorXd Et = VectorXd::Zero(N);  // E (diagonal: the same in every diagonal coordinates)
  for (int i = 0; i < n; ++i) Et[5 * n + i] = 1.0 / plant.T[i];
  // Variables: the upper triangles of P'c (2n) and P'o (3n), then ρ (λ = ρ/ω0).
  std::vector<std::pair<int, int>> vars;
  for (int b0 : {0, 2 * n}) {
    const int size = b0 == 0 ? 2 * n : 3 * n;
    for (int i = 0; i < size; ++i)
      for (int j = i; j < size; ++j) vars.emplace_back(b0 + i, b0 + j);
  }
  const int m = static_cast<int>(vars.size());
  const double rho_min = omega0 / omega_hi;  // ω ≤ omega_hi: no claim beyond the range

  // The SDP in coordinates x' = Σx (Σ diagonal, one scalar σ_u on the ũ block so that its
  // block stays a multiple of I): A' = ΣA0Σ⁻¹, P' = Σ⁻¹P̂Σ⁻¹, γ' = 1/σ_u².
  auto Build = [&](const VectorXd& sigma) {
    const double su = sigma[5 * n];
    const double gamma_u = 1.0 / (su * su);
    const MatrixXd A = sigma.asDiagonal() * A0 * sigma.cwiseInverse().asDiagonal();
    internal::LmiProblem prob;
    prob.c = VectorXd::Zero(m + 1);
    prob.c[m] = 1.0;
    internal::AffineLmiBlock main;  // G(P') + 2(ρ/ω0)γ'E ≻ 0, with a margin
    MatrixXd J = MatrixXd::Zero(N, N);
    J.bottomRightCorner(n, n).setIdentity();
    J *= gamma_u;
    main.F0 = -(J * A + A.transpose() * J);
    main.Fk.resize(m + 1);
    for (int k = 0; k < m; ++k) {
      MatrixXd B = MatrixXd::Zero(N, N);
      B(vars[k].first, vars[k].second) = B(vars[k].second, vars[k].first) = 1.0;
      main.Fk[k] = -(B * A + A.transpose() * B);
    }
    main.Fk[m] = (2.0 * gamma_u / omega0) * Et.asDiagonal();
    // F − ε·Diag(F) ≻ 0 (affine too) is λ_min(D F D) > ε for D = Diag(F)^-½: the scale-free
    // test of CheckPositiveDefinite, which diagonal congruences leave unchanged. ε = 3× its
    // margin, so the end point passes VerifyCertificate.
    const double eps = 3.0 * kDefaultPositiveDefiniteMargin;
    main.F0 -= eps * MatrixXd(main.F0.diagonal().asDiagonal());
    for (MatrixXd& F : main.Fk) F -= eps * MatrixXd(F.diagonal().asDiagonal());
    // Low-rank form for the Newton derivatives (lmi_barrier.h, SetLyapunovTerms); ρ gives
    // diagonal terms.
    internal::SetLyapunovTerms(A, vars, eps, m + 1, main);
    for (int i = 0; i < n; ++i)
      main.terms[m].push_back(
          {5 * n + i, 5 * n + i, (1.0 - eps) * gamma_u / omega0 * Et[5 * n + i]});
    prob.blocks.push_back(std::move(main));
    for (int b0 : {0, 2 * n}) {  // P'c ≻ 0, P'o ≻ 0
      const int size = b0 == 0 ? 2 * n : 3 * n;
      internal::AffineLmiBlock blk;
      blk.F0 = MatrixXd::Zero(size, size);
      blk.Fk.assign(m + 1, MatrixXd::Zero(size, size));
      // Low-rank form too (Z = I: entry (i, j) is e_ie_jᵀ + e_je_iᵀ, ½·2e_ie_iᵀ on the
      // diagonal): dense, these two blocks' Gram products cost O(m²(2n)²) and dominated the
      // Newton step for n ≥ 4.
      blk.Z = MatrixXd::Identity(size, size);
      blk.terms.resize(static_cast<std::size_t>(m + 1));
      for (int k = 0; k < m; ++k) {
        const int i = vars[k].first - b0, j = vars[k].second - b0;
        if (i < 0 || j < 0 || i >= size || j >= size) continue;
        blk.Fk[k](i, j) = blk.Fk[k](j, i) = 1.0;
        blk.terms[static_cast<std::size_t>(k)].push_back({i, j, i == j ? 0.5 : 1.0});
      }
      prob.blocks.push_back(std::move(blk));
    }
    internal::AffineLmiBlock lower;  // ρ > ρ_min
    lower.F0 = MatrixXd::Constant(1, 1, -rho_min);
    lower.Fk.assign(m + 1, MatrixXd::Zero(1, 1));
    lower.Fk[m](0, 0) = 1.0;
    prob.blocks.push_back(std::move(lower));
    return prob;
  };
  auto ToY = [&](const MatrixXd& Ph, double rho, const VectorXd& sigma) {
    VectorXd y(m + 1);
    for (int k = 0; k < m; ++k)
      y[k] = Ph(vars[k].first, vars[k].second) / (sigma[vars[k].first] * sigma[vars[k].second]);
    y[m] = rho;
    return y;
  };
  auto ToPhat = [&](const VectorXd& y, const VectorXd& sigma) {
    MatrixXd Ph = MatrixXd::Zero(5 * n, 5 * n);
    for (int k = 0; k < m; ++k) {
      const auto [i, j] = vars[k];
      Ph(i, j) = Ph(j, i) = y[k] * sigma[i] * sigma[j];
    }
    return Ph;
  };

  // A strictly feasible start without phase one: the paper's P̄c (Q̄ = I) and β·P̄o with β
  // grown until the (ē, z̄) block of the LMI is positive definite, then ρ from the Schur
  // complement of the ũ block (which ρ alone raises). The barrier runs in coordinates where
  // that start has a unit diagonal.
  VectorXd d;
  Balance(A0, &d);  // Balanced = D⁻¹ A0 D: x' = D⁻¹x
  VectorXd sigma = d.cwiseInverse();
  sigma.tail(n).setConstant(std::exp(sigma.tail(n).array().log().mean()));
  const ScaledLyapunovPair lp = SolveScaledLyapunov(gains, IdentityWeights(n));
  MatrixXd Ph = MatrixXd::Zero(5 * n, 5 * n);
  Ph.topLeftCorner(2 * n, 2 * n) = lp.Pc;
  double rho = std::max(1.0, 2.0 * rho_min);
  {
    const internal::LmiProblem prob = Build(sigma);
    auto Main = [&](double r) {
      MatrixXd F = prob.blocks[0].F0;
      const VectorXd y = ToY(Ph, r, sigma);
      for (int k = 0; k <= m; ++k) F += y[k] * prob.blocks[0].Fk[k];
      return MatrixXd(0.5 * (F + F.transpose()));
    };
    for (double beta = 1.0; beta < 1e150; beta *= 4.0) {
      Ph.block(2 * n, 2 * n, 3 * n, 3 * n) = beta * lp.Po;
      const MatrixXd F = Main(0.0);
      Eigen::LLT<MatrixXd> llt(F.topLeftCorner(5 * n, 5 * n));
      if (llt.info() != Eigen::Success) continue;
      const MatrixXd S = F.bottomRightCorner(n, n) -
                         F.bottomLeftCorner(n, 5 * n) * llt.solve(F.topRightCorner(5 * n, n));
      const VectorXd dr = prob.blocks[0].Fk[m].bottomRightCorner(n, n).diagonal();
      const MatrixXd Sn = dr.cwiseSqrt().cwiseInverse().asDiagonal() * (-S) *
                          dr.cwiseSqrt().cwiseInverse().asDiagonal();
      const double need = Sn.selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
      rho = std::max({2.0 * need, need + 1.0, 2.0 * rho_min});
      break;
    }
  }
  for (int i = 0; i < 5 * n; ++i) sigma[i] = std::sqrt(Ph(i, i));
  // Each centering ends at λ² < 1e-3, the barrier's own test for a central point (its gap
  // bound): further quadratic steps only polish points that t then leaves.
  const internal::LmiSolution sol =
      internal::SolveLmi(Build(sigma), ToY(Ph, rho, sigma), 1e-8, /*objective_floor=*/rho_min,
                         /*max_newton_steps=*/300, {}, /*centering_decrement=*/1e-3,
                         /*initial_gap=*/0.0, /*exact_line_search=*/true);
  out.newton_steps = sol.newton_steps;
  if (!sol.feasible) {
    // Phase one found no point: no block-diagonal certificate at any ω ≤ omega_hi.
    out.status = sol.converged ? CertifiedEdge::Status::kEmpty : CertifiedEdge::Status::kUndecided;
    return out;
  }
  out.converged = sol.converged;
  Ph = ToPhat(sol.y, sigma);
  rho = sol.y[m];
  for (double backoff = 0.0; backoff <= 1e-2; backoff = backoff == 0.0 ? 1e-12 : backoff * 10.0) {
    const double w = omega0 / (rho * (1.0 + backoff));
    const double w4 = w * w * w * w;
    ScaledGains g = gains;
    g.omega = w;
    const MatrixXd Pc = Ph.topLeftCorner(2 * n, 2 * n) * w4;
    const MatrixXd Po = Ph.block(2 * n, 2 * n, 3 * n, 3 * n) * w4;
    if (VerifyCertificate(plant, g, Pc, Po).certified()) {
      out.status = CertifiedEdge::Status::kFound;
      out.omega = w;
      out.Pc = Pc;
      out.Po = Po;
      out.reaches_range_end = rho <= rho_min * (1.0 + 1e-9);
      return out;
    }
  }
  out.status = CertifiedEdge::Status::kUndecided;
  return out;
}

}  // namespace adrcert
