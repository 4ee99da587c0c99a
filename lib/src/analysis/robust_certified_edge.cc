// The certified robust ω set from one SDP per axis (robust_certificate.h, RobustCertifiedEdge).
//
// Why one SDP suffices where it applies (docs/theory.md §11; the nominal argument is in
// certified_edge.cc). Take one axis, no friction or compensation slope and T_lo = 0, so that
// the vertices of the box differ only in the plant gain s and all carry τ = 1/T_hi
// (robust_coordinates.h). In ξ = [x1 x2 ẑ1 ẑ2 ẑ3 ũ] the physical gains are K1 = k1ω,
// K2 = k2ω², K3 = k3ω³, Kp = kp(κω)², Kd = kd·κω, and with S(ω) = diag(1, ω⁻¹, 1, ω⁻¹, ω⁻², ω⁻²)
// every entry of S A_v S⁻¹ carries exactly one factor ω except the lag's −τ on the ũ
// diagonal:
//   A_v(ω) = ω·S⁻¹(Â_v − ω⁻¹τ E)S,   E = e_ũe_ũᵀ,   Â_v independent of ω
// (x1' = x2, x2' = sB(v − ũ) with v ~ Kp ẑ1/B0, ũ' = −B0⁻¹(Kp ẑ1' + Kd ẑ2' + ẑ3') − τũ, each
// term scaling as the S-weights say; the test checks Â_v at two ω). The certificate of
// robust_certificate.h with T_lo = 0 is ũ-decoupled, P = blkdiag(P5, d), d > 0. In x̂ = Sξ,
// P̂ = S⁻¹PS⁻¹ has the same structure, and A_vᵀP + PA_v ≺ 0 iff
//   G_v(P̂) + 2ω⁻¹τ d E ≻ 0,   G_v(P̂) = −(P̂Â_v + Â_vᵀP̂),
// using P̂E = dE. The condition is homogeneous in P̂: fix d = 1. It is then affine in
// (P5, λ = ω⁻¹) and the λ-term is ⪰ 0, so a certificate at λ is one at every λ' ≥ λ (the same
// P̂): the certified set is (0, ω_c), ω_c = 1/λ*, λ* = inf λ over one linear SDP in (P5, λ) —
// with one block per s-vertex. Independent axes (diagonal B_ref, B_model) are independent
// loops: the set is the intersection, (0, min_i ω_c,i). It does not hold for a friction or
// compensation slope (units 1/s, not scaled by ω), for T_lo > 0 (P is full and the τ-term
// −τ(EP + PE) is indefinite) or for coupled axes with a lag each (one d per axis: λ·d is
// bilinear); those sets keep the scan.
//
// The SDP is solved by the barrier method of numerics/sdp/barrier.h (with its exact line
// search) in balanced coordinates with λ = ρ/ω0 (ω0 a reference ω, so that ρ is of order one), from
// a strictly feasible start where one exists (P5 from the Lyapunov equation of the centre's
// lag-free block, scaled to minimize the ρ it needs, ρ from the Schur complement of the ũ entry;
// else its phase one). Unlike the nominal SDP, this one is degenerate at its optimum: P5 tends to a
// nearly singular matrix (eigenvalues 1e-8 of its largest on the paper plant) and the LMI loses
// rank two, so the barrier stalls about 1e-6 short of λ* (200 Newton steps: more do not help)
// (neither it nor DSDP reaches a 1e-8 gap; bounding cond(P) moves the optimum by far more). The end
// is therefore a verified lower bracket of ω_c, which RobustCertifiedOmegaIntervals closes with the
// existence test. It is a candidate until verified: P is mapped back to ξ at the reported ω and
// every vertex block is re-verified by CheckPositiveDefinite with the margin (backing off by
// growing factors where it is too close to call), so the reported end is a verified certificate
// and, by the argument above, so is every smaller ω.
//
// One vertex per axis (no s range: the default box of a scenario): λ* in closed form. Write Â =
// [A11 b; cᵀ a22] (ũ last). With P̂ = blkdiag(P5, 1) the condition reads
//   [ A11ᵀP5 + P5A11   P5b + c ]
//   [ (P5b + c)ᵀ      −r      ]  ≺ 0,   r = 2(λτ − a22),
// the KYP form of numerics/kyp.h: with A11 (the lag-free loop) Hurwitz a P5 exists, and is
// ≻ 0, iff 2 Re H(jν) < r for all ν ∈ ℝ ∪ {∞}, H(s) = cᵀ(sI − A11)⁻¹b. So
//   λ* = (a22 + max(0, sup_ν Re H(jν)))/τ,   ω_c = 1/λ*,
// exactly (the lossless S-procedure of one scalar block). The supremum comes from the
// level-set iteration. The other side is proved by the witness ν* of the supremum: at
// λ = (a22 + Re H(jν*))/τ the vector [(jν*I − A11)⁻¹b; 1] makes the quadratic form above ≥ 0
// for every P5, so no certificate exists at ω > 1/λ (RobustEdge::omega_upper, up to the
// round-off of one complex solve). A certificate with the verification margin still needs
// the SDP: the Riccati solutions of the KYP lemma are extreme points of the feasible set (the
// matrix above is then rank one plus qI, and q ≤ slack/max|x(jν)|² is tiny near λ*), so
// their margin is far below the slack. But the SDP starts from the Riccati solution at
// λ ≈ λ*(1 + 1e-4 … 1e-1) (instead of its Lyapunov start, often decades above), runs with
// 1.5× the verification margin instead of 3×, and stops once ρ ≤ ρ*(1 + 3e-7): its
// verified end and omega_upper then bracket ω_c to 1e-6 and the existence test is not run
// (RobustCertifiedOmegaIntervals). The Riccati weight is shaped (numerics/kyp.h,
// ShapedKypWeight): small only on the two directions of x(jν*), where every solution near λ* is
// nearly singular, so that the start is an extreme point in those two directions only. From qI
// the first centring crawled (32 of the default scenario's 39 Newton steps); from the shaped
// weight the edge takes ~20.
//
// Coupled axes that are alike (one T_hi, one s range for all, B_model = B_ref = B0, one K̄):
// one SDP too, the one-axis one. In w = B0ũ the loop at a vertex reads x2' = s(B0v) − s·w,
// ẑ2' = … + B0v, w' = B0v' − B0T⁻¹B0⁻¹w = B0v' − τw with B0v = −Kpẑ1 − Kdẑ2 − ẑ3: every block
// is the one-axis block (B_ref = B_model = 1) times Iₙ, A_v = a_v ⊗ Iₙ. A one-axis certificate
// p lifts to p ⊗ M, M = (B0B0ᵀ)⁻¹ (the LMI matrix is then the one-axis one ⊗ M, and the ũ
// block of Tᵀ(p ⊗ M)T, T = blkdiag(I, B0), is p_ũũ·I: still ũ-decoupled); compressing an
// n-axis certificate (any diagonal D) to {x ⊗ v} gives a one-axis one at the same vertex,
// as in certified_edge.cc. So the edge, and the KYP witness bound, are the one-axis ones. The
// lift is re-verified on the n-axis box (its scale-free margin can be smaller than the
// one-axis one by the Jacobi-scaled λ_min of M, AlikeAxesEdge); where it fails, the edge is
// undecided and the bisection of robust_certificate.cc answers as for other coupled boxes.

