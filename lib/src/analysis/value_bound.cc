#include "adrcert/analysis/value_bound.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "../numerics/sdp/barrier.h"
#include "adrcert/common/fields.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/spectral.h"
#include "analysis/lmi/ellipsoid.h"

namespace adrcert {

using Eigen::MatrixXd;
using Eigen::VectorXd;

ExogenousLoop MakeExogenousLoop(const Plant& plant, const PhysicalGains& g,
                                DisturbanceCompensation wc) {
  const int n = plant.n();
  if (g.Kp.size() != n || g.Kd.size() != n || g.K1.size() != n || g.K2.size() != n ||
      g.K3.size() != n)
    throw std::invalid_argument("MakeExogenousLoop: gains and plant have different axis counts");
  const double c = wc == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd Ti = plant.T.cwiseInverse().asDiagonal();
  const MatrixXd TB0i = Ti * plant.B_model.inverse();
  const auto D = [](const VectorXd& v) { return MatrixXd(v.asDiagonal()); };
  ExogenousLoop L;
  L.n = n;
  L.A = MatrixXd::Zero(6 * n, 6 * n);
  L.G = MatrixXd::Zero(6 * n, 3 * n);
  // Blocks: 0 e1, 1 e2, 2 ε1, 3 ε2, 4 ẑ3, 5 u (docs/theory.md §12 as in value_bound.h).
  auto blk = [&](int r, int col) { return L.A.block(r * n, col * n, n, n); };
  blk(0, 1) = I;
  blk(1, 5) = -plant.B;
  blk(2, 0) = D(g.K1);
  blk(2, 2) = -D(g.K1);
  blk(2, 3) = I;
  blk(3, 0) = D(g.K2);
  blk(3, 2) = -D(g.K2) - D(g.Kp);
  blk(3, 3) = -D(g.Kd);
  blk(3, 4) = -(1.0 - c) * I;
  blk(4, 0) = -D(g.K3);
  blk(4, 2) = D(g.K3);
  blk(5, 2) = TB0i * D(g.Kp);
  blk(5, 3) = TB0i * D(g.Kd);
  blk(5, 4) = -c * TB0i;
  blk(5, 5) = -Ti;
  L.G.block(n, 0, n, n) = I;  // feedforward xd''
  L.G.block(5 * n, 0, n, n) = TB0i;
  L.G.block(n, n, n, n) = -I;             // plant d = h + q
  L.G.block(5 * n, 2 * n, n, n) = -TB0i;  // compensation h_u
  return L;
}

std::string_view ToString(EllipsoidBound::Status s) {
  // In declaration order: kVerified, kNotFound, kUnverified, kNotApplicable.
  return NameByIndex(s, {"verified", "not_found", "unverified", "not_applicable"});
}

namespace {

// Independent check of a candidate (Q, μ) at decay rate a: every vertex block and Q
// positive definite by Cholesky with the default margin, Σμ < a.
bool VerifyEllipsoid(const std::vector<MatrixXd>& A, const MatrixXd& G, double a, const MatrixXd& Q,
                     const VectorXd& mu) {
  const int N = static_cast<int>(G.rows()), m = static_cast<int>(G.cols());
  if (!(mu.minCoeff() > 0.0) || !(mu.sum() * (1.0 + 1e-12) < a)) return false;
  if (!CheckPositiveDefinite(Q).positive_definite) return false;
  for (const MatrixXd& Av : A) {
    MatrixXd F(N + m, N + m);
    F.topLeftCorner(N, N) = -(Av * Q + Q * Av.transpose() + a * Q);
    F.topRightCorner(N, m) = -G;
    F.bottomLeftCorner(m, N) = -G.transpose();
    F.bottomRightCorner(m, m) = mu.asDiagonal();
    if (!CheckPositiveDefinite(F).positive_definite) return false;
  }
  return true;
}

struct RowResult {
  MatrixXd candidate;  // the feasible Q of smallest objective (verified or not)
  double candidate_obj = std::numeric_limits<double>::infinity();
  bool verified = false;
  double bound2 = std::numeric_limits<double>::infinity();
  double a = 0.0;
  int steps = 0;
  bool any_feasible = false;
};

RowResult SolveRow(const std::vector<MatrixXd>& A, const MatrixXd& G, const VectorXd& c,
                   double a_max) {
  const int N = static_cast<int>(G.rows()), m = static_cast<int>(G.cols());
  MatrixXd Ac = MatrixXd::Zero(N, N);
  for (const MatrixXd& Av : A) Ac += Av / static_cast<double>(A.size());
  RowResult best;
  internal::BarrierSdpSolver solver;  // one workspace for the row's α search
  auto eval = [&](double a) -> double {
    // Start: the shifted Lyapunov solution of the mean vertex with the inputs' weight.
    const MatrixXd H = (Ac + 0.5 * a * MatrixXd::Identity(N, N)).transpose();
    MatrixXd W = (static_cast<double>(m + 1) / a) * G * G.transpose();
    W += 1e-9 * std::max(W.trace(), 1.0) / N * MatrixXd::Identity(N, N);
    MatrixXd Q0;
    try {
      Q0 = 2.0 * SolveContinuousLyapunov(H, 0.5 * (W + W.transpose())).P;
    } catch (const std::invalid_argument&) {
      return std::numeric_limits<double>::infinity();
    }
    const double cap = 1e8 * std::max(Q0.trace(), 1e-300);
    internal::EllipsoidLmi lmi(A, G, c, a, cap);
    const VectorXd mu0 = VectorXd::Constant(m, a / (m + 1.0));
    internal::SdpOptions so;
    so.relative_gap = 1e-4;
    const internal::SdpSummary s = solver.Solve(lmi.problem, lmi.ToY(Q0, mu0), so);
    best.steps += s.iterations;
    if (!s.feasible) return std::numeric_limits<double>::infinity();
    best.any_feasible = true;
    const MatrixXd Q = lmi.Q(s.y);
    const VectorXd mu = s.y.tail(m);
    if (s.objective < best.candidate_obj) {
      best.candidate_obj = s.objective;
      best.candidate = Q;
    }
    if (!VerifyEllipsoid(A, G, a, Q, mu)) return std::numeric_limits<double>::infinity();
    const double b2 = c.dot(Q * c);
    if (b2 < best.bound2) {
      best.bound2 = b2;
      best.a = a;
      best.verified = true;
    }
    return b2;
  };
  // Coarse log grid on (0, a_max), then golden-section refinement around the best point.
  constexpr int kGrid = 5;
  std::vector<double> grid, val;
  for (int k = 0; k < kGrid; ++k) {
    const double a = a_max * std::pow(10.0, -3.0 + 3.0 * (k + 0.5) / kGrid);
    grid.push_back(std::log(a));
    val.push_back(eval(a));
  }
  const int kb = static_cast<int>(std::min_element(val.begin(), val.end()) - val.begin());
  if (!std::isfinite(val[static_cast<std::size_t>(kb)])) return best;
  double lo = grid[static_cast<std::size_t>(std::max(kb - 1, 0))];
  double hi = kb + 1 < kGrid ? grid[static_cast<std::size_t>(kb + 1)] : std::log(0.999 * a_max);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = eval(std::exp(x1)), f2 = eval(std::exp(x2));
  for (int it = 0; it < 4; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - phi * (hi - lo);
      f1 = eval(std::exp(x1));
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + phi * (hi - lo);
      f2 = eval(std::exp(x2));
    }
  }
  return best;
}

}  // namespace

