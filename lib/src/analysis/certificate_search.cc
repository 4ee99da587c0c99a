#include "adrcert/analysis/certificate_search.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/certified_edge.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/common/fields.h"
#include "adrcert/numerics/verified.h"
#include "analysis/lmi/block_diagonal.h"
#include "analysis/modal_axes.h"
#include "common/check.h"
#include "numerics/damped_newton.h"
#include "numerics/sdp/barrier.h"
#include "numerics/subplex.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::LogDetPositiveDefinite;
}  // namespace

std::string_view ToString(OptimizedCertificate::Status s) {
  // In declaration order: kCertified, kNotFound, kVerificationFailed, kNotApplicable.
  return NameByIndex(s, {"certified", "not_found", "verification_failed", "not_applicable"});
}

std::string CertificateSearchOptions::Validate() const {
  if (std::string e = internal::FirstError(
          {internal::IntegerRangeError("max_center_iterations", max_center_iterations, 1, 1000000),
           internal::IntegerRangeError("max_newton_steps", max_newton_steps, 10, 1000000)});
      !e.empty())
    return e;
  if (!(margin_tolerance > 0.0 && margin_tolerance < 1.0))
    return "margin_tolerance = " + internal::Num(margin_tolerance) +
           ": expected a number in (0, 1)";
  return {};
}

// The convex search (docs/theory.md §7) as a generalized eigenvalue problem over block-diagonal
// P: maximize μ = λ_min(Q(P), P) (Q(P) = −(P A_s + A_sᵀ P)/ω is affine in P), by the method
// of centers with damped-Newton analytic centers of log det(Q̂ − cP̂) + log det P̂, in the
// coordinates of internal::BlockLmi. A certificate exists iff max μ > 0.

// Newton steps allowed per analytic center (it is usually reached in far fewer; the line
// search keeps Q − cP ≻ 0, so μ(P) > c holds at every iterate).
constexpr int kNewtonStepsPerCenter = 50;

// Up to internal::kMaxAxesDenseDerivatives axes the centering's gradient and Hessian are the
// dense products tr(W L_k W L_l) over the basis matrices (O(m N³ + m² N²): at most 31
// unknowns, 12×12 matrices); beyond they come from the basis's rank-four structure
// (BlockLmi::CenterDerivatives, O(N³ + m²); 10× faster at 3 axes). Both are the same sums in
// another order. The optima of the margin are flat in some directions, so round-off decides
// where in them the centers end: the 1- and 2-axis certificates (and the bounds tuned from
// them) stay bit for bit those computed before.

struct CertificateSearcher::Impl {
  Plant plant;
  ScaledGains gains;
  CertificateSearchOptions options;
  int n, N, m;
  internal::BlockLmi lmi;
  internal::BarrierSdpSolver solver;  // its work buffers kept from one ω to the next
  std::optional<MatrixXd> warm;       // last certified P (γ = 1), original coordinates
  MatrixXd paper_P;                   // the paper's P (Q̄ = I, γ = 1), the cold start
  double omega = 0.0;
  // Exists of coupled modal axes (ExistsModalAxes): one searcher per distinct lag, each
  // warm-started along a scan like this one.
  std::vector<std::pair<double, std::unique_ptr<Impl>>> modal;

  Impl(const Plant& p, const ScaledGains& g, const CertificateSearchOptions& o)
      : plant(p), gains(g), options(o), n(p.n()), N(6 * p.n()), lmi(p.n()) {
    internal::CheckGainsMatchPlant(g.n(), n);
    m = lmi.variables();
    const ScaledLyapunovPair lp = SolveScaledLyapunov(gains, IdentityWeights(n));
    paper_P = CompositeP(lp.Pc, lp.Po, 1.0);
  }

  void Setup(double w) {
    omega = w;
    ScaledGains g = gains;
    g.omega = w;
    lmi.SetDynamics(ScaledErrorDynamicsMatrix(plant, g), w);
  }