#include "adrcert/analysis/robust_certified_edge.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "../numerics/kyp.h"
#include "../numerics/sdp/barrier.h"
#include "adrcert/analysis/robust_certificate.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "analysis/lmi/robust_edge.h"
#include "axis_gains.h"
#include "common/check.h"
#include "robust_coordinates.h"
#include "robust_unchecked.h"

namespace adrcert {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr int kN = 6;   // one axis: ξ = [x1 x2 ẑ1 ẑ2 ẑ3 ũ]
constexpr int kU = 5;   // the ũ index
constexpr int kM = 15;  // upper triangle of P5
// S(ω) of the comment above: ξ̂ = S ξ.
VectorXd OmegaWeights(double omega) {
  VectorXd w(kN);
  w << 1.0, 1.0 / omega, 1.0, 1.0 / omega, 1.0 / (omega * omega), 1.0 / (omega * omega);
  return w;
}

struct AxisEdge {
  RobustEdge::Status status = RobustEdge::Status::kUndecided;
  double rho = 0.0;
  bool converged = false;
  MatrixXd Phat;  // P̂ in ξ̂ (P̂(ũ, ũ) > 0)
  int steps = 0;
};

// The mean of the vertices' Â at ω0, lag included.
MatrixXd CentreOf(const std::vector<MatrixXd>& Ahat, double tau, double omega0) {
  MatrixXd centre = MatrixXd::Zero(kN, kN);
  for (const MatrixXd& A : Ahat) centre += A / static_cast<double>(Ahat.size());
  centre(kU, kU) -= tau / omega0;
  return centre;
}

// Diagonal balancing of `centre`: coordinates y = C x̂, C = diag(c).
VectorXd BalancingOf(const MatrixXd& centre) {
  VectorXd d;
  Balance(centre, &d);  // D⁻¹ centre D
  return d.cwiseInverse();
}

// What the KYP condition says of one vertex (the comment at the top), in ρ = ω0·λ.
struct FrequencyEdge {
  bool ok = false;     // A11 Hurwitz and the level-set iteration settled
  double rho_c = 0.0;  // ω0·λ*: no certificate at ρ < rho_c (0: λ* ≤ 0, no bound)
  bool has_start = false;
  MatrixXd P5y;          // a Riccati solution in the coordinates of BalancingOf(CentreOf(·)),
  double rho_start = 0;  // strictly feasible at ρ = rho_start with 10× the margin
};

FrequencyEdge EdgeByFrequency(const MatrixXd& Ahat, double tau, double omega0, double rho_min,
                              double margin) {
  FrequencyEdge out;
  const VectorXd c = BalancingOf(CentreOf({Ahat}, tau, omega0));
  const MatrixXd Ay = c.asDiagonal() * Ahat * c.cwiseInverse().asDiagonal();
  const MatrixXd A11 = Ay.topLeftCorner(kU, kU);
  const VectorXd b = Ay.col(kU).head(kU), cv = Ay.row(kU).head(kU).transpose();
  const double a22 = Ay(kU, kU);
  const internal::RealPartPeak peak = internal::SupRealPart(A11, b, cv);
  if (!peak.ok) return out;
  out.ok = true;
  const double gamma = std::max(peak.value, 0.0);  // sup over ν ∈ ℝ ∪ {∞} (H(j∞) = 0)
  const double lambda_c = (a22 + gamma) / tau;
  if (lambda_c > 0.0) out.rho_c = omega0 * lambda_c;
  // A start for the SDP: the Riccati solution at λ = λ* + δ·scale for the smallest δ in
  // 1e-4 … 1e-1 where it passes 10× the verification margin in the SDP's coordinates
  // (Riccati solutions are extreme points of the feasible set: their margin is far below δ).
  const double lambda_min = rho_min / omega0;
  const double scale = std::max(std::abs(lambda_c), (std::abs(a22) + gamma) / tau);
  const double gain2 = peak.peak_gain_squared;
  if (!(scale > 0.0) || !std::isfinite(scale) || !(gain2 > 0.0) || !std::isfinite(gain2))
    return out;
  MatrixXd E = MatrixXd::Zero(kN, kN);
  E(kU, kU) = 1.0;
  for (double delta = 1e-4; delta <= 0.11; delta *= 10.0) {
    const double lambda = std::max(lambda_c + delta * scale, lambda_min);
    const double slack = tau * (lambda - lambda_c);  // r/2 − sup Re H
    const double r = 2.0 * (lambda * tau - a22);
    // q|x(jν)|² ≤ slack/2 < r/2 − Re H(jν) on the grid: the Riccati equation stays solvable.
    // The shaped weight first (its solution is far better centred: the SDP's first centring
    // took 32 of its 39 Newton steps from the qI solution on the default scenario; from the
    // shaped one the whole edge takes 20). qI only where the shaped equation has no solution: a
    // shaped solution that fails the margin says that qI's, less central, would too.
    const double q = 0.5 * slack / gain2;
    std::vector<MatrixXd> weights;
    if (auto W = internal::ShapedKypWeight(A11, b, cv, r, peak.nu, q, 0.8))
      weights.push_back(std::move(*W));
    weights.push_back(q * MatrixXd::Identity(kU, kU));
    std::optional<MatrixXd> P5;
    for (const MatrixXd& Q : weights) {
      std::optional<MatrixXd> X = internal::KypRiccati(A11, b, cv, r, Q);
      if (!X) continue;
      MatrixXd Py = MatrixXd::Zero(kN, kN);
      Py.topLeftCorner(kU, kU) = *X;
      Py(kU, kU) = 1.0;
      const MatrixXd M = -(Ay.transpose() * Py + Py * Ay) + 2.0 * lambda * tau * E;
      const double m = 10.0 * margin;
      if (CheckPositiveDefinite(Py, m).positive_definite &&
          CheckPositiveDefinite(M, m).positive_definite)
        P5 = std::move(X);
      break;
    }
    if (!P5) continue;
    out.has_start = true;
    out.P5y = *P5;
    out.rho_start = omega0 * lambda;
    return out;
  }
  return out;
}

// One axis: the vertex matrices Â_v (ω-free, ũ diagonal without the lag) and τ.
// With `kyp` (one vertex): started from its Riccati solution and stopped within 3e-7 of its
// λ*, with 1.5× the verification margin (its witness closes the end: no existence test
// follows); else 3× the margin from the Lyapunov start below.
AxisEdge SolveAxis(const std::vector<MatrixXd>& Ahat, double tau, double omega0, double rho_min,
                   double margin, const FrequencyEdge* kyp = nullptr) {
  AxisEdge out;
  const bool warm = kyp != nullptr && kyp->has_start;
  const double eps = (kyp != nullptr ? 1.5 : 3.0) * margin;
  const MatrixXd centre = CentreOf(Ahat, tau, omega0);
  VectorXd c = BalancingOf(centre);
  const internal::RobustEdgeLmi lmi(Ahat, tau, omega0, rho_min, eps);

  // Start: P5 from the Lyapunov equation of the balanced centre's lag-free block, ρ from the
  // Schur complement of the ũ entry over the vertices (phase one where that fails).
  MatrixXd P5 = MatrixXd::Identity(kU, kU);
  double rho = std::max(1.0, 2.0 * rho_min);
  {
    const MatrixXd Ac = c.asDiagonal() * centre * c.cwiseInverse().asDiagonal();
    if (warm) {
      P5 = kyp->P5y;
    } else {
      try {
        const MatrixXd X =
            SolveContinuousLyapunov(Ac.topLeftCorner(kU, kU), MatrixXd::Identity(kU, kU)).P;
        if (X.allFinite() && Eigen::LLT<MatrixXd>(X).info() == Eigen::Success) P5 = X;
      } catch (const std::invalid_argument&) {
        // no unique Lyapunov solution: start from I (phase one decides)
      }
    }
    // Unit diagonal in the start: y = C x̂ with C_i = c_i/√(P5_ii) on the P5 block.
    for (int i = 0; i < kU; ++i) {
      const double s = std::sqrt(P5(i, i));
      c[i] *= s;
      for (int j = 0; j < kU; ++j) {
        P5(i, j) /= s;
        P5(j, i) /= s;
      }
    }
    if (warm) {
      rho = kyp->rho_start;  // the Riccati solution's own ρ (EdgeByFrequency)
    } else {
      // The ρ that β·P5 needs (∞ where the lag-free block is not ≻ 0): the Schur complement
      // of the ũ entry, F_ũũ − f ᵀG⁻¹f ≥ 0 at every vertex; β is chosen to minimize it.
      const internal::SdpProblem prob = lmi.Build(c);
      auto need_of = [&](double beta) {
        double need = 0.0;
        const VectorXd y = lmi.ToY(beta * P5, 0.0);
        for (std::size_t v = 0; v < Ahat.size(); ++v) {
          const auto& b = prob.blocks[v];
          MatrixXd F = b.F0;
          for (int k = 0; k < kM; ++k) F += y[k] * b.Fk[k];
          Eigen::LLT<MatrixXd> llt(F.topLeftCorner(kU, kU));
          if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
          const double schur =
              F(kU, kU) - F.row(kU).head(kU).dot(llt.solve(F.col(kU).head(kU)).col(0));
          need = std::max(need, -schur / b.Fk[kM](kU, kU));
        }
        return need;
      };
      double best = std::numeric_limits<double>::infinity(), beta = 1.0;
      for (int k = -60; k <= 60; ++k) {
        const double b = std::ldexp(1.0, k), need = need_of(b);
        if (need < best) best = need, beta = b;
      }
      if (std::isfinite(best)) {
        P5 *= beta;
        rho = std::max({2.0 * best, best + 1.0, 2.0 * rho_min});
      }
    }
  }
  const double rho_stop =
      kyp != nullptr && kyp->rho_c > rho_min * (1.0 + 1e-6) ? kyp->rho_c * (1.0 + 3e-7) : 0.0;
  const auto stop = [rho_stop](const VectorXd& y) { return y[kM] <= rho_stop; };
  internal::SdpOptions so;
  so.relative_gap = 1e-8;
  so.objective_floor = rho_min;
  so.max_iterations = 200;
  so.stop = stop;
  so.centering_decrement = 1e-3;
  so.initial_gap = warm ? kyp->rho_start - kyp->rho_c : 0.0;
  so.line_search = internal::SdpLineSearch::kExact;
  const internal::SdpSummary sol =
      internal::BarrierSdpSolver().Solve(lmi.Build(c), lmi.ToY(P5, rho), so);
  out.steps = sol.iterations;
  if (!sol.feasible) {
    out.status = sol.converged() ? RobustEdge::Status::kEmpty : RobustEdge::Status::kUndecided;
    return out;
  }
  out.status = RobustEdge::Status::kFound;
  out.converged = sol.converged();
  out.rho = sol.y[kM];
  MatrixXd Py = MatrixXd::Zero(kN, kN);
  for (int k = 0; k < kM; ++k) {
    const auto [i, j] = lmi.vars()[static_cast<std::size_t>(k)];
    Py(i, j) = Py(j, i) = sol.y[k];
  }
  Py(kU, kU) = 1.0;
  out.Phat = c.asDiagonal() * Py * c.asDiagonal();  // P̂ = C P_y C
  return out;
}

// Every vertex block of axis box `b` at ω verified with P = S(ω)P̂S(ω) (Cholesky with margin,
// then proved on the enclosed vertex matrices).
// P ≻ 0 and −(AᵀP + PA) ≻ 0 at every vertex of b, each with the margin; the smallest
// Jacobi-scaled λ_min into *worst.
bool VerifyOnVertices(const RobustBox& b, const PhysicalGains& p, const MatrixXd& P, double margin,
                      double* worst) {
  PositiveDefiniteCheck pc = CheckPositiveDefinite(P, margin, true);
  if (!pc.positive_definite) return false;
  double m = pc.scaled_lambda_min;
  const internal::RobustCoordinates coords(b, internal::RobustCoordinates::Mode::kVertices);
  for (const RobustPoint& v : coords.Vertices()) {
    const MatrixXd A = RobustLoopMatrix(b, p, v);
    pc = CheckPositiveDefinite(-(A.transpose() * P + P * A), margin, true);
    if (!pc.positive_definite) return false;
    m = std::min(m, pc.scaled_lambda_min);
    // Proved on the loop's own vertex matrix, not only its double-precision midpoint
    // (docs/theory.md §13): P ≻ 0 and the decrease for every matrix of its enclosure.
    const EnclosedMatrix E = EnclosedRobustLoopMatrix(b, p, v);
    if (E.rows() == 0 || !VerifiedLyapunovCertificate(P, MatrixXd::Zero(P.rows(), P.cols()), E))
      return false;
  }
  *worst = std::min(*worst, m);
  return true;
}

// D P D for a diagonal D = diag(w), exactly symmetric (the rounding of the two products
// differs between (i, j) and (j, i)): the matrix verified is the one reported.
MatrixXd Congruence(const VectorXd& w, const MatrixXd& P) {
  const MatrixXd C = w.asDiagonal() * P * w.asDiagonal();
  return 0.5 * (C + C.transpose());
}

bool VerifyAxis(const RobustBox& b, const PhysicalGains& p, const MatrixXd& Phat, double omega,
                double margin, double* worst) {
  return VerifyOnVertices(b, p, Congruence(OmegaWeights(omega), Phat), margin, worst);
}

// Why coupled axes are not alike (empty: they are; the comment at the top).
std::string NotAlike(const RobustBox& box, const ScaledGains& g) {
  const int n = box.n();
  for (int i = 1; i < n; ++i) {
    if (box.T_hi[i] != box.T_hi[0]) return "coupled axes with different T_hi";
    if (box.s_lo[i] != box.s_lo[0] || box.s_hi[i] != box.s_hi[0])
      return "coupled axes with different B scale ranges";
    if (!internal::SameAxisGains(g, i, 0)) return "coupled axes with different gains";
  }
  if (!box.s_common && (box.s_lo.array() != box.s_hi.array()).any())
    return "coupled axes with independent B scales";
  if ((box.B_model - box.B_ref).norm() > kModelMatchTolerance * box.B_ref.norm())
    return "coupled axes with B_model != B";
  return {};
}

// The coupled alike axes' edge: the one-axis edge, its certificate lifted (the comment at the
// top) and verified on the n-axis box, backed off as in RobustCertifiedEdge. The lift's
// scale-free margin is at least the one-axis one times μ = min(1, λ_min of the Jacobi-scaled
// M): Tᵀ(L ⊗ M)T ⪰ m·Tᵀ(Diag(L) ⊗ M)T for L ⪰ m·Diag(L), and that right side is
// blkdiag(Diag(L)_a·M, Diag(L)_ũ·I). So where the lift of the edge for `margin` fails within
// 1e-7 of it, the one-axis edge for margin/μ is lifted instead (its SDP path differs; its end
// is verified here like the other).
RobustEdge AlikeAxesEdge(const RobustBox& box, const ScaledGains& gains, double omega_hi,
                         double omega_ref, double margin, RobustEdgeMethod method) {
  const int n = box.n();
  RobustBox one;
  one.B_ref = one.B_model = MatrixXd::Ones(1, 1);
  one.s_lo = VectorXd::Constant(1, box.s_lo[0]);
  one.s_hi = VectorXd::Constant(1, box.s_hi[0]);
  one.s_common = true;
  one.T_lo = VectorXd::Zero(1);
  one.T_hi = VectorXd::Constant(1, box.T_hi[0]);
  one.friction_lo = one.friction_hi = one.compensation_lo = one.compensation_hi = VectorXd::Zero(1);
  one.w_c = box.w_c;
  const ScaledGains g1 = internal::OneAxisGains(gains, 0);
  const MatrixXd& B0 = box.B_model;
  const MatrixXd X = B0.fullPivLu().solve(MatrixXd::Identity(n, n));
  MatrixXd M = X.transpose() * X;  // (B0B0ᵀ)⁻¹
  M = (0.5 * (M + M.transpose())).eval();
  const VectorXd j = M.diagonal().cwiseSqrt().cwiseInverse();
  const double mu = std::min(1.0, (j.asDiagonal() * M * j.asDiagonal())
                                      .selfadjointView<Eigen::Lower>()
                                      .eigenvalues()
                                      .minCoeff());
  MatrixXd T = MatrixXd::Identity(kN * n, kN * n);
  T.bottomRightCorner(n, n) = B0;
  RobustEdge out;
  out.alike_axes = true;
  // The lift of edge e, backed off by up to max_backoff; true with `out` set when it passes.
  auto Lift = [&](const RobustEdge& e, double max_backoff) {
    for (double backoff = 0.0; backoff <= max_backoff;
         backoff = backoff == 0.0 ? 1e-12 : backoff * 10.0) {
      const double w = e.omega / (1.0 + backoff);
      const MatrixXd p1 = RobustEdgeCertificateAt(e, w);
      MatrixXd lifted(kN * n, kN * n);
      for (int a = 0; a < kN; ++a)
        for (int b = 0; b < kN; ++b) lifted.block(a * n, b * n, n, n) = p1(a, b) * M;
      MatrixXd P = T.transpose() * lifted * T;
      P = (0.5 * (P + P.transpose())).eval();
      ScaledGains g = gains;
      g.omega = w;
      double worst = std::numeric_limits<double>::infinity();
      if (!VerifyOnVertices(box, ToPhysical(g), P, margin, &worst)) continue;
      out.status = RobustEdge::Status::kFound;
      out.omega = w;
      out.margin = worst;
      out.P = std::move(P);
      out.converged = e.converged;
      out.reaches_range_end = e.reaches_range_end;
      return true;
    }
    return false;
  };
  auto Solve = [&](double m1) {
    RobustEdge e = internal::RobustCertifiedEdgeUnchecked(one, g1, omega_hi, omega_ref, m1, method);
    out.newton_steps += e.newton_steps;
    out.frequency_axes = e.frequency_axes;
    out.omega_upper = e.omega_upper;  // compression: an n-axis certificate gives a one-axis one
    out.status = e.status;
    return e;
  };
  // The plain lift within 1e-7 of the edge (inside the witness's 1e-6: no existence test
  // follows); else the edge for margin/μ, backed off as far as needed; else the plain one so.
  const RobustEdge e0 = Solve(margin);
  if (e0.status != RobustEdge::Status::kFound) return out;
  if (Lift(e0, 1e-7)) return out;
  if (mu > 1e-6 && mu < 1.0) {
    const RobustEdge e1 = Solve(margin / mu);
    if (e1.status == RobustEdge::Status::kFound && Lift(e1, 1e-2)) return out;
    out.omega_upper = e0.omega_upper;
  }
  if (Lift(e0, 1e-2)) return out;
  out.status = RobustEdge::Status::kUndecided;
  return out;
}

}  // namespace

