#include "adrcert/analysis/robust_certificate.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "../numerics/sdp/barrier.h"
#include "../numerics/sdp/dsdp.h"
#include "adrcert/analysis/robust_certified_edge.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "analysis/lmi/robust_margin.h"
#include "common/check.h"
#include "numerics/common_lyapunov_refutation.h"
#include "robust_coordinates.h"
#include "robust_unchecked.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::AffineLmiBlock;
using internal::SdpProblem;

using Basis = internal::RobustBasis;

// Work of one Newton step (Σ over vertex blocks of the Hessian and Gram products) beyond
// which the SDP is not attempted (≈ 0.1 s per step).
constexpr double kMaxNewtonWork = 2e8;

// min_i λ_min(−(A_iᵀP_i + P_iA_i), 2P_i), P_i = P0 + τ_i P1 (P1 empty: P0): the decay the
// certificate proves (−inf when some P_i is not ≻ 0).
double DecayOf(const std::vector<MatrixXd>& A, const MatrixXd& P0, const MatrixXd& P1 = {},
               const std::vector<double>& tau = {}) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < A.size(); ++i) {
    const MatrixXd P = P1.size() ? MatrixXd(P0 + tau[i] * P1) : P0;
    Eigen::LLT<MatrixXd> llt(P);
    if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
    d = std::min(d, 0.5 * GeneralizedLambdaMin(-(A[i].transpose() * P + P * A[i]), P)
                              .value_or(-std::numeric_limits<double>::infinity()));
  }
  return d;
}

constexpr std::string_view kBudgetSpent =
    "not attempted: the time budget was spent before this SDP (undecided)";
constexpr std::string_view kBudgetSpentInside =
    "the time budget ran out inside this SDP (undecided)";

struct Solved {
  RobustCertificate::Status status = RobustCertificate::Status::kUndecided;
  double decay = 0.0, upper = 0.0, margin = 0.0;
  MatrixXd P, P1;
  int steps = 0;
  std::string note;
};

// The independent check in ξ: every P_i = P0 + τ_i P1 ≻ 0 and −(A_iᵀP_i + P_iA_i) − 2αP_i ≻ 0
// by Cholesky with margin (P1 empty: one P), then proved on the loop's own vertex matrices
// (docs/theory.md §13): for every matrix of each vertex's enclosure (EnclosedRobustLoopMatrix)
// shifted by αI, and for P_i within the rounding of its sum, the decrease and P_i ≻ 0 are
// proved with every rounding bounded (VerifiedLyapunovCertificate). The margin test alone
// checks the double-precision vertex matrices, which can differ from the loop's in the digits
// that decide a nearly singular decrease (κ = 1e-5: λ_min of the decrease ~1e-24 beside
// diagonal entries ~1e-16).
bool Verify(const RobustBox& box, const PhysicalGains& gains,
            const std::vector<RobustPoint>& vertices, const std::vector<MatrixXd>& A,
            const MatrixXd& P0, const MatrixXd& P1, const std::vector<double>& tau, double alpha,
            double margin, double* worst) {
  // The margin tests first (cheap, and where the SDP's P fails they fail), then the proofs.
  double w = std::numeric_limits<double>::infinity();
  std::vector<MatrixXd> Ps;
  for (std::size_t i = 0; i < A.size(); ++i) {
    const MatrixXd& P = Ps.emplace_back(P1.size() ? MatrixXd(P0 + tau[i] * P1) : P0);
    PositiveDefiniteCheck c = CheckPositiveDefinite(P, margin, true);
    if (!c.positive_definite) return false;
    w = std::min(w, c.scaled_lambda_min);
    c = CheckPositiveDefinite(-(A[i].transpose() * P + P * A[i]) - 2.0 * alpha * P, margin, true);
    if (!c.positive_definite) return false;
    w = std::min(w, c.scaled_lambda_min);
  }
  for (std::size_t i = 0; i < A.size(); ++i) {
    const MatrixXd P_rad =
        P1.size()
            ? MatrixXd((P0.cwiseAbs() + std::abs(tau[i]) * P1.cwiseAbs()) * (3.0 * kUnitRoundoff))
            : MatrixXd::Zero(P0.rows(), P0.cols());
    EnclosedMatrix M = EnclosedRobustLoopMatrix(box, gains, vertices[i]);
    if (M.rows() == 0) return false;
    if (alpha != 0.0) {  // Ã + αI: the diagonal's rounding joins the radius
      M.mid.diagonal().array() += alpha;
      M.rad.diagonal() += kUnitRoundoff * M.mid.diagonal().cwiseAbs();
    }
    if (!VerifiedLyapunovCertificate(Ps[i], P_rad, M)) return false;
  }
  *worst = w;
  return true;
}

// The first P̂ of the decay maximization, and of the existence test's later attempts.
constexpr double kNearStart = 2.0;

// How one attempt of SolveOne runs the barrier: its step length and the first P̂ = start·I.
struct PathChoice {
  internal::SdpLineSearch line = internal::SdpLineSearch::kDamped;
  double start = kNearStart;
};

