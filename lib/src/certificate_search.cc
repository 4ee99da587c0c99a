#include "adrcert/certificate_search.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>
#include <utility>

#include "adrcert/error_dynamics.h"
#include "adrcert/paper_certificate.h"
#include "check.h"
#include "nlopt_run.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd BlockDiag(const MatrixXd& Pc, const MatrixXd& Po, double gamma, int n) {
  MatrixXd P = MatrixXd::Zero(6 * n, 6 * n);
  P.block(0, 0, 2 * n, 2 * n) = Pc;
  P.block(2 * n, 2 * n, 3 * n, 3 * n) = Po;
  P.block(5 * n, 5 * n, n, n) = gamma * MatrixXd::Identity(n, n);
  return P;
}

}  // namespace

std::string CertificateSearchOptions::Validate() const {
  if (max_center_iterations < 1 || max_center_iterations > 1000000)
    return "max_center_iterations = " + std::to_string(max_center_iterations) +
           ": expected an integer in [1, 1000000]";
  if (max_newton_steps < 10 || max_newton_steps > 1000000)
    return "max_newton_steps = " + std::to_string(max_newton_steps) +
           ": expected an integer in [10, 1000000]";
  if (!(margin_tolerance > 0.0 && margin_tolerance < 1.0))
    return "margin_tolerance = " + internal::Num(margin_tolerance) +
           ": expected a number in (0, 1)";
  return {};
}

// The convex search (MATH.md §7) as a generalized eigenvalue problem over block-diagonal
// P: maximize μ = λ_min(Q(P), P) (Q(P) = −(P A_s + A_sᵀ P)/ω is affine in P), by the method
// of centers with damped-Newton analytic centers of log det(Q̂ − cP̂) + log det P̂, in
// coordinates P = F⁻¹P̂F⁻¹, Q = F⁻¹Q̂F⁻¹ that put the current point's Q diagonal at one,
// with a weighted trace of P̂ fixed (eliminating γ̂). A certificate exists iff max μ > 0.

// Newton steps allowed per analytic center (it is usually reached in far fewer; the line
// search keeps Q − cP ≻ 0, so μ(P) > c holds at every iterate).
constexpr int kNewtonStepsPerCenter = 50;

struct CertificateSearcher::Impl {
  Plant plant;
  ScaledGains gains;
  CertificateSearchOptions options;
  int n, N, m;
  std::vector<std::pair<int, int>> vars;  // (i, j), i ≤ j: entries of P̂c and P̂o
  std::optional<MatrixXd> warm;           // last certified P (γ = 1), original coordinates
  MatrixXd paper_P;                       // the paper's P (Q̄ = I, γ = 1), the cold start

  double omega = 0.0;
  MatrixXd A;  // A_s(ω)
  VectorXd f;  // current congruence diagonal
  VectorXd w;  // normalization weights (see Recenter)
  // Affine maps of the variables y (entries of P̂c, P̂o): Q̂(y) = q0 + Σ y_k Qk,
  // P̂(y) = p0 + Σ y_k Pk.
  MatrixXd q0, p0;
  std::vector<MatrixXd> Qk, Pk;

  Impl(const Plant& p, const ScaledGains& g, const CertificateSearchOptions& o)
      : plant(p), gains(g), options(o), n(p.n()), N(6 * p.n()) {
    internal::CheckGainsMatchPlant(g.n(), n);
    for (int i = 0; i < 2 * n; ++i)
      for (int j = i; j < 2 * n; ++j) vars.emplace_back(i, j);
    for (int i = 2 * n; i < 5 * n; ++i)
      for (int j = i; j < 5 * n; ++j) vars.emplace_back(i, j);
    m = static_cast<int>(vars.size());
    const ScaledLyapunovPair lp = SolveScaledLyapunov(gains, IdentityWeights(n));
    paper_P = BlockDiag(lp.Pc, lp.Po, 1.0, n);
  }

  void Setup(double w) {
    omega = w;
    ScaledGains g = gains;
    g.omega = w;
    A = ScaledErrorDynamicsMatrix(plant, g);
  }