bool internal::RobustOneSdpAppliesUnchecked(const RobustBox& box, std::string* why) {
  std::string reason;
  if (box.n() > 1 && !box.decoupled()) reason = "coupled axes (one lag weight per axis)";
  for (int i = 0; i < box.n() && reason.empty(); ++i) {
    if (box.T_lo[i] != 0.0)
      reason = "axis " + std::to_string(i) + " has T_lo > 0 (the certificate is not u-decoupled)";
    else if (box.friction_lo[i] != 0.0 || box.friction_hi[i] != 0.0 ||
             box.compensation_lo[i] != 0.0 || box.compensation_hi[i] != 0.0)
      reason = "axis " + std::to_string(i) + " has a friction or compensation slope";
  }
  if (why) *why = reason;
  return reason.empty();
}

bool internal::RobustOneSdpAppliesUnchecked(const RobustBox& box, const ScaledGains& gains,
                                            std::string* why) {
  std::string reason;
  if (RobustOneSdpAppliesUnchecked(box, &reason)) {
    if (why) why->clear();
    return true;
  }
  RobustBox decoupled = box;  // the other conditions, without the coupling
  decoupled.B_ref = MatrixXd::Identity(box.n(), box.n());
  decoupled.B_model = decoupled.B_ref;
  if (!RobustOneSdpAppliesUnchecked(decoupled, &reason)) {
    if (why) *why = reason;
    return false;
  }
  reason = NotAlike(box, gains);
  if (why) *why = reason;
  return reason.empty();
}