  // Verification of a candidate: rescale to γ = 1, symmetrize, VerifyCertificate.
  bool Verify(const MatrixXd& P, MatrixXd* Pc, MatrixXd* Po, MatrixXd* Q) const {
    const double gamma = P(5 * n, 5 * n);
    if (!(gamma > 0.0) || !std::isfinite(gamma)) return false;
    MatrixXd pc = P.block(0, 0, 2 * n, 2 * n) / gamma;
    MatrixXd po = P.block(2 * n, 2 * n, 3 * n, 3 * n) / gamma;
    pc = 0.5 * (pc + pc.transpose()).eval();
    po = 0.5 * (po + po.transpose()).eval();
    ScaledGains g = gains;
    g.omega = omega;
    const CertificateVerification v = VerifyCertificate(plant, g, pc, po);
    if (!v.certified()) return false;
    if (Pc) *Pc = pc;
    if (Po) *Po = po;
    if (Q) *Q = v.QY1;
    return true;
  }

  // ψ(y) = log det(Q̂ − cP̂) + log det P̂, the analytic-center barrier; empty outside.
  std::optional<double> Psi(const VectorXd& y, double c) const {
    const MatrixXd Ph = lmi.PHat(y);
    const auto a = LogDetPositiveDefinite(lmi.QHat(y) - c * Ph, nullptr);
    if (!a) return std::nullopt;
    const auto b = LogDetPositiveDefinite(Ph, nullptr);
    if (!b) return std::nullopt;
    return *a + *b;
  }

  // Analytic center of {Q̂ − cP̂ ≻ 0, P̂ ≻ 0, Σ w_i P̂_ii = N} by damped Newton from a strictly
  // feasible y (updated in place). Returns false if y is not strictly feasible.
  bool Center(VectorXd& y, double c, int& evaluations, int max_steps) {
    const auto& Qk = lmi.Qk();
    const auto& Pk = lmi.Pk();
    std::vector<MatrixXd> WL, VP;
    VectorXd g(m);
    MatrixXd H(m, m);
    const auto psi = [&](const VectorXd& yy) { return Psi(yy, c); };
    for (int it = 0; it < max_steps; ++it) {
      if (options.stop && options.stop()) return true;  // y stays strictly feasible
      const MatrixXd Ph = lmi.PHat(y);
      MatrixXd W, V;
      const auto a = LogDetPositiveDefinite(lmi.QHat(y) - c * Ph, &W);
      const auto b = LogDetPositiveDefinite(Ph, &V);
      if (!a || !b) return false;
      ++evaluations;
      if (n > internal::kMaxAxesDenseDerivatives) {
        lmi.CenterDerivatives(W, V, c, g, H);  // g = ∇ψ, H = −∇²ψ
      } else {
        // The same g and H from the dense products over the basis (see
        // internal::kMaxAxesDenseDerivatives).
        WL.resize(m);
        VP.resize(m);
        for (int k = 0; k < m; ++k) {
          WL[k].noalias() = W * (Qk[k] - c * Pk[k]);
          VP[k].noalias() = V * Pk[k];
          g[k] = WL[k].trace() + VP[k].trace();
        }
        for (int k = 0; k < m; ++k)
          for (int l = k; l < m; ++l)
            H(k, l) = H(l, k) = (WL[k].cwiseProduct(WL[l].transpose())).sum() +
                                (VP[k].cwiseProduct(VP[l].transpose())).sum();
      }
      const NewtonStep step = DampedNewtonStep(y, *a + *b, g, H, psi);
      if (step.status != NewtonStep::Status::kMoved || step.decrement < 1e-12) return true;
    }
    return true;
  }

