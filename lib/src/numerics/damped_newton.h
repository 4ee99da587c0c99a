#pragma once
/// @file damped_newton.h (internal, not installed)
/// One damped Newton step with backtracking for maximizing a concave (barrier) function
/// (Boyd & Vandenberghe, Convex Optimization, 2004, §9.5 and §11.3), and the Newton systems'
/// solves: the inner loop of the SDP layer's barrier path (sdp/barrier.cc) and of the
/// certificate search's method of centers (certificate_search.cc).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>
#include <functional>
#include <limits>
#include <optional>
#include <string_view>

namespace adrcert {

struct NewtonStep {
  enum class Status {
    kMoved,  ///< x ← x + tΔ with φ(x + tΔ) ≥ φ(x) + ¼·t·gᵀΔ (Armijo), Δ = H⁻¹g.
    kStationary,       ///< |λ²| ≤ 1e-14, λ² = gᵀΔ/scale: no step taken.
    kSingularHessian,  ///< the LDLᵀ solve of HΔ = g failed, gave a non-finite Δ or a
                       ///< λ² < −1e-14 (impossible for H ⪰ 0: an indefinite solve):
                       ///< no step taken, decrement NaN. (Eigen's LDLᵀ solves a singular
                       ///< but finite H in the pseudo-inverse sense; H = 0 gives Δ = 0,
                       ///< kStationary.)
    kNoAscent,         ///< 60 halvings of t from t₀ found no Armijo point: no step taken.
  };
  Status status = Status::kStationary;
  double decrement = 0.0;  ///< λ² = gᵀH⁻¹g / scale (the Newton decrement, squared);
                           ///< NaN for kSingularHessian.
};
std::string_view ToString(NewtonStep::Status s);

/// For φ concave with gradient g and H = −∇²φ ≻ 0 at x, φ(x) = phi_x: the Newton
/// direction Δ = H⁻¹g, the damped length t₀ = 1/(1 + λ) when λ² > ¼ (else 1), then
/// backtracking t ← t/2 until the Armijo test holds. `phi` returns empty outside the
/// domain. `scale` divides the decrement (a barrier weight β: λ² of the problem φ/β).
/// Where the LDLᵀ solve of H fails it is repeated on the Jacobi-scaled D H D
/// (D = Diag(H)^-½), the same Δ in exact arithmetic (kSingularHessian only if that fails too);
/// so is a solve whose λ² comes out negative. With `positive_pivots` a factorization with a
/// negative pivot counts as failed too (H ⪰ 0 in exact arithmetic): a kMoved or kStationary
/// step's λ² then comes from a factorization consistent with H ⪰ 0, as a centering test
/// needs.
NewtonStep DampedNewtonStep(Eigen::VectorXd& x, double phi_x, const Eigen::VectorXd& g,
                            const Eigen::MatrixXd& H,
                            const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi,
                            double scale = 1.0, bool positive_pivots = false);

/// The solve of DampedNewtonStep alone: Δ = H⁻¹g and λ² = gᵀΔ/scale, with the same
/// Jacobi-scaled retry and checks; `solved` false (Δ empty, λ² NaN) where DampedNewtonStep
/// says kSingularHessian. For callers with a line search of their own; `workspace` (optional)
/// holds the factorization between calls, so that a loop of solves of one size allocates once.
struct NewtonDirection {
  bool solved = false;
  Eigen::VectorXd step;
  double decrement = std::numeric_limits<double>::quiet_NaN();
};
/// The factorizations of SolveNewtonSystem, kept between calls of one size.
struct NewtonSystemWorkspace {
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::MatrixXd scaled;
  /// Set by a caller with a route of its own for the systems the Cholesky factorization
  /// cannot solve: where the blocked Cholesky is tried (positive_pivots, K ≥
  /// kBlockedCholeskyMinSize) and fails, no LDLᵀ retry (K³/3 rank-one updates).
  bool cholesky_only = false;
};
/// With positive_pivots and K ≥ kBlockedCholeskyMinSize unknowns the Jacobi-scaled Cholesky
/// factorization (blocked: Eigen's LDLᵀ is rank-one updates, most of a 250-variable Newton
/// step) is tried first; it succeeds exactly where H is numerically positive definite, the
/// condition positive_pivots asks of the LDLᵀ. Where it fails, the unscaled LDLᵀ (whose
/// diagonal pivoting still finds positive pivots in most such steps of the n = 3, 4 SDPs) is
/// the one retry: the scaled LDLᵀ's after it rescued a few in a hundred, for a second
/// rank-one factorization in every failing step.
inline constexpr Eigen::Index kBlockedCholeskyMinSize = 64;
NewtonDirection SolveNewtonSystem(const Eigen::VectorXd& g, const Eigen::MatrixXd& H,
                                  double scale = 1.0, bool positive_pivots = false,
                                  NewtonSystemWorkspace* workspace = nullptr);
/// An approximate Newton direction for the steps where H's condition has passed 1/ε and
/// its factorizations fail: Δ = D (DHD + δI)⁻¹ D g with D = Diag(H)^-½ and
/// δ = kNewtonRegularization·K·ε relative to DHD's unit diagonal (a few hundred times the
/// round-off of forming DHD), by the Cholesky factorization. Its λ² = gᵀΔ/scale is a lower
/// bound on the decrement gᵀH⁻¹g/scale (H ⪯ H + δD⁻², exact arithmetic), not the decrement:
/// a λ² ≥ 1 proves the point far from the centre, where any descent direction serves a line
/// search, but a small one proves nothing (the damped directions are exactly the flat ones
/// that centering and gap need). `solved` false where D H D + δI is not numerically positive
/// definite or H has a non-positive diagonal entry.
inline constexpr double kNewtonRegularization = 128.0;
NewtonDirection SolveRegularizedNewtonSystem(const Eigen::VectorXd& g, const Eigen::MatrixXd& H,
                                             double scale = 1.0,
                                             NewtonSystemWorkspace* workspace = nullptr);
/// The square-root solve's work (the column-scaled J and its QR), kept between calls of one
/// size so that they allocate once. `factored` marks a QR of the last solve's J D that a
/// later solve may precondition with (SolveNewtonSystemFromRoot).
struct NewtonRootWorkspace {
  Eigen::MatrixXd scaled;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> pivoted;  ///< where qr's R is not clearly regular
  Eigen::VectorXd d;                                    ///< the column scaling of the factored J
  bool factored = false;
  Eigen::VectorXd r, z, p, x, Jp;  ///< the conjugate gradients' vectors
};
/// The same from a square root J of H (H = JᵀJ), as DampedNewtonStepFromRoot. With a
/// `workspace` that holds the factor R (J₀D₀ = QR) of an earlier solve (the previous Newton
/// step of the same path), H Δ = g is first solved by conjugate gradients preconditioned with
/// H₀ = D₀⁻¹RᵀRD₀⁻¹, with the products Hv = Jᵀ(Jv) (so vᵀHv = ‖Jv‖² ≥ 0 whatever the
/// condition): for a self-concordant barrier, a point within the Dikin ellipsoid of the last
/// one has (1 − λ)²H₀ ⪯ H ⪯ (1 − λ)⁻²H₀, and the iteration needs a few steps instead of a new
/// QR. Converged when the preconditioned residual is below η of g's (both in the H₀⁻¹ norm)
/// within kRootCgMaxIterations; else the QR of J D, which the workspace then keeps. With
/// K ≥ kBlockedCholeskyMinSize unknowns, where a QR costs dozens of CG iterations, the step
/// is an inexact Newton step (Dembo, Eisenstat and Steihaug, SIAM J. Numer. Anal. 19, 1982):
/// η = kRootCgForcing·min(1, λ₀) with λ₀² = gᵀH₀⁻¹g (the decrement with H₀), never below
/// kRootCgTolerance. With H⁻¹ ⪯ c·H₀⁻¹ the step's error is then at most √c·η·λ₀ in the H
/// norm, and the returned λ² (CG's gᵀx, which only grows towards gᵀH⁻¹g) is low by exactly
/// that error squared (Galerkin orthogonality): far from the centre a direction good to 1e-3,
/// near it an error O(λ²) that keeps Newton's quadratic convergence, and a relative error
/// ≤ c·1e-6 in the λ² the centering tests read. Smaller systems: η = kRootCgTolerance.
inline constexpr double kRootCgForcing = 1e-3;
inline constexpr double kRootCgTolerance = 1e-7;
inline constexpr int kRootCgMaxIterations = 40;
NewtonDirection SolveNewtonSystemFromRoot(const Eigen::VectorXd& g, const Eigen::MatrixXd& J,
                                          double scale = 1.0,
                                          NewtonRootWorkspace* workspace = nullptr);
/// DampedNewtonStep's step along a solved direction: kSingularHessian when not solved,
/// kStationary at λ² ≤ 1e-14, else the damped length 1/(1 + λ) (or, with full_step_first, the
/// full step) with Armijo backtracking.
NewtonStep DampedStepAlong(Eigen::VectorXd& x, double phi_x, const NewtonDirection& d,
                           const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi,
                           double scale = 1.0, bool full_step_first = false);

/// The same step with H = JᵀJ given by a square root J (rows × K): Δ and λ² from a
/// column-pivoted QR of J with unit columns, so that λ² = ‖R⁻ᵀPᵀDg‖² is never negative and
/// only J's condition (the square root of H's) enters. For the last steps of a barrier path,
/// where the Hessian's condition passes 1/ε and its LDLᵀ solve turns indefinite.
/// kSingularHessian where J has a zero column or numerical rank < K.
NewtonStep DampedNewtonStepFromRoot(
    Eigen::VectorXd& x, double phi_x, const Eigen::VectorXd& g, const Eigen::MatrixXd& J,
    const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi, double scale = 1.0);

}  // namespace adrcert