// The public entries: the checks, once, then the unchecked work.
bool RobustOneSdpApplies(const RobustBox& box, std::string* why) {
  ValidateRobustBox(box);
  return internal::RobustOneSdpAppliesUnchecked(box, why);
}

bool RobustOneSdpApplies(const RobustBox& box, const ScaledGains& gains, std::string* why) {
  ValidateRobustBox(box);
  internal::CheckGainsMatchPlant(gains.n(), box.n());
  return internal::RobustOneSdpAppliesUnchecked(box, gains, why);
}

RobustEdge RobustCertifiedEdge(const RobustBox& box, const ScaledGains& gains, double omega_hi,
                               double omega_ref, double margin, RobustEdgeMethod method) {
  ValidateRobustBox(box);
  internal::CheckGainsMatchPlant(gains.n(), box.n());
  internal::CheckPositive(omega_hi, "omega_hi");
  return internal::RobustCertifiedEdgeUnchecked(box, gains, omega_hi, omega_ref, margin, method);
}

RobustEdge internal::RobustCertifiedEdgeUnchecked(const RobustBox& box, const ScaledGains& gains,
                                                  double omega_hi, double omega_ref, double margin,
                                                  RobustEdgeMethod method) {
  RobustEdge out;
  if (!RobustOneSdpAppliesUnchecked(box)) {
    if (RobustOneSdpAppliesUnchecked(box, gains))
      return AlikeAxesEdge(box, gains, omega_hi, omega_ref, margin, method);
    return out;  // kNotApplicable
  }
  const int n = box.n();
  const double omega0 = omega_ref > 0.0 && std::isfinite(omega_ref)
                            ? std::min(omega_ref, omega_hi)
                            : std::min(1.0 / box.T_hi.maxCoeff(), omega_hi);
  const double rho_min = omega0 / omega_hi;
  ScaledGains g0 = gains;
  g0.omega = omega0;
  const PhysicalGains p0 = ToPhysical(g0);
  std::vector<RobustBox> axes;
  std::vector<MatrixXd> Phat(static_cast<std::size_t>(n));
  double rho = rho_min;
  bool converged = true;
  for (int i = 0; i < n; ++i) {
    axes.push_back(n == 1 ? box : box.Axis(i));
    const RobustBox& b = axes.back();
    const PhysicalGains pi = n == 1 ? p0 : AxisGains(p0, i);
    const double tau = 1.0 / b.T_hi[0];
    const VectorXd w = OmegaWeights(omega0);
    std::vector<MatrixXd> Ahat;
    const internal::RobustCoordinates coords(b, internal::RobustCoordinates::Mode::kVertices);
    for (const RobustPoint& v : coords.Vertices()) {
      MatrixXd A = w.asDiagonal() * RobustLoopMatrix(b, pi, v) * w.cwiseInverse().asDiagonal();
      A /= omega0;
      A(kU, kU) += v.tau[0] / omega0;
      Ahat.push_back(std::move(A));
    }
    FrequencyEdge f;
    if (Ahat.size() == 1 && method == RobustEdgeMethod::kAuto) {
      f = EdgeByFrequency(Ahat[0], tau, omega0, rho_min, margin);
      if (f.ok) {
        ++out.frequency_axes;
        if (f.rho_c > 0.0) out.omega_upper = std::min(out.omega_upper, omega0 / f.rho_c);
      }
    }
    const AxisEdge e = SolveAxis(Ahat, tau, omega0, rho_min, margin, f.ok ? &f : nullptr);
    out.newton_steps += e.steps;
    if (e.status != RobustEdge::Status::kFound) {
      out.status = e.status;
      return out;
    }
    converged = converged && e.converged;
    rho = std::max(rho, e.rho);
    Phat[static_cast<std::size_t>(i)] = e.Phat;
  }
  out.converged = converged;
  for (double backoff = 0.0; backoff <= 1e-2; backoff = backoff == 0.0 ? 1e-12 : backoff * 10.0) {
    const double w = omega0 / (rho * (1.0 + backoff));
    ScaledGains g = gains;
    g.omega = w;
    const PhysicalGains p = ToPhysical(g);
    double worst = std::numeric_limits<double>::infinity();
    bool ok = true;
    for (int i = 0; i < n && ok; ++i)
      ok = VerifyAxis(axes[static_cast<std::size_t>(i)], n == 1 ? p : AxisGains(p, i),
                      Phat[static_cast<std::size_t>(i)], w, margin, &worst);
    if (!ok) continue;
    out.status = RobustEdge::Status::kFound;
    out.omega = w;
    out.margin = worst;
    out.reaches_range_end = rho <= rho_min * (1.0 + 1e-9);
    out.P = MatrixXd::Zero(6 * n, 6 * n);  // the axes' P on the interleaved coordinates c·n + i
    const VectorXd sw = OmegaWeights(w);
    for (int i = 0; i < n; ++i) {
      const MatrixXd Pi = Congruence(sw, Phat[static_cast<std::size_t>(i)]);
      for (int a = 0; a < kN; ++a)
        for (int b = 0; b < kN; ++b) out.P(a * n + i, b * n + i) = Pi(a, b);
    }
    return out;
  }
  out.status = RobustEdge::Status::kUndecided;
  return out;
}

MatrixXd RobustEdgeCertificateAt(const RobustEdge& e, double omega) {
  internal::CheckPositive(omega, "omega");
  if (e.status != RobustEdge::Status::kFound)
    throw std::invalid_argument("RobustEdgeCertificateAt: the edge has no certificate (status " +
                                std::string(ToString(e.status)) + ")");
  const int n = static_cast<int>(e.P.rows()) / kN;
  // P(ω) = S(ω)S(ω_c)⁻¹ P(ω_c) S(ω_c)⁻¹S(ω), per axis on the interleaved coordinates.
  VectorXd r(kN * n);
  const VectorXd a = OmegaWeights(omega), b = OmegaWeights(e.omega);
  for (int c = 0; c < kN; ++c) r.segment(c * n, n).setConstant(a[c] / b[c]);
  return Congruence(r, e.P);
}

}  // namespace adrcert