  // Phase one with the reference normalization: maximize s subject to
  // Q̂(y) − s R ⪰ 0, P̂(y) ⪰ 0, Σ w_i P̂_ii = N, with R = P̂(y0) fixed (BlockLmi::PhaseOneProblem).
  // This is a convex SDP whose optimum s* is positive iff a certificate exists, and s = μ(P0)
  // at the start, so s* is on the scale of the margin (not of ‖Q‖). Solved by the SDP layer's
  // barrier path, stopped at the first iterate that certifies. A converged path's gap bound
  // gives s* ≤ s + gap: below 0, no certificate exists (kInfeasible). Otherwise the path is
  // continued from its end with a gap target 100 times smaller (the barrier's initial_gap
  // keeps t), until the gap is at 1e-9 of the scale: then no margin above round-off exists
  // (s* = 0 exactly where A_s is not Hurwitz: P̂ can tend to a singular matrix with Q̂ ⪰ 0).
  // A path that ends unconverged (the step budget, a Hessian neither route solves) proves
  // nothing: kUndecided.
  Verdict PhaseOne(VectorXd& y, double mu_ref, int& evaluations) {
    const internal::SdpProblem problem = lmi.PhaseOneProblem(lmi.PHat(y));
    VectorXd x(m + 1);
    x << y, mu_ref - std::max(0.5 * std::abs(mu_ref), 1e-12);
    const double scale = std::max(std::abs(mu_ref), 1e-12);
    const auto certified_at = [&](const VectorXd& xx) {
      return xx[m] > 0.0 && Verify(lmi.ToP(xx.head(m)), nullptr, nullptr, nullptr);
    };
    internal::SdpOptions o;
    o.stop = certified_at;
    o.cancel = options.stop;
    o.relative_gap = 0.5;
    o.objective_floor = 1e-9 * scale;
    int steps = 0;
    for (;;) {
      o.max_iterations = options.max_newton_steps - steps;
      const internal::SdpSummary r = solver.Solve(problem, x, o);
      steps += r.iterations;
      evaluations += r.iterations;
      if (r.y.size() == m + 1) x = r.y;
      y = x.head(m);
      if (r.stopped()) return Verdict::kProved;
      if (!r.converged()) return Verdict::kUndecided;  // the step budget, or cancelled
      const double s_end = x[m];
      if (s_end + r.gap_bound < 0.0) return Verdict::kRefuted;
      if (r.gap_bound <= 1e-9 * scale)
        return certified_at(x) ? Verdict::kProved : Verdict::kRefuted;
      if (steps >= options.max_newton_steps) return Verdict::kUndecided;
      o.relative_gap *= 0.01;
      o.initial_gap = r.gap_bound;
    }
  }

  struct Search {
    MatrixXd P;       // best P found (γ arbitrary), original coordinates
    double mu = 0.0;  // its margin
    int evaluations = 0;
    std::string note;
    bool certified_early = false;
  };

  // Method of centers for the generalized eigenvalue problem max μ(P) over block-diagonal
  // P ≻ 0 (Boyd, El Ghaoui, Feron & Balakrishnan, LMIs in System and Control Theory, 1994,
  // §2.4): c_k < μ(P_k); P_{k+1} = analytic center of {Q − c_k P ≻ 0, P ≻ 0, Σ w_i P̂_ii = N};
  // c_{k+1} = c_k + θ(μ(P_{k+1}) − c_k). The analytic center needs no normalization of the
  // margin, so the wide scale spread of Q (ω⁻² … ω², 1/(ωT)) does not hurt it. With
  // `stop_at_certificate` it returns at the first verified certificate.
  Search Centers(const MatrixXd& P0, bool stop_at_certificate) {
    Search out;
    out.P = P0;
    out.mu = lmi.MarginOf(P0);
    if (stop_at_certificate && Verify(P0, nullptr, nullptr, nullptr)) {
      out.certified_early = true;
      out.note = "warm start certifies";
      return out;
    }
    lmi.Recenter(P0);
    VectorXd y = lmi.ToY(P0);
    const double theta = 0.9;
    double c = out.mu - std::max(1e-3 * std::abs(out.mu), 1e-12);
    out.note = "iteration limit";
    for (int it = 0; it < options.max_center_iterations; ++it) {
      if (options.stop && options.stop()) {
        out.note = "stopped at the time limit";
        break;
      }
      if (!Center(y, c, out.evaluations, kNewtonStepsPerCenter)) {
        out.note = "lost feasibility";
        break;
      }
      if (options.stop && options.stop()) {  // cut inside the centering: its point not used
        out.note = "stopped at the time limit";
        break;
      }
      const MatrixXd P1 = lmi.ToP(y);
      const double mu1 = lmi.MarginOf(P1);
      if (!(mu1 > c)) {  // the center must satisfy Q − cP ≻ 0: round-off has won
        out.note = "stopped: round-off limits the margin";
        break;
      }
      if (mu1 > out.mu) {
        out.P = P1;
        out.mu = mu1;
        if (stop_at_certificate && mu1 > 0.0 && Verify(P1, nullptr, nullptr, nullptr)) {
          out.certified_early = true;
          out.note = "certificate found";
          return out;
        }
      }
      if (mu1 - c <= options.margin_tolerance * std::max(std::abs(mu1), 1e-300)) {
        out.note = "converged";
        break;
      }
      c += theta * (mu1 - c);
      if (it % 8 == 7) {  // re-balance the coordinates around the current center
        lmi.Recenter(out.P);
        y = lmi.ToY(out.P);
      }
    }
    return out;
  }

