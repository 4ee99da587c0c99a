#include "numerics/damped_newton.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "adrcert/common/fields.h"

namespace adrcert {

std::string_view ToString(NewtonStep::Status s) {
  // In declaration order: kMoved, kStationary, kSingularHessian, kNoAscent.
  return NameByIndex(s, {"moved", "stationary", "singular_hessian", "no_ascent"});
}

namespace {

// Δ = D (DHD + shift·I)⁻¹ D g by the Cholesky factorization of the Jacobi-scaled H
// (D = Diag(H)^-½, hd = Diag(H) > 0) in w; not solved where it fails, Δ is not finite or
// λ² = gᵀΔ/scale < −floor.
NewtonDirection ScaledCholeskyDirection(const Eigen::VectorXd& g, const Eigen::MatrixXd& H,
                                        const Eigen::VectorXd& hd, double shift, double scale,
                                        double floor, NewtonSystemWorkspace& w) {
  NewtonDirection out;
  const Eigen::VectorXd d = hd.cwiseSqrt().cwiseInverse();
  w.scaled = d.asDiagonal() * H * d.asDiagonal();
  if (shift != 0.0) w.scaled.diagonal().array() += shift;
  w.llt.compute(w.scaled);
  if (w.llt.info() != Eigen::Success) return out;
  Eigen::VectorXd step = d.cwiseProduct(w.llt.solve(d.cwiseProduct(g)));
  const double decrement = g.dot(step) / scale;
  if (!step.allFinite() || !std::isfinite(decrement) || decrement < -floor) return out;
  out.solved = true;
  out.decrement = decrement;
  out.step = std::move(step);
  return out;
}

// SolveNewtonSystemFromRoot's conjugate gradients on H Δ = g, H = JᵀJ, preconditioned with
// the workspace's factor: M = D₀⁻¹RᵀRD₀⁻¹ (M⁻¹v = D₀R⁻¹R⁻ᵀD₀v). ρ = rᵀM⁻¹r; ρ at x = 0 is
// gᵀM⁻¹g, λ₀² (λ² with H₀ for H); converged at ρ ≤ η²ρ₀ (the header's forcing η). Not solved
// where they do not converge.
NewtonDirection PreconditionedRootSolve(const Eigen::VectorXd& g, const Eigen::MatrixXd& J,
                                        double scale, NewtonRootWorkspace& w) {
  NewtonDirection out;
  const Eigen::Index K = J.cols();
  const auto R = w.qr.matrixQR().topLeftCorner(K, K).triangularView<Eigen::Upper>();
  auto precondition = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out_v) {
    out_v = w.d.cwiseProduct(v);
    R.transpose().solveInPlace(out_v);
    R.solveInPlace(out_v);
    out_v = w.d.cwiseProduct(out_v);
  };
  w.x.setZero(K);
  w.r = g;
  precondition(w.r, w.z);
  w.p = w.z;
  double rho = w.r.dot(w.z);
  const double rho0 = rho;
  const double eta =
      K >= kBlockedCholeskyMinSize
          ? std::max(kRootCgTolerance, kRootCgForcing * std::min(1.0, std::sqrt(rho0)))
          : kRootCgTolerance;
  bool converged = !(rho0 > 0.0);  // g = 0: Δ = 0
  for (int it = 0; it < kRootCgMaxIterations && !converged && std::isfinite(rho); ++it) {
    w.Jp.noalias() = J * w.p;
    const double pHp = w.Jp.squaredNorm();
    if (!(pHp > 0.0) || !std::isfinite(pHp)) break;
    const double alpha = rho / pHp;
    w.x += alpha * w.p;
    w.r.noalias() -= alpha * (J.transpose() * w.Jp);
    precondition(w.r, w.z);
    const double rho_next = w.r.dot(w.z);
    converged = rho_next <= eta * eta * rho0;
    w.p = w.z + (rho_next / rho) * w.p;
    rho = rho_next;
  }
  if (!converged || !w.x.allFinite()) return out;
  const double decrement = g.dot(w.x) / scale;
  if (!std::isfinite(decrement) || decrement < 0.0) return out;
  out.solved = true;
  out.decrement = decrement;
  out.step = w.x;
  return out;
}

}  // namespace