// `pd`: P(τ) = P0 + τP1 for a time-invariant lag (n = 1, T_lo > 0; multi-convex in τ).
Solved SolveWith(const RobustBox& box, const PhysicalGains& gains,
                 const RobustCertificateOptions& o, std::vector<RobustPoint>* vertices, bool pd,
                 const PathChoice& path) {
  const auto [line, start] = path;
  Solved out;
  const internal::RobustCoordinates coords(box, internal::RobustCoordinates::Mode::kVertices);
  if (coords.size() > 30 || (1L << coords.size()) > o.max_vertices) {
    out.note = "the box has 2^" + std::to_string(coords.size()) + " vertices (more than " +
               std::to_string(o.max_vertices) + "): not attempted";
    return out;
  }
  const int n = box.n(), N = 6 * n;
  {
    const double K = Basis(N, box.lag_reaches_zero(), n).size() + 1.0;
    const double work = std::ldexp(8.0 * K * K + 8.0 * N * N * N, coords.size());
    if (work > kMaxNewtonWork) {
      out.note = "the SDP (" + std::to_string(1L << coords.size()) + " vertex blocks of size " +
                 std::to_string(N) + ", " + std::to_string(static_cast<long>(K)) +
                 " variables) is beyond the work limit: not attempted";
      return out;
    }
  }
  *vertices = coords.Vertices();
  std::vector<MatrixXd> A;
  for (const RobustPoint& v : *vertices) A.push_back(RobustLoopMatrix(box, gains, v));
  // Balance the centre (the mean of the vertex matrices: the matrix is multi-affine).
  MatrixXd centre = MatrixXd::Zero(N, N);
  for (const MatrixXd& Ai : A) centre += Ai / static_cast<double>(A.size());
  VectorXd d;
  const MatrixXd centre_b = Balance(centre, &d);
  const double sigma =
      std::max(centre_b.eigenvalues().cwiseAbs().maxCoeff(), 1e-300 + 1e-12 * centre_b.norm());
  std::vector<MatrixXd> At;
  double worst_vertex = -std::numeric_limits<double>::infinity();
  for (const MatrixXd& Ai : A) {
    At.push_back(d.cwiseInverse().asDiagonal() * Ai * d.asDiagonal() / sigma);
    worst_vertex = std::max(worst_vertex, SpectralAbscissa(At.back()));
  }
  out.upper = -worst_vertex * sigma;
  if (!(worst_vertex < 0.0)) {
    out.status = RobustCertificate::Status::kNotFound;
    out.note = "a vertex of the box is not Hurwitz";
    return out;
  }
  // Before the SDP, the pencil condition (common_lyapunov_refutation.h): one product of two
  // vertex matrices with a negative real eigenvalue rules out every common quadratic V. Not
  // for P(τ) = P0 + τP1, which is a different P at each vertex.
  if (!pd)
    if (const std::optional<internal::CommonLyapunovRefutation> r =
            internal::RefuteCommonQuadraticLyapunov(At)) {
      out.status = RobustCertificate::Status::kNotFound;
      out.note = "no common quadratic V: the product of vertices " + std::to_string(r->i) +
                 " and " + std::to_string(r->j) + " has the negative real eigenvalue " +
                 internal::Num(r->eigenvalue * sigma * sigma) + " 1/s^2 (the pencil condition)";
      return out;
    }
  const bool u_dec = box.lag_reaches_zero();
  const Basis basis(N, u_dec, n);
  // P1 of the parameter-dependent V: the 5n block and the ũ diagonal (ũ coupling zero, so
  // the τ² term of A(τ)ᵀP(τ) + P(τ)A(τ) is −2P1(ũ,ũ)·e_ũe_ũᵀ ⪰ 0 once P1(ũ,ũ) ≤ 0).
  const Basis basis1(N, true, n);
  const int K0 = basis.size(), K1 = pd ? basis1.size() : 0, K = K0 + K1;
  std::vector<double> tau_t;  // τ/σ per vertex (the time-normalized lag)
  if (pd)
    for (const RobustPoint& v : *vertices) tau_t.push_back(v.tau[0] / sigma);
  // Congruence by the centre's Lyapunov solution P0 = LLᵀ (block-diagonal part when
  // ũ-decoupled): in η = Lᵀξ̃ the centre is certified by P̂ = I, so the search starts well
  // conditioned however far apart the loop's time scales are.
  MatrixXd L = MatrixXd::Identity(N, N);
  try {
    MatrixXd P0 = SolveContinuousLyapunov(centre_b / sigma, MatrixXd::Identity(N, N)).P;
    if (u_dec || pd) {  // block-diagonal congruence: keeps ũ (and τ's place) separate
      const MatrixXd keep = basis1.P(basis1.Y(P0));  // zero the entries outside the structure
      P0 = keep;
    }
    Eigen::LLT<MatrixXd> llt(P0);
    if (llt.info() == Eigen::Success && P0.allFinite()) L = llt.matrixL();
  } catch (const std::invalid_argument&) {
    // the centre has no unique Lyapunov solution: stay in the balanced coordinates
  }
  const MatrixXd Linv_t =
      L.transpose().triangularView<Eigen::Upper>().solve(MatrixXd::Identity(N, N));  // L⁻ᵀ
  for (MatrixXd& Ai : At) Ai = (L.transpose() * Ai * Linv_t).eval();
  struct Attempt {
    bool converged = false;  // the solver's optimum is known (t + gap bounds t*)
    bool cancelled = false;  // the budget ended the solve: t proves nothing
    double t = -std::numeric_limits<double>::infinity();
    double t_upper = std::numeric_limits<double>::infinity();  // t* ≤ t_upper
    MatrixXd P, P1;
  };
  auto split = [&](const VectorXd& y, Attempt& a) {
    a.P = basis.P(y.head(K0));
    if (pd) a.P1 = basis1.P(y.segment(K0, K1));
  };
  std::string reason;
  VectorXd warm;                       // the last strictly feasible P̂ (barrier warm start)
  internal::BarrierSdpSolver barrier;  // one workspace for every solve of this box
  internal::DsdpSdpSolver dsdp;
  // Either solver's summary as an attempt: the margin t = y[K] and its proved upper bound.
  auto take = [&](const internal::SdpSummary& r) {
    Attempt a;
    out.steps += r.iterations;
    a.converged = r.converged();
    a.cancelled = r.cancelled();
    if (r.y.size() == K + 1) {
      a.t = r.y[K];
      split(r.y, a);
      if (r.converged()) a.t_upper = a.t + r.gap_bound;
    }
    return a;
  };
  auto sdp = [&](double alpha) {
    const SdpProblem prob =
        internal::RobustMarginProblem(At, tau_t, basis, pd ? &basis1 : nullptr, K1 - 1, alpha);
    // The largest margin t: minimize −t.
    SdpProblem minp = prob;
    minp.c = -prob.c;
    if (o.solver == RobustCertificateOptions::Solver::kDsdp) {
      internal::SdpOptions so;
      so.relative_gap = 1e-7;
      so.max_iterations = o.max_iterations;
      const internal::SdpSummary r = dsdp.Solve(minp, VectorXd(), so);
      reason = r.message;
      return take(r);
    }
    // Barrier: from a strictly feasible start (P̂ = start·I or the last P found inside
    // I ≺ P̂ ≺ cI, t below every vertex block).
    VectorXd y0(K + 1);
    y0.head(K0) = basis.Y(start * MatrixXd::Identity(N, N));
    if (pd) {  // P1 = −(0.5/τ_max)e_ũe_ũᵀ: strictly inside P1(ũ,ũ) < 0 and I ≺ P(τ) ≺ cI
      MatrixXd P1 = MatrixXd::Zero(N, N);
      P1(N - 1, N - 1) = -0.5 / *std::max_element(tau_t.begin(), tau_t.end());
      y0.segment(K0, K1) = basis1.Y(P1);
    }
    if (warm.size() == K) {
      bool inside = true;
      for (std::size_t b = A.size(); b < prob.blocks.size(); ++b) {
        MatrixXd F = prob.blocks[b].F0;
        for (int k = 0; k < K; ++k) F += warm[k] * prob.blocks[b].Fk[static_cast<std::size_t>(k)];
        inside = inside && Eigen::LLT<MatrixXd>(0.5 * (F + F.transpose())).info() == Eigen::Success;
      }
      if (inside) y0.head(K) = warm;
    }
    double lmin = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < A.size(); ++b) {
      MatrixXd F = prob.blocks[b].F0;
      for (int k = 0; k < K; ++k) F += y0[k] * prob.blocks[b].Fk[static_cast<std::size_t>(k)];
      lmin = std::min(lmin, Eigen::SelfAdjointEigenSolver<MatrixXd>(F, Eigen::EigenvaluesOnly)
                                .eigenvalues()
                                .minCoeff());
    }
    y0[K] = lmin - 1e-2 * std::abs(lmin) - 1e-6;
    // Only the sign of t* matters: stop at t > 0, or once the gap bound 2m/t_b is below
    // |t|/2 (relative gap 1/4), which proves t* ≤ t + |t|/2 < 0 for t < 0.
    internal::SdpOptions so;
    so.relative_gap = 0.25;
    so.objective_floor = 1e-9;
    so.max_iterations = o.max_iterations;
    so.stop = [K](const VectorXd& y) { return y[K] > 0.0; };
    so.centering_decrement = 1e-4;
    so.line_search = line;
    so.cancel = o.stop;
    const internal::SdpSummary r = barrier.Solve(minp, y0, so);
    if (r.y.size() == K + 1 && r.y[K] > 0.0) warm = r.y.head(K);
    reason = r.stopped() ? "feasible" : r.converged() ? "converged" : "iteration limit";
    return take(r);
  };
  if (o.Stopped()) {
    out.note = std::string(kBudgetSpent);
    return out;
  }
  // Existence: the largest margin at α = 0.
  const Attempt a0 = sdp(0.0);
  if (a0.cancelled && !(a0.t > 0.0)) {
    out.note = std::string(kBudgetSpentInside);
    return out;
  }
  if (!(a0.t > 0.0)) {
    const bool none = a0.converged && a0.t_upper < 0.0;
    out.status =
        none ? RobustCertificate::Status::kNotFound : RobustCertificate::Status::kUndecided;
    out.note = none ? "no common quadratic V with cond(P) <= 1e6 in the solver's coordinates "
                      "(the SDP's largest margin is below " +
                          internal::Num(a0.t_upper) + " < 0)"
                    : "the SDP solver did not decide (" + reason + ", margin " +
                          internal::Num(a0.t) + "): undecided";
    return out;
  }
  MatrixXd Pt = a0.P, P1t = a0.P1;
  double lo = std::max(0.0, DecayOf(At, Pt, P1t, tau_t)), hi = -worst_vertex;
  if (o.maximize_decay) {
    for (int it = 0; it < 30 && hi - lo > o.decay_tolerance * hi && !o.Stopped(); ++it) {
      const double mid = lo + 0.5 * (hi - lo);
      const Attempt a = sdp(mid);
      if (a.cancelled && !(a.t > 0.0)) break;  // mid not decided: the bracket stays
      if (a.t > 0.0) {
        const double got = DecayOf(At, a.P, a.P1, tau_t);
        if (got > lo) {
          lo = got;
          Pt = a.P;
          P1t = a.P1;
        } else {
          lo = mid;  // feasible at mid, yet this P decays slower: keep the better one
        }
      } else {
        hi = mid;
      }
    }
  }
  // Back to ξ: P̃ = L P̂ Lᵀ, P = D_b⁻¹ P̃ D_b⁻¹ (P1 per unit τ: ·1/σ), normalized so that
  // λ_max(P) = 1 (common V) or λ_max(P0) = 1; α in 1/s.
  auto back = [&](const MatrixXd& M) {
    MatrixXd X =
        d.cwiseInverse().asDiagonal() * (L * M * L.transpose()) * d.cwiseInverse().asDiagonal();
    return MatrixXd(0.5 * (X + X.transpose()));
  };
  MatrixXd P = back(Pt), P1;
  const double scale_P =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  P /= scale_P;
  P = (0.5 * (P + P.transpose())).eval();  // exactly symmetric: the P verified is the P reported
  std::vector<double> tau_s;               // τ in 1/s per vertex
  if (pd) {
    P1 = back(P1t) / (sigma * scale_P);
    P1 = (0.5 * (P1 + P1.transpose())).eval();
    for (double t : tau_t) tau_s.push_back(t * sigma);
    // The structure the multi-convexity argument needs, exactly: no ũ coupling, P1(ũ,ũ) ≤ 0.
    P1.row(N - 1).head(N - 1).setZero();
    P1.col(N - 1).head(N - 1).setZero();
    if (!(P1(N - 1, N - 1) <= 0.0)) {
      out.note = "the SDP's P1 has P1(u,u) > 0: undecided";
      return out;
    }
  }
  const double found = DecayOf(At, Pt, P1t, tau_t) * sigma;
  // Verify at a decay a little below the one found (round-off in the mapping back); at
  // worst at α = 0 (existence alone).
  double alpha = found > 0.0 ? found * (1.0 - 1e-2) : 0.0;
  double worst = 0.0;
  bool ok = false;
  for (int k = 0; k < 5 && !ok; ++k) {
    ok = Verify(box, gains, *vertices, A, P, P1, tau_s, alpha, o.margin, &worst);
    if (!ok) alpha = k < 3 ? 0.5 * alpha : 0.0;
  }
  if (!ok) {
    out.note = "the SDP's P failed the independent verification (Cholesky with margin " +
               internal::Num(o.margin) +
               ", then proved on the enclosed vertex matrices): undecided";
    return out;
  }
  out.status = RobustCertificate::Status::kCertified;
  out.decay = alpha;
  out.margin = worst;
  out.P = P;
  out.P1 = P1;
  out.note = (pd ? "V = x'(P0 + P1/T)x over " : "common quadratic V over ") +
             std::to_string(A.size()) + (A.size() == 1 ? " vertex" : " vertices") +
             (u_dec ? " (u-decoupled: every T <= T_hi)" : "");
  return out;
}