  // Cold start: P = diag(P̄c, β P̄o, γ I) from the paper's Lyapunov solutions, with (β, γ)
  // maximizing μ by NLopt's Subplex over log β, log γ ∈ [−60, 60]. The paper's own point
  // (β = γ = 1) is the first evaluated, so the start is never worse than it.
  MatrixXd ColdStart() const {
    const MatrixXd Pc = paper_P.block(0, 0, 2 * n, 2 * n);
    const MatrixXd Po = paper_P.block(2 * n, 2 * n, 3 * n, 3 * n);
    const auto margin = [&](std::span<const double> z) {
      const double mu = lmi.MarginOf(CompositeP(Pc, std::exp(z[0]) * Po, std::exp(z[1])));
      return std::isfinite(mu) ? mu : -1e300;
    };
    internal::SubplexOptions o;
    o.maximize = true;
    o.lower = {-60.0, -60.0};
    o.upper = {60.0, 60.0};
    o.max_evaluations = 300;
    o.xtol_abs = 1e-3;
    o.initial_step = {4.0, 4.0};
    std::vector<double> z{0.0, 0.0};
    double best = 0.0;
    internal::Subplex(margin, z, best, o);
    return CompositeP(Pc, std::exp(z[0]) * Po, std::exp(z[1]));
  }

  MatrixXd StartPoint() const { return warm ? *warm : ColdStart(); }

  Verdict ExistsWhole(double w);
  std::optional<Verdict> ExistsModalAxes(double w);
};

CertificateSearcher::CertificateSearcher(const Plant& plant, const ScaledGains& gains,
                                         const CertificateSearchOptions& options) {
  if (const std::string err = options.Validate(); !err.empty()) throw std::invalid_argument(err);
  impl_ = std::make_unique<Impl>(plant, gains, options);
}

CertificateSearcher::~CertificateSearcher() = default;

namespace {

// More coupled axes than this are searched per modal axis where they split (below).
constexpr int kMaxAxesSearchedWhole = 4;

// The one-axis certificates of coupled modal axes on the loop: axis i's diag(P̄c, P̄o, 1)
// (`axis[i]`, of its one-axis loop with B = 1) placed on the interleaved modal coordinates
// c·n + i and carried back by S = blkdiag(B⁻¹ ×5, I) (ẽ and z̃̃ are x-type blocks
// throughout). Double precision: the caller verifies the (P̄c, P̄o) returned.
std::pair<MatrixXd, MatrixXd> LiftModalAxes(const MatrixXd& B,
                                            const std::vector<const MatrixXd*>& axis) {
  const int n = static_cast<int>(B.rows());
  MatrixXd Pc_m = MatrixXd::Zero(2 * n, 2 * n), Po_m = MatrixXd::Zero(3 * n, 3 * n);
  for (int i = 0; i < n; ++i) {
    const MatrixXd& P1 = *axis[static_cast<std::size_t>(i)];
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) Pc_m(a * n + i, b * n + i) = P1(a, b);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) Po_m(a * n + i, b * n + i) = P1(2 + a, 2 + b);
  }
  return {internal::FromModal(B, Pc_m, 2), internal::FromModal(B, Po_m, 3)};
}

