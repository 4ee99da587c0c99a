// The optimized certificate's ω set from one SDP (certificate_search.h, OptimizedCertifiedEdge).
//
// Why one SDP suffices (docs/theory.md §4, §6, §7). In the scaled coordinates ζ̄ = [ē; z̄; ũ] of §4,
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
// The SDP is solved by the barrier method of numerics/sdp/barrier.h (with its exact line
// search) in balanced coordinates, with λ = ρ/ω0 around a reference ω0 so that ρ is of order one.
// The end point is a candidate: the P̄c, P̄o of the last iterate are re-verified by VerifyCertificate
// at the reported ω (backed off by growing factors where the margin test is too close to call), so
// the reported end is a verified certificate and, by the argument above, so is every smaller ω. The
// barrier's duality-gap bound gives the upper bracket: no block-diagonal certificate exists above
// ω0/(ρ − gap) (up to the solver's accuracy, as Exists' kRefuted).

#include "adrcert/analysis/certified_edge.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/spectral.h"
#include "analysis/lmi/optimized_edge.h"
#include "analysis/modal_axes.h"
#include "axis_gains.h"
#include "common/check.h"
#include "numerics/sdp/barrier.h"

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

namespace {

// The end: P̂ = diag(Ph_c, Ph_o, I) of the ω-free coordinates, re-verified by VerifyCertificate
// at ω0/ρ (as P = ω⁴P̂, γ = 1), backed off by growing factors where the margin test is too
// close to call. Sets out's status, omega, Pc, Po when one passes.
bool VerifyEnd(const Plant& plant, const ScaledGains& gains, const MatrixXd& Ph_c,
               const MatrixXd& Ph_o, double omega0, double rho, CertifiedEdge* out) {
  for (double backoff = 0.0; backoff <= 1e-2; backoff = backoff == 0.0 ? 1e-12 : backoff * 10.0) {
    const double w = omega0 / (rho * (1.0 + backoff));
    const double w4 = w * w * w * w;
    ScaledGains g = gains;
    g.omega = w;
    MatrixXd Pc = Ph_c * w4;
    MatrixXd Po = Ph_o * w4;
    if (VerifyCertificate(plant, g, Pc, Po).certified()) {
      out->status = CertifiedEdge::Status::kFound;
      out->omega = w;
      out->Pc = std::move(Pc);
      out->Po = std::move(Po);
      return true;
    }
  }
  return false;
}

CertifiedEdge FullEdge(const Plant& plant, const ScaledGains& gains, double omega_hi,
                       double omega_ref, const std::function<bool()>& cancel) {
  CertifiedEdge out;
  const int n = plant.n(), N = 6 * n;
  const double omega0 = omega_ref > 0.0 && std::isfinite(omega_ref)
                            ? std::min(omega_ref, omega_hi)
                            : std::min(1.0 / plant.T.maxCoeff(), omega_hi);
  const MatrixXd A0 = OmegaFreeDynamics(plant, gains, omega0);

  VectorXd Et = VectorXd::Zero(N);  // E (diagonal: the same in every diagonal coordinates)
  for (int i = 0; i < n; ++i) Et[5 * n + i] = 1.0 / plant.T[i];
  const double rho_min = omega0 / omega_hi;  // ω ≤ omega_hi: no claim beyond the range
  const internal::OptimizedEdgeLmi lmi(n, A0, Et, omega0, rho_min);
  const int m = lmi.variables() - 1;  // P'c, P'o entries; then ρ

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
    const internal::SdpProblem prob = lmi.Build(sigma);
    auto Main = [&](double r) {
      MatrixXd F = prob.blocks[0].F0;
      const VectorXd y = lmi.ToY(Ph, r, sigma);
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
  internal::SdpOptions so;
  so.relative_gap = 1e-8;
  so.objective_floor = rho_min;
  so.max_iterations = 300;
  so.centering_decrement = 1e-3;
  so.line_search = internal::SdpLineSearch::kExact;
  so.cancel = cancel;
  const internal::SdpSummary sol =
      internal::BarrierSdpSolver().Solve(lmi.Build(sigma), lmi.ToY(Ph, rho, sigma), so);
  out.newton_steps = sol.iterations;
  if (sol.cancelled()) {
    out.status = CertifiedEdge::Status::kUndecided;
    out.cancelled = true;
    return out;
  }
  if (!sol.feasible) {
    // Phase one found no point: no block-diagonal certificate at any ω ≤ omega_hi.
    out.status =
        sol.converged() ? CertifiedEdge::Status::kEmpty : CertifiedEdge::Status::kUndecided;
    return out;
  }
  out.converged = sol.converged();
  Ph = lmi.ToPhat(sol.y, sigma);
  rho = sol.y[m];
  if (VerifyEnd(plant, gains, Ph.topLeftCorner(2 * n, 2 * n), Ph.block(2 * n, 2 * n, 3 * n, 3 * n),
                omega0, rho, &out)) {
    out.reaches_range_end = rho <= rho_min * (1.0 + 1e-9);
    return out;
  }
  out.status = CertifiedEdge::Status::kUndecided;
  return out;
}

// The axes' symmetry (OptimizedCertifiedEdge with reduce_axes). In the û coordinates of the
// comment at the top, put w = Bû (the ẽ, z̄ coordinates unchanged). Then Bû' carries B·B⁻¹ = I
// in front of the (ē, z̄) terms, the C2B, C0B columns become C2, C0, and the lag term is
// −(ω)⁻¹BT⁻¹B⁻¹w. When every axis has the same lag τ and the same K̄ (one κ for all), every
// block of the ω-free dynamics is a one-axis block times I_n: Â0 − λE = (a − λe) ⊗ I_n in the
// (component, axis) ordering, a and e those of one axis with B = 1 and T = τ. The certificate
// P̂ = diag(P̄c, P̄o, I) becomes, in w, P_w = diag(P̄c, P̄o, M) with M = (BBᵀ)⁻¹ (wᵀMw = ûᵀû).
//   ⇐ A one-axis certificate p = diag(p_c, p_o, 1) lifts to P_w = p ⊗ M: the LMI matrix is
//     (p(a − λe) + (·)ᵀ) ⊗ M, negative definite as the Kronecker product of a negative and a
//     positive definite matrix; in û this is P̄c = p_c ⊗ M, P̄o = p_o ⊗ M, a scalar ũ block.
//   ⇒ An n-axis certificate, compressed to {x ⊗ v : x ∈ R⁶} for any v ≠ 0, gives the one-axis
//     matrix p(v)_ij = (e_i ⊗ v)ᵀP_w(e_j ⊗ v): block-diagonal with ũ entry vᵀMv > 0, and
//     (x ⊗ v)ᵀ(P_w((a − λe) ⊗ I) + (·)ᵀ)(x ⊗ v) = xᵀ(p(v)(a − λe) + (·)ᵀ)x < 0 for x ≠ 0.
//     Divided by vᵀMv it is a one-axis certificate.
// So the n-axis LMI is feasible at λ exactly where the one-axis one is: the same λ*, the same
// ω_c, whatever B is. When B is diagonal instead (any T_i, K̄_i), the same compression with
// v = e_i, and the block-diagonal assembly for the converse, give ω_c = min_i of the one-axis
// edges (each axis with B = 1 again: for one axis w = bû removes b; its lift is P̄ / b²); the
// axis certificates, each valid below its own edge (the same P̂), are assembled at the
// smallest edge. The lift is then re-verified on the n-axis plant (VerifyEnd): where that
// fails (e.g. an M too ill-conditioned for the margin test) the full SDP runs instead. The
// one-axis dual's bound is the n-axis one by ⇒, so `converged` carries over (the binding
// axis's).
bool SameAxes(const Plant& plant, const ScaledGains& g, int i, int j) {
  return plant.T[i] == plant.T[j] && internal::SameAxisGains(g, i, j);
}

// Axis i alone with B = 1 (the one-axis problem of the comment above).
CertifiedEdge AxisEdge(const Plant& plant, const ScaledGains& gains, int i, double omega_hi,
                       double omega_ref, const std::function<bool()>& cancel) {
  const Plant p = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, plant.T[i]));
  return FullEdge(p, internal::OneAxisGains(gains, i), omega_hi, omega_ref, cancel);
}