  // Coordinates around P_ref (positive definite): F makes the diagonal of Q̂ = F Q F one
  // where it is positive (else that of P̂), with a common value on the ũ block.
  void Recenter(const MatrixXd& P_ref) {
    const MatrixXd Qr = -(P_ref * A + A.transpose() * P_ref) / omega;
    f.resize(N);
    for (int i = 0; i < N; ++i) {
      const double q = Qr(i, i), p = P_ref(i, i);
      f[i] = q > 0.0 && std::isfinite(q) ? 1.0 / std::sqrt(q) : 1.0 / std::sqrt(p);
    }
    f.tail(n).setConstant(std::exp(f.tail(n).array().log().mean()));
    const MatrixXd Ah = f.cwiseInverse().asDiagonal() * A * f.asDiagonal();
    auto q_of = [&](const MatrixXd& E) -> MatrixXd {
      return -(E * Ah + Ah.transpose() * E) / omega;
    };
    // Normalization Σ_i w_i P̂_ii = N with w_i = 1/P̂_ref,ii, so every term is 1 at the
    // reference and eliminating γ̂ = (N − Σ_{i∉ũ} w_i P̂_ii)/(n w_u) involves no cancellation
    // (a plain trace would: P̂_uu can be 1e-8 of the rest when ωT is small).
    const VectorXd pref = (f.asDiagonal() * P_ref * f.asDiagonal()).diagonal();
    w = pref.cwiseInverse();
    const MatrixXd Eu = [&] {
      MatrixXd E = MatrixXd::Zero(N, N);
      E.block(5 * n, 5 * n, n, n).setIdentity();
      return E;
    }();
    const double wu = w[5 * n];
    const MatrixXd Eg = Eu * (static_cast<double>(N) / (n * wu));
    p0 = Eg;
    q0 = q_of(Eg);
    Qk.resize(m);
    Pk.resize(m);
    for (int k = 0; k < m; ++k) {
      const auto [i, j] = vars[k];
      MatrixXd E = MatrixXd::Zero(N, N);
      E(i, j) = 1.0;
      E(j, i) = 1.0;
      if (i == j) E -= Eu * (w[i] / (n * wu));  // e_i e_iᵀ − (w_i/(n w_u)) E_ũ
      Pk[k] = E;
      Qk[k] = q_of(E);
    }
  }

  VectorXd ToY(const MatrixXd& P) const {
    MatrixXd Ph = f.asDiagonal() * P * f.asDiagonal();
    Ph *= N / w.dot(Ph.diagonal());
    VectorXd y(m);
    for (int k = 0; k < m; ++k) y[k] = Ph(vars[k].first, vars[k].second);
    return y;
  }

  MatrixXd PHat(const VectorXd& y) const {
    MatrixXd P = p0;
    for (int k = 0; k < m; ++k) P += y[k] * Pk[k];
    return P;
  }
  MatrixXd QHat(const VectorXd& y) const {
    MatrixXd Q = q0;
    for (int k = 0; k < m; ++k) Q += y[k] * Qk[k];
    return Q;
  }
  MatrixXd ToP(const VectorXd& y) const {
    return f.cwiseInverse().asDiagonal() * PHat(y) * f.cwiseInverse().asDiagonal();
  }

  // Verification of a candidate: rescale to γ = 1, recompute Q_Y1 from the block formula,
  // Cholesky with margin on it and on the independent construction, P̄c, P̄o ≻ 0.
  bool Verify(const MatrixXd& P, MatrixXd* Pc, MatrixXd* Po, MatrixXd* Q) const {
    const double gamma = P(5 * n, 5 * n);
    if (!(gamma > 0.0) || !std::isfinite(gamma)) return false;
    MatrixXd pc = P.block(0, 0, 2 * n, 2 * n) / gamma;
    MatrixXd po = P.block(2 * n, 2 * n, 3 * n, 3 * n) / gamma;
    pc = 0.5 * (pc + pc.transpose()).eval();
    po = 0.5 * (po + po.transpose()).eval();
    ScaledGains g = gains;
    g.omega = omega;
    const MatrixXd qy1 = QY1Matrix(plant, g, pc, po);
    if (!CheckPositiveDefinite(qy1).positive_definite) return false;
    if (!CheckPositiveDefinite(QY1FromScaledDynamics(plant, g, pc, po)).positive_definite)
      return false;
    if (Eigen::LLT<MatrixXd>(pc).info() != Eigen::Success) return false;
    if (Eigen::LLT<MatrixXd>(po).info() != Eigen::Success) return false;
    if (Pc) *Pc = pc;
    if (Po) *Po = po;
    if (Q) *Q = qy1;
    return true;
  }

