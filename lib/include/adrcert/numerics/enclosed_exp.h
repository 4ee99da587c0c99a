#pragma once
/// @file enclosed_exp.h
/// The matrix exponential with a rigorous entrywise error bound (MATH.md §13), for the small blocks of the sampled loop (a lag axis 4×4,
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

/// exp(X) in a box that contains the exact exponential of the given double matrix X.
/// @throws std::invalid_argument if X is not square or not finite.
EnclosedMatrix EnclosedExp(const Eigen::Ref<const Eigen::MatrixXd>& X);

/// exp(X) to double precision without the bound: the balanced scaling-and-squaring in double
/// (Eigen's Padé on D⁻¹XD), accurate in every entry to what the balancing allows; for the
/// fast scans whose verdicts are then proved with EnclosedExp.
Eigen::MatrixXd BalancedExp(const Eigen::Ref<const Eigen::MatrixXd>& X);

}  // namespace adrcert
