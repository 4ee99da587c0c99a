#pragma once
/// @file unit_circle_guardian.h
/// A proof that no matrix of a box has an eigenvalue on the unit circle: the discrete
/// guardian map (docs/theory.md §13). A real matrix A has an eigenvalue on the unit circle iff
/// λ_p λ_q = 1 for two of its eigenvalues (p = q: λ = ±1; p ≠ q: λ and its conjugate), iff
/// the Stein operator X ↦ A X Aᵀ − X on symmetric matrices, whose eigenvalues are
/// λ_p λ_q − 1 (p ≤ q), is singular. So when that operator is proved regular over a box
/// that holds A(x) for every x of a connected set (a cell of ω or of the period), the number
/// of eigenvalues inside the unit disc is the same at every x of the set: one point proved
/// Schur proves the whole set.

#include <vector>

#include "adrcert/numerics/enclosure.h"

namespace adrcert {

/// Whether every matrix of the box is proved free of eigenvalues on the unit circle.
/// The operator's matrix M (n(n+1)/2 rows, in D-balanced coordinates, D powers of 2) is
/// enclosed entrywise, M_c ± R; with X ≈ M_c⁻¹ a positive vector v with
/// (|I − X M_c| + |X| R) v < v, all rounding bounded, proves each M of the box regular
/// (‖I − XM‖_v < 1). False means "not proved", not "an eigenvalue on the circle".
///
/// `blocks` (sizes summing to n; empty: one block) partitions A's midpoint into diagonal
/// blocks that it nearly is, as in eigenvector coordinates: X is then the inverse of M_c's
/// matching diagonal blocks (M of a block-diagonal A is block diagonal over the pairs of
/// blocks), O(n⁴) work instead of O(n⁶). Any partition gives a valid proof; a poor one fails.
/// @throws std::invalid_argument if the box is not square, its radius has another size, or
/// the blocks do not partition its rows.
bool ExcludesUnitCircle(const EnclosedMatrix& A, const std::vector<int>& blocks = {});

}  // namespace adrcert