// The first P̂ of the existence test of a common V: the analytic centre (1 + c)/2·I of the
// normalization I ⪯ P̂ ⪯ cI. The margin t is homogeneous in P̂, so the optimum sits at
// λ_max(P̂) = c when t* > 0 and at λ_min(P̂) = 1 when t* < 0. From P̂ = 2I a certification
// first doubles P̂'s scale for ~20 Newton steps, and near the edge of the certifiable set the
// coupled friction box's (docs/benchmarks.md) took 300 to 500 steps, from the centre 35 to
// 45; a refutation pays the way down instead, but most refutations of a common V are the
// pencil condition's. Not for P(τ) = P0 + τP1, whose refutations (the pencil does not apply)
// dominate its scans: from the centre they took 40 % more steps.
constexpr double kCentreStart = 0.5 * (1.0 + internal::kRobustMaxCondition);

// The existence test (maximize_decay false: the ω scans' and the coverings' question) takes the
// full Newton step first, from the centre of the normalization (common V). Its path starts far from
// the central path (t just below the start's smallest vertex eigenvalue), where the damped length
// 1/(1 + λ) spent the first centerings' whole step budget: on the coupled friction box of
// docs/benchmarks.md a point not certified took 170 steps, then 50. Near the edge of the
// certifiable set the longer steps can end at a P without the verification's slack, or run out
// of steps: an undecided answer is asked again from P̂ = 2I, first with the full step, then on
// the damped path, so every point those paths certify stays certified. A decided answer stands:
// certified is verified, and not_found is the SDP's own gap bound (or the pencil condition),
// whichever path reached it. The decay maximization (certify's P and rate) keeps the damped
// path from P̂ = 2I.
Solved SolveOne(const RobustBox& box, const PhysicalGains& gains, const RobustCertificateOptions& o,
                std::vector<RobustPoint>* vertices, bool pd = false) {
  using internal::SdpLineSearch;
  if (o.maximize_decay)
    return SolveWith(box, gains, o, vertices, pd, {SdpLineSearch::kDamped, kNearStart});
  int steps = 0;
  bool first = true;
  Solved s;
  for (const PathChoice& path : {PathChoice{SdpLineSearch::kBacktracking, kCentreStart},
                                 PathChoice{SdpLineSearch::kBacktracking, kNearStart},
                                 PathChoice{SdpLineSearch::kDamped, kNearStart}}) {
    if (pd && path.start == kCentreStart) continue;  // P(τ): the earlier paths alone
    if (!first && (s.status != RobustCertificate::Status::kUndecided || o.Stopped())) break;
    first = false;
    s = SolveWith(box, gains, o, vertices, pd, path);
    steps += s.steps;
    s.steps = steps;
  }
  return s;
}

}  // namespace