// Coupled axes whose law cancels B exactly, with the same gains on every axis, are one-axis
// loops with B = 1 in ẽ = B⁻¹e, z̃̃ = B⁻¹z̃ (ũ unchanged): A_s = S⁻¹Ã_sS with
// S = blkdiag(B⁻¹ ×5, I) and Ã_s block-diagonal per axis (docs/theory.md §11 "modal axes"; the
// rows of §2 with B0 = B and scalar gains). The block-diagonal class diag(P̄c, P̄o, γI) maps
// onto itself under S (γ = 1 on every axis), and compressing any member to one modal axis
// gives one of that axis with at least its margin, so the best margin is the worst axis's
// best: the one-axis certificates of the distinct lags, placed on the interleaved
// coordinates c·n + i and carried back by S. The lift is verified like any candidate
// (VerifyCertificate); std::nullopt where the split does not apply, where n ≤
// kMaxAxesSearchedWhole (those answers stay the whole search's), or where an axis's
// certificate or the lift fails verification (the whole search answers).
std::optional<OptimizedCertificate> SearchModalAxes(const Plant& plant, const ScaledGains& gains,
                                                    const CertificateSearchOptions& options) {
  const int n = plant.n();
  if (n <= kMaxAxesSearchedWhole || !internal::ModalPlant(plant, gains)) return std::nullopt;
  const ScaledGains one = internal::OneAxisGains(gains, 0);
  // By distinct lag: the certificate and its diag(P̄c, P̄o, 1).
  std::vector<std::tuple<double, OptimizedCertificate, MatrixXd>> solved;
  std::vector<std::size_t> lag_of(static_cast<std::size_t>(n));  // axis → entry of `solved`
  int evaluations = 0;
  for (int i = 0; i < n; ++i) {
    const double T = plant.T[i];
    auto it = std::find_if(solved.begin(), solved.end(),
                           [&](const auto& e) { return std::get<0>(e) == T; });
    if (it == solved.end()) {
      OptimizedCertificate c = SearchCertificate(
          MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, T)), one, options);
      evaluations += c.evaluations;
      if (!c.certified() && options.stop && options.stop()) {
        // Cut by the budget: nothing found, and nothing shown absent.
        c.evaluations = evaluations;
        c.solver_note = "stopped at the time limit";
        c.T_scale.reset();
        c.T_cert.resize(0);
        return c;
      }
      if (c.status == OptimizedCertificate::Status::kNotFound) {
        // No certificate on one axis: none for the loop (the compression above).
        c.evaluations = evaluations;
        c.solver_note = "per axis in modal coordinates (B_model = B, alike gains): axis " +
                        std::to_string(i) + " has none (" + c.solver_note + ")";
        c.T_scale.reset();
        c.T_cert.resize(0);
        return c;
      }
      if (!c.certified()) return std::nullopt;
      MatrixXd P1 = CompositeP(c.Pc, c.Po, 1.0);
      solved.emplace_back(T, std::move(c), std::move(P1));
      it = solved.end() - 1;
    }
    lag_of[static_cast<std::size_t>(i)] = static_cast<std::size_t>(it - solved.begin());
  }
  std::vector<const MatrixXd*> axis;  // once `solved` no longer grows
  for (const std::size_t k : lag_of) axis.push_back(&std::get<2>(solved[k]));
  const auto [Pc, Po] = LiftModalAxes(plant.B, axis);
  const CertificateVerification v = VerifyCertificate(plant, gains, Pc, Po);
  if (!v.certified()) return std::nullopt;
  OptimizedCertificate out;
  out.status = OptimizedCertificate::Status::kCertified;
  out.Pc = Pc;
  out.Po = Po;
  out.QY1 = v.QY1;
  out.evaluations = evaluations;
  out.solver_note = "per axis in modal coordinates (B_model = B, alike gains): " +
                    std::to_string(solved.size()) + " one-axis searches, lifted and verified";
  out.margin = VerifiedGeneralizedLambdaMin(v.QY1, CompositeP(Pc, Po, 1.0)).value_or(0.0);
  out.lambda_min = VerifiedPositiveLambdaMin(0.5 * (v.QY1 + v.QY1.transpose())).value_or(0.0);
  out.check = CheckPositiveDefinite(v.QY1, kDefaultPositiveDefiniteMargin, true);
  out.T_scale = CertifiedTimeConstantScale(v.QY1, plant, gains.omega);
  if (out.T_scale) out.T_cert = *out.T_scale * plant.T;
  return out;
}

}  // namespace

Verdict CertificateSearcher::Impl::ExistsWhole(double w) {
  Setup(w);
  const MatrixXd P0 = StartPoint();
  MatrixXd Pc, Po;
  if (!Verify(P0, &Pc, &Po, nullptr)) {
    lmi.Recenter(P0);
    VectorXd y = lmi.ToY(P0);
    int evaluations = 0;
    const Verdict f = PhaseOne(y, lmi.MarginOf(P0), evaluations);
    if (f != Verdict::kProved) return f;
    if (!Verify(lmi.ToP(y), &Pc, &Po, nullptr)) return Verdict::kUndecided;
  }
  warm = CompositeP(Pc, Po, 1.0);
  return Verdict::kProved;
}

