#pragma once
// Internal: a quick refutation of a common quadratic Lyapunov function for a set of Hurwitz
// matrices, before an SDP is asked (docs/theory.md §11). Not installed.
//
// If P ≻ 0 with AᵢᵀP + PAᵢ ≺ 0 and AⱼᵀP + PAⱼ ≺ 0, the same P certifies Aⱼ⁻¹
// (Aⱼ⁻ᵀP + PAⱼ⁻¹ = Aⱼ⁻ᵀ(PAⱼ + AⱼᵀP)Aⱼ⁻¹ ≺ 0), hence every Aᵢ + λAⱼ⁻¹ with λ ≥ 0, which is then
// nonsingular: det(AᵢAⱼ + λI) ≠ 0, so AᵢAⱼ has no eigenvalue in (−∞, 0] (the pencil
// condition; see R. Shorten, F. Wirth, O. Mason, K. Wulff and C. King, "Stability criteria for
// switched and hybrid systems", SIAM Review 49(4), 2007, on common quadratic Lyapunov
// functions). A negative real eigenvalue of one product AᵢAⱼ therefore rules out every
// common quadratic V (of any condition number and any structure) for the whole set. The
// test is a double-precision computation with the margins below, the same standing as the
// SDP's own refutation (its gap bound): evidence for not_found, never a certificate.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace adrcert::internal {

struct CommonLyapunovRefutation {
  int i = 0, j = 0;         ///< the pair whose product has the eigenvalue
  double eigenvalue = 0.0;  ///< the computed negative real eigenvalue of AᵢAⱼ
  /// det(AᵢAⱼ − xI) has opposite signs at x = lo and x = hi (lo < eigenvalue < hi < 0).
  double lo = 0.0, hi = 0.0;
};

/// The pairs tried: every pair when there are at most 8 matrices, else the pairs whose indices
/// differ in one bit (the edges of a box's vertex list, corner c = bit pattern), so the work
/// is that of (m log₂ m)/2 eigenvalue problems. A pair counts only when det(AᵢAⱼ − xI)
/// changes sign between two points a < b < 0 around a computed real eigenvalue (a real root
/// of the characteristic polynomial in (a, b) by the intermediate value theorem), each sign
/// from LU and trusted only where σ_min(AᵢAⱼ − xI) > 1e-12‖Aᵢ‖‖Aⱼ‖, so that no rounding of the
/// product or of the matrices could change it. Near the edge of the set where a common V
/// exists a complex pair meets the real axis, and two nearly equal real eigenvalues leave no
/// such margin: the test then stays silent (std::nullopt) and the caller's SDP decides.
std::optional<CommonLyapunovRefutation> RefuteCommonQuadraticLyapunov(
    const std::vector<Eigen::MatrixXd>& A);

}  // namespace adrcert::internal