std::string_view ToString(RobustCertificate::Status s) {
  switch (s) {
    case RobustCertificate::Status::kCertified:
      return "certified";
    case RobustCertificate::Status::kNotFound:
      return "not_found";
    case RobustCertificate::Status::kNotApplicable:
      return "not_applicable";
    case RobustCertificate::Status::kUndecided:
      break;
  }
  return "undecided";
}

std::string RobustCertificateOptions::Validate() const {
  using internal::Num;
  if (!(decay_tolerance > 0.0 && decay_tolerance < 1.0))
    return "robust.decay_tolerance = " + Num(decay_tolerance) + ": expected a number in (0, 1)";
  if (std::string e = internal::FirstError(
          {internal::IntegerRangeError("robust.max_iterations", max_iterations, 1, 100000),
           internal::IntegerRangeError("robust.max_vertices", max_vertices, 1, 1048576)});
      !e.empty())
    return e;
  if (!(margin >= 0.0 && margin < 1.0))
    return "robust.margin = " + Num(margin) + ": expected a number in [0, 1)";
  return {};
}

bool ParameterDependentApplies(const RobustBox& box, std::string* why) {
  std::string reason;
  if (box.n() > 1 && !box.decoupled()) reason = "coupled axes (one lag per solve needed)";
  for (int i = 0; i < box.n() && reason.empty(); ++i)
    if (!(box.T_lo[i] > 0.0 && box.T_lo[i] < box.T_hi[i]))
      reason = "the lag range of axis " + std::to_string(i) +
               " is not [T_lo, T_hi] with 0 < T_lo < T_hi";
  if (why) *why = reason;
  return reason.empty();
}

