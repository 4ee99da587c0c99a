#pragma once
/// @file robust_loop.h
/// The loop of docs/theory.md §11 in the coordinates ξ = [x1; x2; ẑ1; ẑ2; ẑ3; ũ] (original plant
/// and observer states, ũ = v − u), in which every uncertain parameter enters affinely:
/// the plant gain B = diag(s)·B_ref and the friction slope in the x2 row, the lag only as
/// −T⁻¹ũ in the ũ row, and the estimate-based compensation h_u(ẑ2) through its secant (in v)
/// and its slope (in v'). With xd = 0 and the exogenous terms removed,
///
///     x1' = x2,   x2' = diag(s)·B_ref·(v − ũ) − Δ_f x2,
///     ẑ1' = K1(x1 − ẑ1) + ẑ2,   ẑ2' = K2(x1 − ẑ1) + (1 − c)ẑ3 − Kp ẑ1 − Kd ẑ2,
///     ẑ3' = K3(x1 − ẑ1),   v = B0⁻¹(−Kp ẑ1 − (Kd − Δ_h)ẑ2 − c ẑ3),
///     ũ' = B0⁻¹(−Kp ẑ1' − (Kd − Δ_h')ẑ2' − c ẑ3') − T⁻¹ũ,
///
/// (c = 1 for w_c = ẑ3, 0 for w_c off; h_u cancels in ẑ2'). The friction enters
/// incrementally, h(x2) − h(xd') = −Δ_f(t)(x2 − xd') with Δ_f(t) ∈ [0, fc·ft] (the
/// paper's printed sign: [−fc·ft, 0]); the estimate compensation −h_u(ẑ2) has secant Δ_h and
/// slope Δ_h' in the same range (this representation is exact for the loop's own trajectory
/// to the origin — v' = B0⁻¹(… + φ'(ẑ2)ẑ2') — so with h_u "estimate" the certificates cover
/// stability of the unforced loop, not the incremental stability between two trajectories
/// that tracking needs; the plant friction and a reference-based h_u are covered both ways).
/// A reference-based h_u is exogenous (no parameter). The
/// matrix is multi-affine in (s, T⁻¹, Δ_f, Δ_h, Δ_h'), so its values over the box lie in the
/// convex hull of its vertex values.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "adrcert/model/compensation.h"
#include "adrcert/model/gains.h"
#include "adrcert/numerics/enclosure.h"

namespace adrcert {

/// The parameter box of the robust analyses.
struct RobustBox {
  Eigen::MatrixXd B_ref;       ///< B = diag(s)·B_ref.
  Eigen::MatrixXd B_model;     ///< B0 of observer and law.
  Eigen::VectorXd s_lo, s_hi;  ///< per axis (> 0).
  bool s_common = true;        ///< one s for all axes (B = s·B_ref); else independent s_i.
  Eigen::VectorXd T_lo, T_hi;  ///< per axis [s]; T_lo may be 0 (the lag may vanish).
  Eigen::VectorXd friction_lo, friction_hi;          ///< slope Δ_f range per axis (zeros: none).
  Eigen::VectorXd compensation_lo, compensation_hi;  ///< Δ_h, Δ_h' range (zeros: none).
  DisturbanceCompensation w_c = DisturbanceCompensation::kObserver;

  [[nodiscard]] int n() const { return static_cast<int>(B_ref.rows()); }
  /// Some T_lo is 0: the lag range is a ray in T⁻¹.
  [[nodiscard]] bool lag_reaches_zero() const;
  /// B_ref and B_model diagonal: the loop splits into independent axes.
  [[nodiscard]] bool decoupled() const;
  /// Every T_lo = 0 and no friction or compensation slope. The loop at (ω, T') is then
  /// ω·S⁻¹(Â − (ωT')⁻¹E)S (robust_certified_edge.cc): only ωT' matters, and the box of ωT'
  /// values, [0, ωT_hi], grows with ω. So a property of the whole box at ω (stable at every
  /// point, one common V) holds at every smaller ω: the robust exact and certified sets are
  /// intervals (0, ω_r), found by bisection instead of a scan.
  [[nodiscard]] bool nested_in_omega() const;
  /// The box of axis i alone (requires decoupled()).
  [[nodiscard]] RobustBox Axis(int i) const;
};

/// The box in modal coordinates, where that makes coupled axes independent (docs/theory.md
/// §11, "modal axes"): n > 1 axes whose B_ref is not diagonal, B_model = B_ref exactly, one s
/// for every axis, no friction or compensation slope, and the same gains on every axis. In
/// x̃ = B0⁻¹x, ẑ̃ = B0⁻¹ẑ (ũ unchanged) the loop matrix at every θ is then exactly the one of
/// the returned box (B_ref = B_model = I, the lags, s and w_c kept): A(θ) = S⁻¹Ã(θ)S with
/// S = blkdiag(B0⁻¹, B0⁻¹, B0⁻¹, B0⁻¹, B0⁻¹, I). The similarity is the same at every θ, so
/// the stability of every fixed point and the existence of a common V (ξᵀSᵀP̃Sξ) are the
/// same for both boxes. std::nullopt otherwise (a box already decoupled included).
std::optional<RobustBox> ModalBox(const RobustBox& box, const PhysicalGains& gains);
std::optional<RobustBox> ModalBox(const RobustBox& box, const ScaledGains& gains);

/// P̃ of the modal box (ModalBox) carried to the box's coordinates: SᵀP̃S, symmetrized. The
/// product is computed in double precision: a caller verifies the result on the box.
Eigen::MatrixXd FromModalCoordinates(const RobustBox& box, const Eigen::MatrixXd& P_modal);

/// @throws std::invalid_argument naming the field when sizes or ranges are inconsistent
///         (s_lo ≤ s_hi positive, 0 ≤ T_lo ≤ T_hi with T_hi > 0, lo ≤ hi, finite).
void ValidateRobustBox(const RobustBox& box);

/// One value of the parameters (per axis). tau = T⁻¹ ≥ 0.
struct RobustPoint {
  Eigen::VectorXd s, tau, friction, secant, slope;
};

/// The 6n×6n matrix of the loop above at θ (gains physical, sizes checked).
Eigen::MatrixXd RobustLoopMatrix(const RobustBox& box, const PhysicalGains& gains,
                                 const RobustPoint& theta);

/// The same matrix in a box that holds the exact one for θ (enclosure.h): B0⁻¹ by
/// EnclosedInverse and every product and sum with its rounding. Empty (0×0) when B_model
/// cannot be inverted in double precision.
EnclosedMatrix EnclosedRobustLoopMatrix(const RobustBox& box, const PhysicalGains& gains,
                                        const RobustPoint& theta);

/// The loop with the lag removed (u ≡ v, ũ ≡ 0): the leading 5n×5n block of
/// RobustLoopMatrix (T → 0 limit; τ does not enter it).
Eigen::MatrixXd RobustReducedLoopMatrix(const RobustBox& box, const PhysicalGains& gains,
                                        const RobustPoint& theta);

/// A point as "s = …, T = …, friction slope = …" for reports.
std::string Describe(const RobustPoint& theta, const RobustBox& box);

}  // namespace adrcert
