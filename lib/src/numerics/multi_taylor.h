#pragma once
// Internal: a matrix-valued function of p parameters over a cell, t ∈ [−1, 1]^p, as a
// first-order Taylor model with a remainder (docs/theory.md §13): F(t) ∈ c0 + Σ_j t_j c1_j + R
// with c0 and each c1_j in a box and R a box symmetric about 0 (mid zero) that holds every
// higher-order term for every t of the cell. As taylor_box.h for one parameter: the
// coefficients c1_j keep the direction in which F moves, which one box over the cell loses.
// Not installed.

#include <vector>

#include "adrcert/numerics/enclosure.h"

namespace adrcert {

struct MultiTaylor {
  EnclosedMatrix c0;
  std::vector<EnclosedMatrix> c1;  ///< c1[j]: the coefficient of t_j (missing: zero).
  EnclosedMatrix R;                ///< mid 0: the remainder's range.

  static MultiTaylor Constant(const EnclosedMatrix& m);
  [[nodiscard]] Eigen::Index rows() const { return c0.rows(); }
  [[nodiscard]] Eigen::Index cols() const { return c0.cols(); }
  /// Σ_j |c1_j| (upper bound, entrywise).
  [[nodiscard]] Eigen::MatrixXd LinearRadius() const;
  /// One box that holds F(t) for every t of the cell.
  [[nodiscard]] EnclosedMatrix Range() const;
};

/// The model of the product (the products of two linear terms and every term with a
/// remainder folded into R, as |t_j| ≤ 1).
MultiTaylor Multiply(const MultiTaylor& a, const MultiTaylor& b);
MultiTaylor Add(const MultiTaylor& a, const MultiTaylor& b);
/// S·F·S2 coefficient by coefficient (a similarity when S2 = S⁻¹).
MultiTaylor Transform(const EnclosedMatrix& S, const MultiTaylor& F, const EnclosedMatrix& S2);
void SetBlock(MultiTaylor& M, Eigen::Index r, Eigen::Index c, const MultiTaylor& b);
void SetEntry(MultiTaylor& M, Eigen::Index i, Eigen::Index j, const MultiTaylor& b, Eigen::Index r,
              Eigen::Index c);

}  // namespace adrcert