namespace {

// The search of the header without the one-SDP second look (the SDP per call).
// The checks of every public entry (once per call; the scans' points do not repeat them).
void CheckArguments(const RobustBox& box, int gains_n, const RobustCertificateOptions& options) {
  ValidateRobustBox(box);
  internal::CheckGainsMatchPlant(gains_n, box.n());
  if (std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
}

// The arguments are the caller's, checked once at its public entry.
RobustCertificate SearchCapped(const RobustBox& box, const PhysicalGains& gains,
                               const RobustCertificateOptions& options) {
  RobustCertificate r;
  r.u_decoupled = box.lag_reaches_zero();
  const int n = box.n();
  const bool pd = options.parameter_dependent;
  r.parameter_dependent = pd;
  if (pd) {
    std::string why;
    if (!ParameterDependentApplies(box, &why)) {
      r.status = RobustCertificate::Status::kNotApplicable;
      r.u_decoupled = false;
      r.note = "parameter-dependent V not applicable: " + why;
      return r;
    }
    r.u_decoupled = false;
  }
  if (!box.decoupled() || n == 1) {
    std::vector<RobustPoint> v;
    Solved s = SolveOne(box, gains, options, &v, pd);
    r.status = s.status;
    r.decay_rate = s.decay;
    r.decay_upper_bound = s.upper;
    r.P = std::move(s.P);
    r.P1 = std::move(s.P1);
    r.margin = s.margin;
    r.iterations = s.steps;
    r.note = std::move(s.note);
    for (RobustPoint& p : v) r.vertices.push_back({-1, std::move(p)});
    return r;
  }
  // Independent axes: P = the per-axis P's on the interleaved coordinates c·n + i.
  r.axes_decoupled = true;
  r.P = MatrixXd::Zero(6 * n, 6 * n);
  r.status = RobustCertificate::Status::kCertified;
  r.decay_rate = std::numeric_limits<double>::infinity();
  r.decay_upper_bound = std::numeric_limits<double>::infinity();
  r.margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    std::vector<RobustPoint> v;
    Solved s = SolveOne(box.Axis(i), AxisGains(gains, i), options, &v, pd);
    r.iterations += s.steps;
    for (RobustPoint& p : v) r.vertices.push_back({i, std::move(p)});
    r.decay_upper_bound = std::min(r.decay_upper_bound, s.upper);
    if (s.status != RobustCertificate::Status::kCertified) {
      // The worst status wins: not_found on any axis decides; else undecided.
      if (r.status != RobustCertificate::Status::kNotFound) r.status = s.status;
      r.note +=
          (r.note.empty() ? "" : "; ") + std::string("axis ") + std::to_string(i) + ": " + s.note;
      continue;
    }
    r.decay_rate = std::min(r.decay_rate, s.decay);
    r.margin = std::min(r.margin, s.margin);
    if (pd && r.P1.size() == 0) r.P1 = MatrixXd::Zero(6 * n, 6 * n);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) {
        r.P(a * n + i, b * n + i) = s.P(a, b);
        if (pd) r.P1(a * n + i, b * n + i) = s.P1(a, b);
      }
  }
  if (!r.certified()) {
    r.decay_rate = 0.0;
    r.margin = 0.0;
    r.P.resize(0, 0);
    r.P1.resize(0, 0);
  } else {
    r.note = "per axis (decoupled B): " + std::to_string(r.vertices.size()) + " vertices" +
             (r.u_decoupled ? " (u-decoupled: every T <= T_hi)" : "");
  }
  return r;
}