EllipsoidBound EllipsoidPeakBound(const std::vector<MatrixXd>& vertices, const MatrixXd& G_in,
                                  const VectorXd& wbar, const MatrixXd& C) {
  EllipsoidBound out;
  if (vertices.empty()) throw std::invalid_argument("EllipsoidPeakBound: no vertices");
  const int N = static_cast<int>(vertices.front().rows());
  if (G_in.rows() != N || wbar.size() != G_in.cols() || C.cols() != N)
    throw std::invalid_argument("EllipsoidPeakBound: inconsistent sizes");
  out.vertices = static_cast<int>(vertices.size());
  // Keep the channels that are present, scaled to unit bounds.
  std::vector<int> keep;
  for (int j = 0; j < wbar.size(); ++j)
    if (wbar[j] > 0.0 && G_in.col(j).norm() > 0.0) keep.push_back(j);
  MatrixXd G(N, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k)
    G.col(static_cast<Eigen::Index>(k)) = G_in.col(keep[k]) * wbar[keep[k]];
  out.alpha = VectorXd::Zero(C.rows());
  if (keep.empty()) {  // no input: the state decays to 0 (if the vertices share a V)
    out.status = EllipsoidBound::Status::kNotApplicable;
    out.note = "no exogenous input";
    return out;
  }
  // Balance the mean vertex (powers of two), then normalize time by its spectral radius.
  MatrixXd Ac = MatrixXd::Zero(N, N);
  for (const MatrixXd& Av : vertices) Ac += Av / static_cast<double>(vertices.size());
  VectorXd d;
  Balance(Ac, &d);
  const MatrixXd Dm = d.asDiagonal(), Di = d.cwiseInverse().asDiagonal();
  const Eigen::VectorXcd ev = Eigenvalues(Ac);
  double sigma = 1e-300;
  for (Eigen::Index k = 0; k < ev.size(); ++k) sigma = std::max(sigma, std::abs(ev[k]));
  std::vector<MatrixXd> A;
  double a_max = std::numeric_limits<double>::infinity();
  for (const MatrixXd& Av : vertices) {
    A.push_back(Di * Av * Dm / sigma);
    a_max = std::min(a_max, -2.0 * SpectralAbscissa(A.back()));
  }
  if (!(a_max > 0.0)) {
    out.status = EllipsoidBound::Status::kNotFound;
    out.note = "some slope vertex is not Hurwitz: no common quadratic V";
    return out;
  }
  const MatrixXd Gs = Di * G / sigma;
  out.peak_e1 = VectorXd::Zero(C.rows());
  bool all = true, any_feasible = false;
  for (Eigen::Index r = 0; r < C.rows(); ++r) {
    const VectorXd c = (C.row(r) * Dm).transpose();
    RowResult rr = SolveRow(A, Gs, c, a_max);
    out.newton_steps += rr.steps;
    if (!rr.verified && rr.candidate.size() && (rr.candidate.diagonal().array() > 0.0).all()) {
      // Rescale the coordinates so that the best candidate has unit diagonal (x = S x̃)
      // and solve again: the near-optimal Q is then well conditioned for the check.
      const VectorXd sd = rr.candidate.diagonal().cwiseSqrt();
      const MatrixXd S = sd.asDiagonal(), Si = sd.cwiseInverse().asDiagonal();
      std::vector<MatrixXd> As;
      for (const MatrixXd& Av : A) As.push_back(Si * Av * S);
      const RowResult r2 = SolveRow(As, Si * Gs, S * c, a_max);
      out.newton_steps += r2.steps;
      if (r2.verified) rr = r2;
    }
    any_feasible = any_feasible || rr.any_feasible;
    if (!rr.verified) {
      all = false;
      continue;
    }
    out.peak_e1[r] = std::sqrt(rr.bound2) * (1.0 + 1e-9);
    out.alpha[r] = rr.a * sigma;
  }
  if (all) {
    out.status = EllipsoidBound::Status::kVerified;
    out.note = "invariant ellipsoid at " + std::to_string(out.vertices) +
               " slope vertices, verified by Cholesky";
  } else {
    out.status =
        any_feasible ? EllipsoidBound::Status::kUnverified : EllipsoidBound::Status::kNotFound;
    out.note = any_feasible ? "the LMI solution failed the independent check: not reported"
                            : "no common quadratic V found at the slope vertices";
    out.peak_e1.resize(0);
  }
  return out;
}