// Coupled modal axes beyond kMaxAxesSearchedWhole (as SearchModalAxes): by the compression
// argument a block-diagonal certificate exists iff one exists on the one-axis loop (B = 1)
// of every distinct lag. So one axis refuted refutes the loop; all proved, their
// certificates are placed on the interleaved modal coordinates, carried back by S and
// verified on the loop (VerifyCertificate), which proves it. std::nullopt where the split
// does not apply, an axis is undecided, or the lift fails the verification: the whole phase
// one answers then.
std::optional<Verdict> CertificateSearcher::Impl::ExistsModalAxes(double w) {
  if (!options.reduce_axes || n <= kMaxAxesSearchedWhole || !internal::ModalPlant(plant, gains))
    return std::nullopt;
  if (modal.empty())
    for (int i = 0; i < n; ++i) {
      const double T = plant.T[i];
      if (std::none_of(modal.begin(), modal.end(), [&](const auto& e) { return e.first == T; }))
        modal.emplace_back(
            T, std::make_unique<Impl>(MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, T)),
                                      internal::OneAxisGains(gains, 0), options));
    }
  for (auto& [T, axis] : modal) {
    const Verdict v = axis->ExistsWhole(w);
    if (v == Verdict::kRefuted) return Verdict::kRefuted;
    if (v != Verdict::kProved) return std::nullopt;
  }
  std::vector<const MatrixXd*> axis(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double T = plant.T[i];
    const auto it =
        std::find_if(modal.begin(), modal.end(), [&](const auto& e) { return e.first == T; });
    axis[static_cast<std::size_t>(i)] = &*it->second->warm;  // diag(P̄c, P̄o, 1)
  }
  const auto [Pc, Po] = LiftModalAxes(plant.B, axis);
  ScaledGains g = gains;
  g.omega = w;
  if (!VerifyCertificate(plant, g, Pc, Po).certified()) return std::nullopt;
  warm = CompositeP(Pc, Po, 1.0);
  return Verdict::kProved;
}

Verdict CertificateSearcher::Exists(double omega) {
  internal::CheckPositive(omega, "omega");
  Impl& s = *impl_;
  if (!s.plant.model_matches()) return Verdict::kRefuted;
  if (s.options.stop && s.options.stop()) return Verdict::kUndecided;
  if (const std::optional<Verdict> modal = s.ExistsModalAxes(omega)) return *modal;
  if (s.options.stop && s.options.stop()) return Verdict::kUndecided;  // cut inside an axis's
  return s.ExistsWhole(omega);
}

OptimizedCertificate CertificateSearcher::Optimize(double omega) {
  internal::CheckPositive(omega, "omega");
  Impl& s = *impl_;
  OptimizedCertificate out;
  if (!s.plant.model_matches()) return out;
  {
    ScaledGains g = s.gains;
    g.omega = omega;
    if (std::optional<OptimizedCertificate> modal = SearchModalAxes(s.plant, g, s.options)) {
      if (modal->certified()) s.warm = CompositeP(modal->Pc, modal->Po, 1.0);
      return *modal;
    }
  }
  s.Setup(omega);
  const Impl::Search r = s.Centers(s.StartPoint(), false);
  out.evaluations = r.evaluations;
  out.solver_note = r.note;
  out.margin = r.mu;
  MatrixXd Pc, Po, Q;
  if (!(r.mu > 0.0)) {
    out.status = OptimizedCertificate::Status::kNotFound;
    return out;
  }
  if (!s.Verify(r.P, &Pc, &Po, &Q)) {
    out.status = OptimizedCertificate::Status::kVerificationFailed;
    return out;
  }
  s.warm = CompositeP(Pc, Po, 1.0);
  out.status = OptimizedCertificate::Status::kCertified;
  out.Pc = Pc;
  out.Po = Po;
  out.QY1 = Q;
  // Reported margins are proved lower bounds (the SDP's own μ is an estimate).
  out.margin = VerifiedGeneralizedLambdaMin(Q, CompositeP(Pc, Po, 1.0)).value_or(0.0);
  out.lambda_min = VerifiedPositiveLambdaMin(0.5 * (Q + Q.transpose())).value_or(0.0);
  out.check = CheckPositiveDefinite(Q, kDefaultPositiveDefiniteMargin, true);
  out.T_scale = CertifiedTimeConstantScale(Q, s.plant, omega);
  if (out.T_scale) out.T_cert = *out.T_scale * s.plant.T;
  return out;
}