// Up to this many axes, coupled axes that split only in modal coordinates keep the full SDP
// (the answers computed before stay).
constexpr int kMaxAxesEdgeWhole = 8;

// kFound/kEmpty from the one-axis SDPs, std::nullopt where the full SDP must answer (or the
// caller cancelled: `cancelled` set in *cut).
std::optional<CertifiedEdge> ReducedEdge(const Plant& plant, const ScaledGains& gains,
                                         double omega_hi, double omega_ref,
                                         const std::function<bool()>& cancel, bool* cut) {
  const int n = plant.n();
  bool identical = true;
  for (int i = 1; i < n && identical; ++i) identical = SameAxes(plant, gains, 0, i);
  const bool diagonal =
      (plant.B - MatrixXd(plant.B.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  // Modal: B_model = B with alike K̄ splits the loop into one-axis loops with B = 1 in
  // ẽ = B⁻¹e, z̃̃ = B⁻¹z̃ (ũ, and so the ω-free scaling D, unchanged; docs/theory.md §11
  // "modal axes"). The compression ⇒ and the block-diagonal assembly ⇐ of the decoupled case
  // hold there with v = the modal axis, so ω_c is the smallest edge over the distinct lags.
  const bool modal =
      !identical && !diagonal && n > kMaxAxesEdgeWhole && internal::ModalPlant(plant, gains);
  if (!identical && !diagonal && !modal) return std::nullopt;
  CertifiedEdge out;
  out.reduction = identical ? CertifiedEdge::Reduction::kIdenticalAxes
                  : modal   ? CertifiedEdge::Reduction::kModalAxes
                            : CertifiedEdge::Reduction::kDecoupledAxes;
  MatrixXd Ph_c = MatrixXd::Zero(2 * n, 2 * n), Ph_o = MatrixXd::Zero(3 * n, 3 * n);
  // An axis edge (or the empty answer, which holds for n axes by ⇒); false: no reduction.
  auto Accept = [&](const CertifiedEdge& e) {
    out.newton_steps += e.newton_steps;
    if (e.cancelled) *cut = true;
    if (e.status == CertifiedEdge::Status::kEmpty) {
      out.status = e.status;
      out.converged = e.converged;
    }
    return e.status == CertifiedEdge::Status::kFound || e.status == CertifiedEdge::Status::kEmpty;
  };
  if (identical) {
    // M = (BBᵀ)⁻¹ = XᵀX, X = B⁻¹. Where the lift fails the verification (its scale-free margin
    // is about the axis SDP's times the Jacobi-scaled λ_min of M: cond(B) = 100 already loses
    // it), the full SDP answers; an axis SDP run with the margin divided by that λ_min ends
    // lower than the full SDP (7e-7 at cond(B) = 100), so it is not tried.
    const MatrixXd X = plant.B.fullPivLu().solve(MatrixXd::Identity(n, n));
    MatrixXd M = X.transpose() * X;
    M = (0.5 * (M + M.transpose())).eval();
    const CertifiedEdge e = AxisEdge(plant, gains, 0, omega_hi, omega_ref, cancel);
    if (!Accept(e)) return std::nullopt;
    if (e.status == CertifiedEdge::Status::kEmpty) return out;
    const double w4 = std::pow(e.omega, 4);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) Ph_c.block(a * n, b * n, n, n) = (e.Pc(a, b) / w4) * M;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) Ph_o.block(a * n, b * n, n, n) = (e.Po(a, b) / w4) * M;
    if (!VerifyEnd(plant, gains, Ph_c, Ph_o, e.omega, 1.0, &out)) return std::nullopt;
    out.converged = e.converged;
    out.reaches_range_end = e.reaches_range_end;
    return out;
  }
  // Decoupled (or modal): one SDP per distinct axis, the certificates assembled at the
  // smallest edge.
  std::vector<CertifiedEdge> axis;
  std::vector<int> solved_as(static_cast<std::size_t>(n));
  int binding = 0;
  for (int i = 0; i < n; ++i) {
    int j = 0;
    while (j < i && !SameAxes(plant, gains, i, j)) ++j;
    solved_as[static_cast<std::size_t>(i)] =
        j == i ? static_cast<int>(axis.size()) : solved_as[static_cast<std::size_t>(j)];
    if (j == i) {
      axis.push_back(AxisEdge(plant, gains, i, omega_hi, omega_ref, cancel));
      if (!Accept(axis.back())) return std::nullopt;
      if (axis.back().status == CertifiedEdge::Status::kEmpty) return out;
      if (axis.back().omega < axis[static_cast<std::size_t>(binding)].omega)
        binding = static_cast<int>(axis.size()) - 1;
    }
  }
  const CertifiedEdge& top = axis[static_cast<std::size_t>(binding)];
  for (int i = 0; i < n; ++i) {
    const CertifiedEdge& e = axis[static_cast<std::size_t>(solved_as[static_cast<std::size_t>(i)])];
    const double b = modal ? 1.0 : plant.B(i, i), s = 1.0 / (std::pow(e.omega, 4) * b * b);
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 2; ++c) Ph_c(a * n + i, c * n + i) = e.Pc(a, c) * s;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) Ph_o(a * n + i, c * n + i) = e.Po(a, c) * s;
  }
  if (modal) {  // the modal axes' P̂ carried back: SᵀP̂S, S = B⁻¹ on ẽ and z̃̃
    Ph_c = internal::FromModal(plant.B, Ph_c, 2);
    Ph_o = internal::FromModal(plant.B, Ph_o, 3);
  }
  if (!VerifyEnd(plant, gains, Ph_c, Ph_o, top.omega, 1.0, &out)) return std::nullopt;
  out.converged = top.converged;
  out.reaches_range_end = top.reaches_range_end;  // the smallest edge at omega_hi: all are
  return out;
}

}  // namespace

CertifiedEdge OptimizedCertifiedEdge(const Plant& plant, const ScaledGains& gains, double omega_hi,
                                     double omega_ref, bool reduce_axes,
                                     const std::function<bool()>& cancel) {
  internal::CheckGainsMatchPlant(gains.n(), plant.n());
  internal::CheckPositive(omega_hi, "omega_hi");
  if (!plant.model_matches()) return {};  // kNotApplicable
  if (reduce_axes && plant.n() > 1) {
    bool cut = false;
    if (std::optional<CertifiedEdge> r =
            ReducedEdge(plant, gains, omega_hi, omega_ref, cancel, &cut))
      return *r;
    if (cut) {
      CertifiedEdge out;
      out.status = CertifiedEdge::Status::kUndecided;
      out.cancelled = true;
      return out;
    }
  }
  return FullEdge(plant, gains, omega_hi, omega_ref, cancel);
}

}  // namespace adrcert