  // log det of a symmetric matrix if positive definite.
  static std::optional<double> LogDet(const MatrixXd& M, MatrixXd* inverse) {
    Eigen::LLT<MatrixXd> llt(M);
    if (llt.info() != Eigen::Success) return std::nullopt;
    const auto& Lm = llt.matrixLLT();
    double ld = 0.0;
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      if (!(Lm(i, i) > 0.0)) return std::nullopt;
      ld += 2.0 * std::log(Lm(i, i));
    }
    if (inverse) *inverse = llt.solve(MatrixXd::Identity(M.rows(), M.rows()));
    return ld;
  }

  // ψ(y) = log det(Q̂ − cP̂) + log det P̂, the analytic-center barrier; empty outside.
  std::optional<double> Psi(const VectorXd& y, double c) const {
    const MatrixXd Ph = PHat(y);
    const auto a = LogDet(QHat(y) - c * Ph, nullptr);
    if (!a) return std::nullopt;
    const auto b = LogDet(Ph, nullptr);
    if (!b) return std::nullopt;
    return *a + *b;
  }

  // Analytic center of {Q̂ − cP̂ ≻ 0, P̂ ≻ 0, Σ w_i P̂_ii = N} by damped Newton from a strictly
  // feasible y (updated in place). Returns false if y is not strictly feasible.
  bool Center(VectorXd& y, double c, int& evaluations, int max_steps) {
    std::vector<MatrixXd> WL(m), VP(m);
    VectorXd g(m);
    MatrixXd H(m, m);
    for (int it = 0; it < max_steps; ++it) {
      const MatrixXd Ph = PHat(y);
      MatrixXd W, V;
      const auto a = LogDet(QHat(y) - c * Ph, &W);
      const auto b = LogDet(Ph, &V);
      if (!a || !b) return false;
      ++evaluations;
      for (int k = 0; k < m; ++k) {
        WL[k].noalias() = W * (Qk[k] - c * Pk[k]);
        VP[k].noalias() = V * Pk[k];
        g[k] = WL[k].trace() + VP[k].trace();
      }
      for (int k = 0; k < m; ++k)
        for (int l = k; l < m; ++l)
          H(k, l) = H(l, k) = (WL[k].cwiseProduct(WL[l].transpose())).sum() +
                              (VP[k].cwiseProduct(VP[l].transpose())).sum();  // −∇²ψ
      Eigen::LDLT<MatrixXd> ldlt(H);
      if (ldlt.info() != Eigen::Success) return true;
      const VectorXd step = ldlt.solve(g);
      const double decrement = g.dot(step);  // Newton decrement λ²
      if (!(decrement > 1e-14)) return true;
      const double psi0 = *a + *b;
      double t = decrement > 0.25 ? 1.0 / (1.0 + std::sqrt(decrement)) : 1.0;  // damped
      bool moved = false;
      for (int ls = 0; ls < 60; ++ls, t *= 0.5) {
        const VectorXd y1 = y + t * step;
        const auto psi1 = Psi(y1, c);
        if (psi1 && *psi1 >= psi0 + 0.25 * t * decrement) {
          y = y1;
          moved = true;
          break;
        }
      }
      if (!moved || decrement < 1e-12) return true;
    }
    return true;
  }

  // Phase one with the reference normalization: maximize s subject to
  // Q̂(y) − s R ⪰ 0, P̂(y) ⪰ 0, Σ w_i P̂_ii = N, with R = P̂(y0) fixed. This is a convex SDP whose
  // optimum s* is positive iff a certificate exists, and s = μ(P0) at the start, so s* is
  // on the scale of the margin (not of ‖Q‖). Barrier path-following (Boyd & Vandenberghe
  // §11.3): maximize s + β[log det(Q̂ − sR) + log det P̂], β ← β/10; at a central point
  // s* − s ≤ 2Nβ. Returns +1 (verified certificate, y updated), −1 (s* < 0 proved up to
  // the centering accuracy) or 0 (undecided within the step budget).
  int PhaseOne(VectorXd& y, double mu_ref, int& evaluations) {
    const MatrixXd R = PHat(y);
    const int dim = m + 1;
    double s = mu_ref - std::max(0.5 * std::abs(mu_ref), 1e-12);
    const double scale = std::max(std::abs(mu_ref), 1e-12);
    std::vector<MatrixXd> WL(m), VP(m);
    VectorXd g(dim);
    MatrixXd H(dim, dim);
    auto phi = [&](const VectorXd& yy, double ss, double beta) -> std::optional<double> {
      const MatrixXd Ph = PHat(yy);
      const auto a = LogDet(QHat(yy) - ss * R, nullptr);
      if (!a) return std::nullopt;
      const auto b = LogDet(Ph, nullptr);
      if (!b) return std::nullopt;
      return ss + beta * (*a + *b);
    };
    int steps = 0;
    for (double beta = scale / (2.0 * N); beta * 2 * N > 1e-9 * scale; beta *= 0.1) {
      double decrement = 1.0;
      for (int it = 0; it < 50 && steps < options.max_newton_steps; ++it, ++steps) {
        const MatrixXd Ph = PHat(y);
        MatrixXd W, V;
        if (!LogDet(QHat(y) - s * R, &W) || !LogDet(Ph, &V)) return 0;
        ++evaluations;
        const MatrixXd WR = W * R;
        for (int k = 0; k < m; ++k) {
          WL[k].noalias() = W * Qk[k];
          VP[k].noalias() = V * Pk[k];
          g[k] = beta * (WL[k].trace() + VP[k].trace());
        }
        g[m] = 1.0 - beta * WR.trace();
        for (int k = 0; k < m; ++k) {
          for (int l = k; l < m; ++l)
            H(k, l) = H(l, k) = beta * ((WL[k].cwiseProduct(WL[l].transpose())).sum() +
                                        (VP[k].cwiseProduct(VP[l].transpose())).sum());
          H(k, m) = H(m, k) = -beta * (WL[k].cwiseProduct(WR.transpose())).sum();
        }
        H(m, m) = beta * (WR.cwiseProduct(WR.transpose())).sum();  // H = −∇²
        Eigen::LDLT<MatrixXd> ldlt(H);
        if (ldlt.info() != Eigen::Success) break;
        const VectorXd step = ldlt.solve(g);
        decrement = g.dot(step) / beta;  // λ² of the barrier-scaled problem
        if (!(decrement > 1e-14)) break;
        const double phi0 = *phi(y, s, beta);
        double t = decrement > 0.25 ? 1.0 / (1.0 + std::sqrt(decrement)) : 1.0;
        bool moved = false;
        for (int ls = 0; ls < 60; ++ls, t *= 0.5) {
          const VectorXd y1 = y + t * step.head(m);
          const double s1 = s + t * step[m];
          const auto phi1 = phi(y1, s1, beta);
          if (phi1 && *phi1 >= phi0 + 0.25 * t * beta * decrement) {
            y = y1;
            s = s1;
            moved = true;
            break;
          }
        }
        if (!moved) break;
        if (s > 0.0 && Verify(ToP(y), nullptr, nullptr, nullptr)) return +1;
        if (decrement < 1e-8) break;
      }
      // Near-central point: s* ≤ s + 2Nβ (duality gap of the central path).
      if (decrement < 1e-2 && s + 2.0 * N * beta < 0.0) return -1;
      if (steps >= options.max_newton_steps) return 0;
    }
    return s > 0.0 && Verify(ToP(y), nullptr, nullptr, nullptr) ? +1 : -1;
  }

  // μ(P) = λ_min(Q(P), P) for P ≻ 0 (scale- and coordinate-free).
  double MarginOf(const MatrixXd& P) const {
    return GeneralizedLambdaMin(-(P * A + A.transpose() * P) / omega, 0.5 * (P + P.transpose()));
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
    out.mu = MarginOf(P0);
    if (stop_at_certificate && Verify(P0, nullptr, nullptr, nullptr)) {
      out.certified_early = true;
      out.note = "warm start certifies";
      return out;
    }
    Recenter(P0);
    VectorXd y = ToY(P0);
    const double theta = 0.9;
    double c = out.mu - std::max(1e-3 * std::abs(out.mu), 1e-12);
    out.note = "iteration limit";
    for (int it = 0; it < options.max_center_iterations; ++it) {
      if (!Center(y, c, out.evaluations, kNewtonStepsPerCenter)) {
        out.note = "lost feasibility";
        break;
      }
      const MatrixXd P1 = ToP(y);
      const double mu1 = MarginOf(P1);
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
        Recenter(out.P);
        y = ToY(out.P);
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
    struct Data {
      const Impl* self;
      const MatrixXd *Pc, *Po;
    } data{this, &Pc, &Po};
    auto objective = [](unsigned, const double* z, double*, void* d) -> double {
      const Data& D = *static_cast<const Data*>(d);
      const MatrixXd P = BlockDiag(*D.Pc, std::exp(z[0]) * *D.Po, std::exp(z[1]), D.self->n);
      const double mu = D.self->MarginOf(P);
      return std::isfinite(mu) ? mu : -1e300;
    };
    nlopt::opt o(nlopt::LN_SBPLX, 2);
    o.set_lower_bounds(std::vector<double>{-60.0, -60.0});
    o.set_upper_bounds(std::vector<double>{60.0, 60.0});
    o.set_max_objective(objective, &data);
    o.set_maxeval(300);
    o.set_xtol_abs(1e-3);
    o.set_initial_step(std::vector<double>{4.0, 4.0});
    std::vector<double> z{0.0, 0.0};
    double best = 0.0;
    internal::RunNlopt(o, z, best, "NLopt Subplex");
    return BlockDiag(Pc, std::exp(z[0]) * Po, std::exp(z[1]), n);
  }

  MatrixXd StartPoint() const { return warm ? *warm : ColdStart(); }
};