OptimizedCertificate SearchCertificate(const Plant& plant, const ScaledGains& gains,
                                       const CertificateSearchOptions& options) {
  CertificateSearcher searcher(plant, gains, options);
  return searcher.Optimize(gains.omega);
}

IntervalSet OptimizedCertificateOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                               const IntervalSet& exact, const LogScanOptions& scan,
                                               const CertificateSearchOptions& options) {
  if (const std::string err = scan.Validate(); !err.empty()) throw std::invalid_argument(err);
  if (const std::string err = options.Validate(); !err.empty()) throw std::invalid_argument(err);
  IntervalSet out;
  out.range_lo = scan.lo;
  out.range_hi = scan.hi;
  if (!plant.model_matches()) return out;
  const std::optional<double> top = exact.sup();
  const CertifiedEdge e = OptimizedCertifiedEdge(plant, gains, scan.hi, top.value_or(0.0),
                                                 options.reduce_axes, options.stop);
  out.evaluations = 1;
  if (e.cancelled) {  // the budget ran out inside the SDP: nothing proved
    out.undecided = 1;
    return out;
  }
  // A converged end is the edge: the barrier's last centering was near-central (λ² < 1e-3
  // from a factorization consistent with H ⪰ 0 — a Cholesky factor (≥ 64 unknowns) or an LDLᵀ
  // with positive pivots, or the QR of the Hessian's square root late on the path,
  // numerics/sdp/barrier.cc), so its gap bound
  // m/t < 1e-8·ρ holds (2m/t for the inexact centering) and no block-diagonal certificate
  // exists above ω0/(ρ(1 − 2e-8)), up to the solver's accuracy. (Before the pivots were checked, an
  // indefinite solve's negative λ² passed as "stationary" and near the Hurwitz boundary the path
  // "converged" 4.5 decades inside the edge; certified_edge_test.cc.) A non-converged end (the step
  // budget, e.g. n = 4, or a Hessian neither route solves) is a verified lower bracket only: the
  // existence test just above it decides, and where it certifies the end moves up by growing steps
  // (1e-7, 1e-6, … relative) and is bisected to the scan's tolerance — the set is an
  // interval, so this is its edge. An undecided edge (no verified end) leaves the set to the
  // scan-and-bisection.
  if (e.status == CertifiedEdge::Status::kUndecided)
    return OptimizedCertificateOmegaIntervalsByBisection(plant, gains, exact, scan, options);
  double end = e.omega;
  if (e.status == CertifiedEdge::Status::kFound && !e.reaches_range_end && !e.converged) {
    CertificateSearcher searcher(plant, gains, options);
    auto exists = [&](double w) {
      ++out.evaluations;
      const Verdict f = searcher.Exists(w);
      out.undecided += f == Verdict::kUndecided;
      return f == Verdict::kProved;
    };
    end = ExtendUpLog(exists, end, top.value_or(scan.hi), 1e-7,
                      std::max(scan.relative_tolerance, 1e-9));
  }
  // Below the searched range nothing is reported (as the scan would not).
  if (e.status != CertifiedEdge::Status::kFound || end < scan.lo) return out;
  // Every ω in (0, ω_c] is certified by the same P (certified_edge.cc), the ωT → 0 limit
  // included.
  Interval iv;
  iv.lo = 0.0;
  if (!e.reaches_range_end) iv.hi = end;
  iv.interior = kInteriorByNestedCertificate;
  out.intervals.push_back(iv);
  return out;
}

IntervalSet OptimizedCertificateOmegaIntervalsByBisection(const Plant& plant,
                                                          const ScaledGains& gains,
                                                          const IntervalSet& exact,
                                                          const LogScanOptions& scan,
                                                          const CertificateSearchOptions& options) {
  if (const std::string err = scan.Validate(); !err.empty()) throw std::invalid_argument(err);
  IntervalSet out;
  out.range_lo = scan.lo;
  out.range_hi = scan.hi;
  if (!plant.model_matches()) return out;
  CertificateSearcher searcher(plant, gains, options);
  return FindIntervalsWithin(
      exact, scan, [&](double w) { return searcher.Exists(w); },
      [&](const Interval& ev, Interval& iv) {
        // ωT → 0 limit: always certifiable (see header)
        if (iv.lo_at_range_start && ev.lo == 0.0) {
          iv.lo_at_range_start = false;
          iv.lo = 0.0;
        }
      });
}

}  // namespace adrcert
