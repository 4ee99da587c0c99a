#pragma once
/// @file taylor_box.h
/// A matrix-valued function of one parameter over a cell, t ∈ [−1, 1], as a first-order
/// Taylor model with its remainder: F(t) = c0 + t·c1 + t²·c2(t), with c0 and c1 the value
/// and the derivative at t = 0 (each in a box) and c2(t) in the box c2 for every t of the
/// cell (docs/theory.md §13). Unlike one box over the cell, the model keeps the direction in which
/// F moves: a similarity V⁻¹F(t)V taken coefficient by coefficient keeps the cancellation
/// that makes the slow modes of a stiff loop move slowly, which a box over the cell loses.

#include "adrcert/numerics/enclosed_exp.h"
#include "adrcert/numerics/enclosure.h"

namespace adrcert {

struct TaylorBox {
  EnclosedMatrix c0;  ///< F(0).
  EnclosedMatrix c1;  ///< F′(0).
  EnclosedMatrix c2;  ///< holds c2(t) = (F(t) − c0 − t c1)/t² for every t of the cell.

  /// A constant function (c1 = c2 = 0).
  static TaylorBox Constant(const EnclosedMatrix& m);
  [[nodiscard]] Eigen::Index rows() const { return c0.rows(); }
  [[nodiscard]] Eigen::Index cols() const { return c0.cols(); }
  /// One box that holds F(t) for every t of the cell.
  [[nodiscard]] EnclosedMatrix Range() const;
};

/// The model of the product (the t³ and t⁴ terms folded into c2, as |t| ≤ 1).
TaylorBox Multiply(const TaylorBox& a, const TaylorBox& b);
/// The model of the sum.
TaylorBox Add(const TaylorBox& a, const TaylorBox& b);
/// Writes b into M at row r, column c (each coefficient).
void SetBlock(TaylorBox& M, Eigen::Index r, Eigen::Index c, const TaylorBox& b);
/// M(i, j) = b(r, c), each coefficient.
void SetEntry(TaylorBox& M, Eigen::Index i, Eigen::Index j, const TaylorBox& b, Eigen::Index r,
              Eigen::Index c);
void SetEntry(EnclosedMatrix& M, Eigen::Index i, Eigen::Index j, const EnclosedMatrix& b,
              Eigen::Index r, Eigen::Index c);

/// exp((x0 + t·r)·Z) over the cell, for every Z̃ with |Z̃ − Z| ≤ Z_rad: by the semigroup,
/// exp(x0 Z)·exp(t r Z), with exp(x0 Z) by EnclosedExp (at `precision`) and
/// exp(tA) = I + tA + t²(A²/2 + R(t)), A = rZ, |R(t)| ≤ Σ_{k≥3}|A|^k/k! ≤ |A|³/6·e^{|A|}
/// entrywise (ExpUpperBound).
/// @throws as EnclosedExp; std::overflow_error when the cell is too wide for the bound.
TaylorBox SemigroupExp(const Eigen::Ref<const Eigen::MatrixXd>& Z,
                       const Eigen::Ref<const Eigen::MatrixXd>& Z_rad, double x0, double r,
                       ExpPrecision precision = ExpPrecision::kQuad);

}  // namespace adrcert
