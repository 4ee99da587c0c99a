#pragma once
/// @file damped_newton.h
/// One damped Newton step with backtracking for maximizing a concave (barrier) function,
/// the inner loop of both the analytic centering and the phase-one path-following of the
/// certificate search (Boyd & Vandenberghe, Convex Optimization, 2004, §9.5 and §11.3).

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
};
/// With positive_pivots and K ≥ kBlockedCholeskyMinSize unknowns the Jacobi-scaled Cholesky
/// factorization (blocked: Eigen's LDLᵀ is rank-one updates, most of a 250-variable Newton
/// step) is tried first; it succeeds exactly where H is numerically positive definite, the
/// condition positive_pivots asks of the LDLᵀ.
inline constexpr Eigen::Index kBlockedCholeskyMinSize = 64;
NewtonDirection SolveNewtonSystem(const Eigen::VectorXd& g, const Eigen::MatrixXd& H,
                                  double scale = 1.0, bool positive_pivots = false,
                                  NewtonSystemWorkspace* workspace = nullptr);
/// The square-root solve's work (the column-scaled J and its QR), kept between calls of one
/// size so that they allocate once.
struct NewtonRootWorkspace {
  Eigen::MatrixXd scaled;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr;
};
/// The same from a square root J of H (H = JᵀJ), as DampedNewtonStepFromRoot.
NewtonDirection SolveNewtonSystemFromRoot(const Eigen::VectorXd& g, const Eigen::MatrixXd& J,
                                          double scale = 1.0,
                                          NewtonRootWorkspace* workspace = nullptr);
/// DampedNewtonStep's step along a solved direction: kSingularHessian when not solved,
/// kStationary at λ² ≤ 1e-14, else the damped length with Armijo backtracking.
NewtonStep DampedStepAlong(Eigen::VectorXd& x, double phi_x, const NewtonDirection& d,
                           const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi,
                           double scale = 1.0);

/// The same step with H = JᵀJ given by a square root J (rows × K): Δ and λ² from a
/// column-pivoted QR of J with unit columns, so that λ² = ‖R⁻ᵀPᵀDg‖² is never negative and
/// only J's condition (the square root of H's) enters. For the last steps of a barrier path,
/// where the Hessian's condition passes 1/ε and its LDLᵀ solve turns indefinite.
/// kSingularHessian where J has a zero column or numerical rank < K.
NewtonStep DampedNewtonStepFromRoot(
    Eigen::VectorXd& x, double phi_x, const Eigen::VectorXd& g, const Eigen::MatrixXd& J,
    const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi, double scale = 1.0);

}  // namespace adrcert