// The margin SDP (analysis/lmi/robust_margin.h) bounds cond(P) by kRobustMaxCondition in its
// coordinates, which can miss a common V: on the boxes of RobustOneSdpApplies the certified set is
// (0, ω_c) with ω_c from one SDP per axis (robust_certified_edge.cc), so gains whose ω (in any
// scaling) lies below the edge are certified by the edge's P carried to them — verified here again,
// with its decay rate.
void SecondLook(const RobustBox& box, const PhysicalGains& gains, const RobustCertificateOptions& o,
                RobustCertificate& r) {
  const ScalingChoice sc = DefaultScaling(gains);
  const ScaledGains g = ToScaled(gains, sc.omega, sc.kappa);
  const RobustEdge e =
      internal::RobustCertifiedEdgeUnchecked(box, g, sc.omega * 1e6, sc.omega, o.margin);
  if (e.status != RobustEdge::Status::kFound || !(sc.omega <= e.omega)) return;
  const internal::RobustCoordinates coords(box, internal::RobustCoordinates::Mode::kVertices);
  std::vector<RobustPoint> vertices = coords.Vertices();
  std::vector<MatrixXd> A;
  for (const RobustPoint& v : vertices) A.push_back(RobustLoopMatrix(box, gains, v));
  MatrixXd P = RobustEdgeCertificateAt(e, sc.omega);
  P /= Eigen::SelfAdjointEigenSolver<MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  // As SearchCapped: verified a little below the decay this P has (maximize_decay or not:
  // the edge's P is not optimized for decay here).
  const double found = DecayOf(A, P);
  double alpha = found > 0.0 ? found * (1.0 - 1e-2) : 0.0, worst = 0.0;
  bool ok = false;
  for (int k = 0; k < 5 && !ok; ++k) {
    ok = Verify(box, gains, vertices, A, P, MatrixXd(), {}, alpha, o.margin, &worst);
    if (!ok) alpha = k < 3 ? 0.5 * alpha : 0.0;
  }
  if (!ok) return;
  r.status = RobustCertificate::Status::kCertified;
  r.decay_rate = alpha;
  r.P = std::move(P);
  r.P1.resize(0, 0);
  r.margin = worst;
  r.u_decoupled = true;
  r.vertices.clear();
  for (RobustPoint& v : vertices) r.vertices.push_back({-1, std::move(v)});
  r.note = "common quadratic V over " + std::to_string(A.size()) +
           (A.size() == 1 ? " vertex" : " vertices") +
           " (u-decoupled: every T <= T_hi), from the box's one-SDP edge omega_c = " +
           internal::Num(e.omega / sc.omega) + " x the gains' omega";
}

// A candidate common V (P, no P1) verified on the box's own vertices, normalized to
// λ_max = 1, at a decay a little below the one P has there (as SecondLook): r's P, decay,
// margin and vertices set when it passes.
bool VerifiedOnBox(const RobustBox& box, const PhysicalGains& gains, MatrixXd P,
                   double decay_cap, const RobustCertificateOptions& o, RobustCertificate& r) {
  if (!P.allFinite()) return false;
  P /= Eigen::SelfAdjointEigenSolver<MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  if (!P.allFinite()) return false;
  const internal::RobustCoordinates coords(box, internal::RobustCoordinates::Mode::kVertices);
  if (coords.size() > 30 || (1L << coords.size()) > o.max_vertices) return false;
  std::vector<RobustPoint> vertices = coords.Vertices();
  std::vector<MatrixXd> A;
  for (const RobustPoint& v : vertices) A.push_back(RobustLoopMatrix(box, gains, v));
  const double found = std::min(DecayOf(A, P), decay_cap);
  double alpha = found > 0.0 ? found * (1.0 - 1e-2) : 0.0, worst = 0.0;
  bool ok = false;
  for (int k = 0; k < 5 && !ok; ++k) {
    ok = Verify(box, gains, vertices, A, P, MatrixXd(), {}, alpha, o.margin, &worst);
    if (!ok) alpha = k < 3 ? 0.5 * alpha : 0.0;
  }
  if (!ok) return false;
  r.decay_rate = alpha;
  r.P = std::move(P);
  r.margin = worst;
  r.vertices.clear();
  for (RobustPoint& v : vertices) r.vertices.push_back({-1, std::move(v)});
  return true;
}

// The certificate of the modal box (ModalBox) carried to the box: P = SᵀP̃S (robust_loop.h),
// verified on the box (VerifiedOnBox). false when that fails (B0 far from orthogonal can take
// the lift's margin below the check's).
bool LiftModal(const RobustBox& box, const PhysicalGains& gains, const RobustCertificateOptions& o,
               RobustCertificate& r) {
  return VerifiedOnBox(box, gains, FromModalCoordinates(box, r.P), r.decay_rate, o, r);
}

}  // namespace

RobustCertificate SearchRobustCertificate(const RobustBox& box, const PhysicalGains& gains,
                                          const RobustCertificateOptions& options) {
  CheckArguments(box, gains.n(), options);
  return internal::SearchRobustCertificateUnchecked(box, gains, options);
}