ValueBoundedPeak ComputeValueBoundedPeak(const Plant& plant, const PhysicalGains& gains,
                                         DisturbanceCompensation wc, const ValueBoundInputs& in) {
  const int n = plant.n();
  auto sized = [n](const VectorXd& v, const char* what) {
    if (v.size() != n || !v.allFinite() || (v.array() < 0.0).any())
      throw std::invalid_argument(std::string("ComputeValueBoundedPeak: ") + what +
                                  " needs n non-negative finite entries");
  };
  sized(in.feedforward, "feedforward");
  sized(in.plant, "plant");
  sized(in.compensation, "compensation");
  const bool has_ff_rate = in.feedforward_rate.size() == n;
  const bool has_hu_rate = in.compensation_rate.size() == n;
  if (has_ff_rate) sized(in.feedforward_rate, "feedforward_rate");
  if (has_hu_rate) sized(in.compensation_rate, "compensation_rate");
  ValueBoundedPeak out;
  const ExogenousLoop L = MakeExogenousLoop(plant, gains, wc);
  // Step route of a channel with a rate bound: y = s_∞ w − ∫ (s(τ) − s_∞) w'(t − τ) dτ with
  // s(t) − s_∞ = C e^{At} A⁻¹ b, so |y| ≤ |C A⁻¹ b| w̄ + ‖C e^{At} A⁻¹ b‖₁ ẇ̄ (limsup).
  // The columns A⁻¹G are integrated with G.
  const Eigen::PartialPivLU<MatrixXd> lu(L.A);
  const MatrixXd AiG = lu.solve(L.G);
  MatrixXd Gall(L.G.rows(), 6 * n);
  Gall << L.G, AiG;
  out.l1 = ComputeImpulseL1(L.A, Gall, n);
  out.stable = out.l1.stable;
  if (!out.stable || !out.l1.converged) return out;
  const MatrixXd& g = out.l1.norms;
  out.value_e1.resize(n);
  out.reference_route.assign(static_cast<std::size_t>(n), "value");
  // Σ_j min(value_j, step_j) over the n columns of channel block `c`.
  auto channel = [&](int i, int c, const VectorXd& wbar, const VectorXd* rate, bool* used_step) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      const int col = c * n + j;
      double v = g(i, col) * wbar[j];
      if (rate && wbar[j] > 0.0) {
        const double step = std::abs(AiG(i, col)) * wbar[j] + g(i, 3 * n + col) * (*rate)[j];
        if (step < v) {
          v = step;
          if (used_step) *used_step = true;
        }
      }
      sum += v;
    }
    return sum;
  };
  for (int i = 0; i < n; ++i) {
    bool step_used = false;
    double ref =
        channel(i, 0, in.feedforward, has_ff_rate ? &in.feedforward_rate : nullptr, &step_used);
    if (step_used) out.reference_route[static_cast<std::size_t>(i)] = "step";
    if (in.reference_l1.rows() == n && has_ff_rate) {
      const double deriv = in.reference_l1.row(i).dot(in.feedforward_rate);
      if (deriv < ref) {
        ref = deriv;
        out.reference_route[static_cast<std::size_t>(i)] = "derivative";
      }
    }
    out.value_e1[i] =
        ref + channel(i, 1, in.plant, nullptr, nullptr) +
        channel(i, 2, in.compensation, has_hu_rate ? &in.compensation_rate : nullptr, nullptr);
  }
  if (in.slope.size() == n && in.slope.maxCoeff() > 0.0) {
    sized(in.split_feedforward, "split_feedforward");
    sized(in.split_plant, "split_plant");
    sized(in.split_compensation, "split_compensation");
    const VectorXd wbar =
        (VectorXd(3 * n) << in.split_feedforward, in.split_plant, in.split_compensation).finished();
    // Vertices δ_i ∈ {0, slope_i}: e2_i' ∋ −δ_i e2_i. Axes decouple when B and B0 are
    // diagonal: then one 6-state LMI per axis (2 vertices) instead of 2ⁿ joint vertices.
    const bool diagonal = plant.B.isDiagonal(0.0) && plant.B_model.isDiagonal(0.0);
    auto vertices_of = [&](const MatrixXd& A, const std::vector<int>& e2_rows,
                           const VectorXd& slopes) {
      std::vector<MatrixXd> V;
      const int k = static_cast<int>(e2_rows.size());
      for (int mask = 0; mask < (1 << k); ++mask) {
        MatrixXd Av = A;
        bool skip = false;
        for (int i = 0; i < k; ++i)
          if (mask & (1 << i)) {
            if (!(slopes[i] > 0.0)) skip = true;
            Av(e2_rows[static_cast<std::size_t>(i)], e2_rows[static_cast<std::size_t>(i)]) -=
                slopes[i];
          }
        if (!skip) V.push_back(std::move(Av));
      }
      return V;
    };
    if (diagonal && n > 1) {
      // Per axis; an axis without a verified ellipsoid gets +inf (JSON null) and the others
      // keep theirs. Status: verified when at least one axis is.
      out.split.peak_e1 = VectorXd::Constant(n, std::numeric_limits<double>::infinity());
      out.split.alpha = VectorXd::Zero(n);
      std::string failed;
      EllipsoidBound::Status failure = EllipsoidBound::Status::kNotFound;
      int verified = 0;
      for (int i = 0; i < n; ++i) {
        std::vector<int> idx;
        for (int b = 0; b < 6; ++b) idx.push_back(b * n + i);
        MatrixXd Ai(6, 6), Gi(6, 3);
        for (int r = 0; r < 6; ++r) {
          for (int s = 0; s < 6; ++s) Ai(r, s) = L.A(idx[r], idx[s]);
          for (int ch = 0; ch < 3; ++ch) Gi(r, ch) = L.G(idx[r], ch * n + i);
        }
        const Eigen::Vector3d wi(wbar[i], wbar[n + i], wbar[2 * n + i]);
        const EllipsoidBound bi =
            EllipsoidPeakBound(vertices_of(Ai, {1}, VectorXd::Constant(1, in.slope[i])), Gi, wi,
                               MatrixXd::Identity(1, 6));
        out.split.vertices += bi.vertices;
        out.split.newton_steps += bi.newton_steps;
        if (bi.status != EllipsoidBound::Status::kVerified) {
          failure = bi.status;
          failed += "; axis " + std::to_string(i) + ": " + bi.note;
          continue;
        }
        ++verified;
        out.split.peak_e1[i] = bi.peak_e1[0];
        out.split.alpha[i] = bi.alpha[0];
      }
      out.split.status = verified > 0 ? EllipsoidBound::Status::kVerified : failure;
      out.split.note = "invariant ellipsoid per axis (decoupled axes), " +
                       std::to_string(out.split.vertices) + " slope vertices, " +
                       std::to_string(verified) + " of " + std::to_string(n) +
                       " axes verified by Cholesky" + failed;
      if (verified == 0) out.split.peak_e1.resize(0);
    } else if (n == 1) {
      out.split =
          EllipsoidPeakBound(vertices_of(L.A, {1}, in.slope), L.G, wbar, MatrixXd::Identity(1, 6));
    } else {
      // 2ⁿ vertices of a 6n-state LMI: not attempted for coupled axes (its dense barrier
      // solve takes seconds at n = 2); the value route still applies.
      out.split.status = EllipsoidBound::Status::kNotApplicable;
      out.split.note =
          "the delta-split is solved for one axis or decoupled axes (diagonal B "
          "and B_model) only";
    }
  }
  return out;
}

}  // namespace adrcert
