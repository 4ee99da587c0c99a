#pragma once
/// @file enclosed_exp.h
/// The matrix exponential with a rigorous entrywise error bound (docs/theory.md §13), for the small blocks of the sampled loop (a lag axis 4×4,
/// an observer axis 5×5).
///
/// A plain scaling-and-squaring in double of a matrix whose entries span h … K3·h loses the
/// small entries' digits. Here X is balanced first (D⁻¹XD, D powers of two: exact), scaled by
/// 2⁻ˢ to ‖Y‖∞ ≤ 1/8, and exp(Y) summed by Taylor's series in 113-bit binary floating point
/// (Boost.Multiprecision cpp_bin_float_quad) with the remainder bounded,
/// ‖R_K‖∞ ≤ ‖Y‖^{K+1}/(K+1)! · 1/(1 − ‖Y‖/(K+2)), and the series' rounding by
/// γ_{K(n+3)}e^{‖Y‖}. The s squarings carry an entrywise radius,
/// R⁺ = |X|R + R|X| + R² + γ_n|X|², and the result is rounded to double with its rounding
/// added to the radius.

#include "adrcert/numerics/enclosure.h"

namespace adrcert {

/// The arithmetic of the series and the squarings: 113-bit (the default; the small entries
/// of the sampled loop's blocks to full double precision) or double (about 30× faster, each
/// entry's radius then a few hundred ulps of the balanced matrix's scale: for the Taylor
/// models' derivative and remainder coefficients, taylor_box.h).
enum class ExpPrecision { kQuad, kDouble };

/// exp(X̃) in a box that contains the exact exponential of every X̃ with |X̃ − X| ≤ X_rad
/// (entrywise; empty: X exactly as given). The input's radius enters the series stage
/// entrywise, as e^{|Y|+D} D e^{|Y|} (D = D⁻¹X_rad D·2⁻ˢ, from
/// e^{Y+Δ} − e^Y = ∫₀¹ e^{t(Y+Δ)}Δe^{(1−t)Y}dt), which the squarings then carry.
/// @throws std::invalid_argument if X is not square, not finite, or X_rad of another size.
/// @throws std::overflow_error when the result or its radius is not finite in double.
EnclosedMatrix EnclosedExp(const Eigen::Ref<const Eigen::MatrixXd>& X,
                           const Eigen::Ref<const Eigen::MatrixXd>& X_rad = Eigen::MatrixXd(),
                           ExpPrecision precision = ExpPrecision::kQuad);

/// An entrywise upper bound of e^W for W ≥ 0 entrywise (Taylor's series of the balanced W,
/// every term non-negative, with its rounding and remainder; +∞ entries when the balanced
/// ‖W‖∞ is too large for it).
/// @throws std::invalid_argument if W is not square or has negative or non-finite entries.
Eigen::MatrixXd ExpUpperBound(const Eigen::Ref<const Eigen::MatrixXd>& W);

/// exp(X) to double precision without the bound: the balanced scaling-and-squaring in double
/// (Eigen's Padé on D⁻¹XD), accurate in every entry to what the balancing allows; for the
/// fast scans whose verdicts are then proved with EnclosedExp.
Eigen::MatrixXd BalancedExp(const Eigen::Ref<const Eigen::MatrixXd>& X);

}  // namespace adrcert