NewtonDirection SolveNewtonSystem(const Eigen::VectorXd& g, const Eigen::MatrixXd& H, double scale,
                                  bool positive_pivots, NewtonSystemWorkspace* workspace) {
  NewtonDirection out;
  NewtonSystemWorkspace local;
  NewtonSystemWorkspace& w = workspace ? *workspace : local;
  bool scaled_tried = false;  // the Jacobi-scaled D H D factored (and failed) already
  if (positive_pivots && H.rows() >= kBlockedCholeskyMinSize && H.rows() == H.cols() &&
      g.size() == H.rows()) {
    const Eigen::VectorXd hd = H.diagonal();
    if ((hd.array() > 0.0).all() && hd.allFinite()) {
      scaled_tried = true;
      NewtonDirection chol = ScaledCholeskyDirection(g, H, hd, 0.0, scale, 1e-14, w);
      if (chol.solved) return chol;
    }
  }
  if (scaled_tried && w.cholesky_only) return out;
  // λ² = gᵀH⁻¹g ≥ 0 for H ⪰ 0: a clearly negative value is a solve that round-off made
  // indefinite (a cancelled pivot of an ill-conditioned barrier Hessian), not a direction.
  const auto usable = [&](const Eigen::LDLT<Eigen::MatrixXd>& f, const Eigen::VectorXd& d) {
    return f.info() == Eigen::Success && (!positive_pivots || f.isPositive()) && d.allFinite() &&
           !(g.dot(d) / scale < -1e-14);
  };
  Eigen::LDLT<Eigen::MatrixXd>& ldlt = w.ldlt;
  ldlt.compute(H);
  Eigen::VectorXd step = ldlt.solve(g);
  if (!usable(ldlt, step) && !scaled_tried) {
    // Jacobi-scaled: D H D (D = Diag(H)^-½) has a unit diagonal; barrier Hessians near the
    // end of a path have diagonals over many decades (1e14 … 1e22), and unscaled LDLᵀ can
    // meet a pivot that cancels to zero. The same step, Δ = D (DHD)⁻¹ D g.
    const Eigen::VectorXd hd = H.diagonal();
    if ((hd.array() > 0.0).all() && hd.allFinite()) {
      const Eigen::VectorXd d = hd.cwiseSqrt().cwiseInverse();
      ldlt.compute(d.asDiagonal() * H * d.asDiagonal());
      step = d.cwiseProduct(ldlt.solve(d.cwiseProduct(g)));
    }
  }
  if (!usable(ldlt, step)) return out;
  out.solved = true;
  out.decrement = g.dot(step) / scale;
  out.step = std::move(step);
  return out;
}

NewtonDirection SolveRegularizedNewtonSystem(const Eigen::VectorXd& g, const Eigen::MatrixXd& H,
                                             double scale, NewtonSystemWorkspace* workspace) {
  NewtonDirection out;
  const Eigen::Index K = H.rows();
  if (H.cols() != K || g.size() != K || K == 0 || !g.allFinite() || !H.allFinite()) return out;
  const Eigen::VectorXd hd = H.diagonal();
  if (!(hd.array() > 0.0).all()) return out;
  NewtonSystemWorkspace local;
  return ScaledCholeskyDirection(
      g, H, hd,
      kNewtonRegularization * static_cast<double>(K) * std::numeric_limits<double>::epsilon(),
      scale, 0.0, workspace ? *workspace : local);
}