RobustCertificate internal::SearchRobustCertificateUnchecked(
    const RobustBox& box, const PhysicalGains& gains, const RobustCertificateOptions& options) {
  // Coupled axes that are modal (robust_loop.h): the common V of the decoupled modal loop
  // (one per axis), which exists exactly when one of this loop does; its P carried back and
  // verified on this box, or kept in the modal coordinates when that check fails.
  if (!options.parameter_dependent)
    if (const std::optional<RobustBox> modal = ModalBox(box, gains)) {
      RobustCertificate r = SearchRobustCertificateUnchecked(*modal, gains, options);
      r.axes_decoupled = false;
      r.modal_axes = true;
      if (!r.certified()) return r;
      const std::string per_axis = std::to_string(r.vertices.size()) + " axis vertices";
      if (LiftModal(box, gains, options, r)) {
        r.note = "per axis in modal coordinates (x~ = B0^-1 x; B_model = B, alike gains): " +
                 per_axis + ", P carried back and verified on " +
                 std::to_string(r.vertices.size()) + " vertices" +
                 (r.u_decoupled ? " (u-decoupled: every T <= T_hi)" : "");
      } else {
        r.P_modal = true;
        r.note = "per axis in modal coordinates (x~ = B0^-1 x; B_model = B, alike gains): " +
                 per_axis + "; P is in the modal coordinates (carried back, it failed the "
                 "verification's margin)";
      }
      return r;
    }
  RobustCertificate r = SearchCapped(box, gains, options);
  // One answer per question: where the decay maximization stopped without a certificate,
  // the existence test (what the ω sets use) is asked too.
  // The budget is polled only where another SDP would follow (a poll that fires marks the
  // stage cut short).
  if (!r.certified() && r.status != RobustCertificate::Status::kNotApplicable &&
      options.maximize_decay && !options.Stopped()) {
    RobustCertificateOptions exists = options;
    exists.maximize_decay = false;
    RobustCertificate e = SearchCapped(box, gains, exists);
    if (e.certified()) r = std::move(e);
  }
  if (!r.certified() && r.status != RobustCertificate::Status::kNotApplicable &&
      !options.parameter_dependent &&
      internal::RobustOneSdpAppliesUnchecked(
          box, ToScaled(gains, DefaultScaling(gains).omega, DefaultScaling(gains).kappa)) &&
      !options.Stopped())
    SecondLook(box, gains, options, r);
  // decay_upper_bound is −max_i α(A(θ_i)) from double-precision eigenvalues. A verified rate
  // above it shows that they are not accurate (a stiff loop: T = 1e-6 s with κω = 1e-8 rad/s
  // put a vertex's α at +3.7e-5 beside a certified rate of 1.2e-9): the bound is withdrawn.
  if (r.certified() && !(r.decay_rate <= r.decay_upper_bound)) {
    r.decay_upper_bound = std::numeric_limits<double>::quiet_NaN();
    r.note +=
        "; no upper bound on the decay rate: the vertices' double-precision eigenvalues put "
        "it below the verified rate, so they are not accurate here";
  }
  return r;
}