CertificateSearcher::CertificateSearcher(const Plant& plant, const ScaledGains& gains,
                                         const CertificateSearchOptions& options) {
  if (const std::string err = options.Validate(); !err.empty()) throw std::invalid_argument(err);
  impl_ = new Impl(plant, gains, options);
}

CertificateSearcher::~CertificateSearcher() { delete impl_; }

bool CertificateSearcher::Exists(double omega) {
  internal::CheckPositive(omega, "omega");
  Impl& s = *impl_;
  if (!s.plant.model_matches()) return false;
  s.Setup(omega);
  const MatrixXd P0 = s.StartPoint();
  MatrixXd Pc, Po;
  if (!s.Verify(P0, &Pc, &Po, nullptr)) {
    s.Recenter(P0);
    VectorXd y = s.ToY(P0);
    int evaluations = 0;
    if (s.PhaseOne(y, s.MarginOf(P0), evaluations) != +1) return false;
    if (!s.Verify(s.ToP(y), &Pc, &Po, nullptr)) return false;
  }
  s.warm = BlockDiag(Pc, Po, 1.0, s.n);
  return true;
}

OptimizedCertificate CertificateSearcher::Optimize(double omega) {
  internal::CheckPositive(omega, "omega");
  Impl& s = *impl_;
  OptimizedCertificate out;
  if (!s.plant.model_matches()) return out;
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
  s.warm = BlockDiag(Pc, Po, 1.0, s.n);
  out.status = OptimizedCertificate::Status::kCertified;
  out.certified = true;
  out.Pc = Pc;
  out.Po = Po;
  out.QY1 = Q;
  out.margin = GeneralizedLambdaMin(Q, BlockDiag(Pc, Po, 1.0, s.n));
  out.lambda_min = SymmetricLambdaMin(Q);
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
  IntervalSet out;
  out.range_lo = scan.lo;
  out.range_hi = scan.hi;
  if (!plant.model_matches()) return out;
  CertificateSearcher searcher(plant, gains, options);
  for (const Interval& ev : exact.intervals) {
    LogScanOptions sub = scan;
    sub.lo = std::max(ev.lo, scan.lo);
    sub.hi = ev.hi ? *ev.hi : scan.hi;
    if (!(sub.hi > sub.lo)) continue;
    IntervalSet part = FindIntervalsLog([&](double w) { return searcher.Exists(w); }, sub);
    out.evaluations += part.evaluations;
    for (Interval iv : part.intervals) {
      if (iv.lo_at_range_start) {
        iv.lo_at_range_start = false;
        if (ev.lo == 0.0) {
          iv.lo = 0.0;  // ωT → 0 limit: always certifiable (see header)
        } else if (ev.lo > scan.lo) {
          // starts at the exact set's boundary (found by bisection there)
        } else {
          iv.lo_at_range_start = true;
        }
      }
      if (!iv.hi && ev.hi) iv.hi = ev.hi;  // cannot exceed the exact stable set
      out.intervals.push_back(iv);
    }
  }
  return out;
}

}  // namespace adrcert