NewtonDirection SolveNewtonSystemFromRoot(const Eigen::VectorXd& g, const Eigen::MatrixXd& J,
                                          double scale, NewtonRootWorkspace* workspace) {
  NewtonDirection out;
  const Eigen::Index K = J.cols();
  if (g.size() != K || !g.allFinite() || !J.allFinite()) return out;
  // Unit columns (the Jacobi scaling of H = JᵀJ), then J D P = Q R: H = D⁻¹P RᵀR PᵀD⁻¹, so
  // Δ = D P R⁻¹R⁻ᵀ PᵀD g and λ² = ‖R⁻ᵀPᵀD g‖² — a sum of squares, never negative, with the
  // condition of J (the square root of H's) entering the solve.
  Eigen::VectorXd d(K);
  for (Eigen::Index k = 0; k < K; ++k) {
    const double c = J.col(k).norm();
    if (!(c > 0.0)) return out;
    d[k] = 1.0 / c;
  }
  NewtonRootWorkspace local;
  NewtonRootWorkspace& w = workspace != nullptr ? *workspace : local;
  if (w.factored && w.d.size() == K && w.qr.matrixQR().cols() == K) {
    NewtonDirection cg = PreconditionedRootSolve(g, J, scale, w);
    if (cg.solved) return cg;
  }
  w.factored = false;
  w.scaled = J * d.asDiagonal();
  const Eigen::MatrixXd& Jd = w.scaled;
  // The blocked (unpivoted) QR first: Householder QR is backward stable with or without
  // pivoting, so with unit columns and a clearly regular R its solve is as accurate as the
  // pivoted one's, and it costs a fraction (the column-pivoted QR is rank-one updates; this
  // was a third of an n = 6 SDP's time). Clearly regular: every |R_kk| above 10³ times the
  // pivoted QR's own rank threshold, K·ε of the largest. Else the pivoted QR decides the
  // rank.
  {
    const Eigen::HouseholderQR<Eigen::MatrixXd>& qr = w.qr.compute(Jd);
    const auto R = qr.matrixQR().topLeftCorner(K, K).triangularView<Eigen::Upper>();
    const Eigen::VectorXd r = qr.matrixQR().diagonal().head(K).cwiseAbs();
    const double regular =
        1e3 * static_cast<double>(K) * std::numeric_limits<double>::epsilon() * r.maxCoeff();
    if (r.minCoeff() > regular) {
      Eigen::VectorXd v = d.cwiseProduct(g);
      R.transpose().solveInPlace(v);
      const double decrement = v.squaredNorm() / scale;
      R.solveInPlace(v);
      Eigen::VectorXd step = d.cwiseProduct(v);
      if (step.allFinite() && std::isfinite(decrement)) {
        w.factored = true;  // R is a preconditioner for the next solve
        w.d = d;
        out.solved = true;
        out.decrement = decrement;
        out.step = std::move(step);
        return out;
      }
    }
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr = w.pivoted.compute(Jd);
  if (qr.rank() < K) return out;
  const auto R = qr.matrixR().topLeftCorner(K, K).triangularView<Eigen::Upper>();
  Eigen::VectorXd v = qr.colsPermutation().transpose() * d.cwiseProduct(g);
  R.transpose().solveInPlace(v);
  const double decrement = v.squaredNorm() / scale;
  R.solveInPlace(v);
  Eigen::VectorXd step = d.cwiseProduct(qr.colsPermutation() * v);
  if (!step.allFinite() || !std::isfinite(decrement)) return out;
  out.solved = true;
  out.decrement = decrement;
  out.step = std::move(step);
  return out;
}

NewtonStep DampedStepAlong(Eigen::VectorXd& x, double phi_x, const NewtonDirection& d,
                           const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi,
                           double scale, bool full_step_first) {
  NewtonStep out;
  out.decrement = d.decrement;
  if (!d.solved) {
    out.status = NewtonStep::Status::kSingularHessian;
    out.decrement = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  if (!(out.decrement > 1e-14)) {
    out.status = NewtonStep::Status::kStationary;
    return out;
  }
  double t =
      out.decrement > 0.25 && !full_step_first ? 1.0 / (1.0 + std::sqrt(out.decrement)) : 1.0;
  for (int ls = 0; ls < 60; ++ls, t *= 0.5) {
    Eigen::VectorXd x1 = x + t * d.step;
    const auto phi1 = phi(x1);
    if (phi1 && *phi1 >= phi_x + 0.25 * t * scale * out.decrement) {
      x = std::move(x1);
      out.status = NewtonStep::Status::kMoved;
      return out;
    }
  }
  out.status = NewtonStep::Status::kNoAscent;
  return out;
}

NewtonStep DampedNewtonStep(Eigen::VectorXd& x, double phi_x, const Eigen::VectorXd& g,
                            const Eigen::MatrixXd& H,
                            const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi,
                            double scale, bool positive_pivots) {
  return DampedStepAlong(x, phi_x, SolveNewtonSystem(g, H, scale, positive_pivots), phi, scale);
}

NewtonStep DampedNewtonStepFromRoot(
    Eigen::VectorXd& x, double phi_x, const Eigen::VectorXd& g, const Eigen::MatrixXd& J,
    const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi, double scale) {
  return DampedStepAlong(x, phi_x, SolveNewtonSystemFromRoot(g, J, scale), phi, scale);
}

}  // namespace adrcert