namespace {

// The existence test of the scans (the capped SDP, SearchCapped) at ω for fixed K̄, κ,
// counted in `out`.
struct CappedExistence {
  const RobustBox& box;
  const ScaledGains& gains;
  const RobustCertificateOptions& options;
  IntervalSet& out;
  bool operator()(double w) const {
    ++out.evaluations;
    if (options.Stopped()) {
      ++out.undecided;
      return false;
    }
    RobustCertificateOptions o = options;
    o.maximize_decay = false;
    ScaledGains g = gains;
    g.omega = w;
    const RobustCertificate c = SearchCapped(box, ToPhysical(g), o);
    out.undecided += c.status == RobustCertificate::Status::kUndecided;
    return c.certified();
  }
};

// (0, end] ∩ within into out (open: the whole of within): certified implies every vertex
// Hurwitz, so the certified set lies in `within` anyway.
void AppendUpTo(const IntervalSet& within, double end, bool open, IntervalSet& out) {
  for (const Interval& iv : within.intervals) {
    if (iv.lo > end && !open) break;
    Interval c;
    c.lo = iv.lo;
    c.lo_at_range_start = iv.lo_at_range_start;
    c.interior = kInteriorByNestedCertificate;  // the certificate at `end` covers every ω below
    if (open)
      c.hi = iv.hi;
    else
      c.hi = iv.hi ? std::min(*iv.hi, end) : end;
    out.intervals.push_back(c);
  }
}

// RobustCertifiedOmegaIntervals where RobustOneSdpApplies: std::nullopt when the SDP is empty
// or undecided (the scan answers then).
std::optional<IntervalSet> ByOneSdp(const RobustBox& box, const ScaledGains& gains,
                                    const IntervalSet& within, const LogScanOptions& scan,
                                    const RobustCertificateOptions& options) {
  const std::optional<double> top = within.sup();
  const RobustEdge e = internal::RobustCertifiedEdgeUnchecked(box, gains, scan.hi,
                                                              top.value_or(0.0), options.margin);
  if (e.status == RobustEdge::Status::kFound) {
    // The set is (0, ω_c) (robust_certified_edge.cc) and e.omega is verified inside it.
    // The existence test closes the SDP's last gap: up from e.omega by growing steps
    // (1e-6, 1e-5, … relative) while it certifies, then bisection to the scan's tolerance.
    // An undecided point counts as not certified, as in the scan.
    IntervalSet out;
    out.range_lo = within.range_lo;
    out.range_hi = within.range_hi;
    out.evaluations = 1;
    const double tol = std::max(scan.relative_tolerance, 1e-6);
    const double cap = top.value_or(scan.hi);
    const CappedExistence exists{box, gains, options, out};
    double lo = std::min(e.omega, cap);
    bool open = e.reaches_range_end && !top;  // certified up to scan.hi, exact set open
    // The KYP witness bounds ω_c from above: no test is needed when it is within tol.
    const bool closed = e.omega_upper <= lo * (1.0 + tol);
    if (!open && !e.reaches_range_end && !closed) {
      const double end = ExtendUpLog(exists, lo, std::min(cap, e.omega_upper), tol, tol);
      // A barrier that stopped short (step budget) may sit decades inside the edge, where
      // the capped existence test can miss certificates (small ω): if its first step up
      // already fails, that end is no evidence of the edge; the bisection or the scan answers.
      if (!e.converged && end == lo) return std::nullopt;
      lo = end;
    }
    AppendUpTo(within, lo, open, out);
    return out;
  }
  return std::nullopt;
}

// RobustBox::nested_in_omega, coupled axes allowed: the ũ-decoupled certificate carries over
// to every smaller ω (the lag term 2ω⁻¹Σ τ_i d_i E_ii of robust_certified_edge.cc is ⪰ 0 for
// any diagonal D), so the set is (0, ω_c) — but λ·D is bilinear with more than one lag
// weight, so ω_c comes from bisection with the existence test rather than one SDP.

// RobustCertifiedOmegaIntervals on such a box: (0, ω_c] ∩ within, ω_c bisected in log ω
// between the first point of `within` and its top (2 + ~log2(ln(top/lo)/tol) tests).
// std::nullopt when the test does not certify that first point: the capped SDP can miss a
// certificate at small ω (e.g. κ = 1e-4, where `within` also splits into slivers), and the
// scan then looks for certified points above it.
std::optional<IntervalSet> ByBisection(const RobustBox& box, const ScaledGains& gains,
                                       const IntervalSet& within, const LogScanOptions& scan,
                                       const RobustCertificateOptions& options) {
  IntervalSet out;
  out.range_lo = within.range_lo;
  out.range_hi = within.range_hi;
  if (within.empty()) return out;
  const CappedExistence exists{box, gains, options, out};
  const std::optional<double> top = within.sup();
  const double a = std::max(scan.lo, within.intervals.front().lo);
  const double b = top.value_or(scan.hi);
  double end = 0.0;
  bool open = false;
  if (exists(b)) {
    end = b;
    open = !top;
  } else if (a < b && exists(a)) {
    end = BisectLog(exists, a, b, std::max(scan.relative_tolerance, 1e-6));
  } else {
    return std::nullopt;
  }
  AppendUpTo(within, end, open, out);
  return out;
}

}  // namespace

IntervalSet RobustCertifiedOmegaIntervals(const RobustBox& box, const ScaledGains& gains,
                                          const IntervalSet& within, const LogScanOptions& scan,
                                          const RobustCertificateOptions& options,
                                          const IntervalSet* certified_already) {
  CheckArguments(box, gains.n(), options);
  if (std::string e = scan.Validate(); !e.empty()) throw std::invalid_argument(e);
  if (!options.parameter_dependent && certified_already == nullptr) {
    // Coupled axes that are modal: the same set, per axis (robust_loop.h).
    if (const std::optional<RobustBox> modal = ModalBox(box, gains))
      return RobustCertifiedOmegaIntervals(*modal, gains, within, scan, options);
    if (internal::RobustOneSdpAppliesUnchecked(box, gains))
      if (std::optional<IntervalSet> r = ByOneSdp(box, gains, within, scan, options)) return *r;
    if (box.nested_in_omega())
      if (std::optional<IntervalSet> r = ByBisection(box, gains, within, scan, options)) return *r;
  }
  return RobustCertifiedOmegaIntervalsByScan(box, gains, within, scan, options, certified_already);
}

IntervalSet RobustCertifiedOmegaIntervalsByScan(const RobustBox& box, const ScaledGains& gains,
                                                const IntervalSet& within,
                                                const LogScanOptions& scan,
                                                const RobustCertificateOptions& options,
                                                const IntervalSet* certified_already) {
  CheckArguments(box, gains.n(), options);
  if (std::string e = scan.Validate(); !e.empty()) throw std::invalid_argument(e);
  RobustCertificateOptions o = options;
  o.maximize_decay = false;
  ScaledGains g = gains;
  LogScanOptions sub = scan;
  sub.relative_tolerance = std::max(scan.relative_tolerance, 1e-6);
  return FindIntervalsWithin(within, sub, [&](double w) {
    if (certified_already)
      for (const Interval& iv : certified_already->intervals)
        if (w >= iv.lo && w <= iv.hi.value_or(certified_already->range_hi)) return Verdict::kProved;
    if (o.Stopped()) return Verdict::kUndecided;
    g.omega = w;
    const RobustCertificate c = SearchCapped(box, ToPhysical(g), o);
    return c.certified()                                       ? Verdict::kProved
           : c.status == RobustCertificate::Status::kUndecided ? Verdict::kUndecided
                                                               : Verdict::kRefuted;
  });
}

}  // namespace adrcert
