#pragma once
/// @file enclosure.h
/// A real matrix known to lie in an entrywise box: every matrix X with |X − mid| ≤ rad
/// (entrywise) is possible, and the exact one is among them. Matrices that are computed with
/// error — an exponential, a product, an inverse — carry their box into the proofs of
/// verified.h, so that a proof covers the matrix the loop really has (docs/theory.md §13).
///
/// The operations below return boxes that contain every exact result for operands in the
/// given boxes, the rounding of the double-precision midpoint computation included
/// (|fl(AB) − AB| ≤ γ_k |A||B|, Higham 2002, §3.5). Radii are computed in double and inflated
/// so that their own rounding cannot make them too small.

#include <Eigen/Core>

namespace adrcert {

struct EnclosedMatrix {
  Eigen::MatrixXd mid;  ///< the computed matrix.
  Eigen::MatrixXd rad;  ///< entrywise radius ≥ 0 (the same size as mid).

  /// An exactly known matrix (radius zero).
  static EnclosedMatrix Exact(const Eigen::Ref<const Eigen::MatrixXd>& m);
  [[nodiscard]] Eigen::Index rows() const { return mid.rows(); }
  [[nodiscard]] Eigen::Index cols() const { return mid.cols(); }
  /// The largest radius (0 for an exact matrix).
  [[nodiscard]] double max_radius() const;
};

/// Writes the box b into M at row r, column c (midpoint and radius).
void SetBlock(EnclosedMatrix& M, Eigen::Index r, Eigen::Index c, const EnclosedMatrix& b);

/// A box for the product of any two matrices of the boxes.
EnclosedMatrix Multiply(const EnclosedMatrix& a, const EnclosedMatrix& b);
/// A box for a + b.
EnclosedMatrix Add(const EnclosedMatrix& a, const EnclosedMatrix& b);
/// A box for the inverse of the exactly given square matrix A, from X ≈ A⁻¹ and a rigorous
/// bound on the residual I − AX: |A⁻¹ − X| ≤ |X||R| + δ with δ = ‖X‖∞ρ²/(1 − ρ),
/// ρ ≥ ‖I − AX‖∞ (the Neumann series of A⁻¹ = X(I − R)⁻¹). Empty (0×0) when ρ < 1 cannot be
/// shown (A singular or too ill-conditioned for double precision).
EnclosedMatrix EnclosedInverse(const Eigen::Ref<const Eigen::MatrixXd>& A);

/// The multiplier that makes a radius computed in double from a few operations an upper
/// bound of the exact one: (1 + 8u), u the unit roundoff.
inline constexpr double kRadiusInflation = 1.0 + 8.0 * 1.1102230246251565e-16;

}  // namespace adrcert
