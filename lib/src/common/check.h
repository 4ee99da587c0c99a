#pragma once
// Internal helpers for argument validation messages (not installed).

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "adrcert/common/fields.h"

namespace adrcert::internal {

/// A number as printed in messages: up to 10 significant digits.
inline std::string Num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

/// An estimate as printed in messages: two significant digits ("1.6e+08", "20").
inline std::string Approx(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2g", x);
  return buf;
}

/// "[lo, hi]" as printed in messages.
inline std::string PairText(double lo, double hi) {
  std::string s = "[";
  s += Num(lo);
  s += ", ";
  s += Num(hi);
  s += "]";
  return s;
}

/// Empty when lo ≤ value ≤ hi, else "<field> = <value>: expected an integer in [lo, hi]" (the
/// options' Validate messages).
inline std::string IntegerRangeError(const std::string& field, long long value, long long lo,
                                     long long hi) {
  if (value >= lo && value <= hi) return {};
  return field + " = " + std::to_string(value) + ": expected an integer in [" + std::to_string(lo) +
         ", " + std::to_string(hi) + "]";
}

/// The first non-empty message of `errors`; empty when they all are.
inline std::string FirstError(std::initializer_list<std::string> errors) {
  for (const std::string& e : errors)
    if (!e.empty()) return e;
  return {};
}

/// Throws std::invalid_argument("<field> = <value>: expected <expected>").
[[noreturn]] inline void Fail(const std::string& field, const std::string& value,
                              const std::string& expected) {
  throw std::invalid_argument(field + " = " + value + ": expected " + expected);
}

inline std::string Size(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

/// Throws "<field> = a RxC matrix: expected a non-empty square matrix" unless M is square.
template <class M>
void CheckSquare(const M& m, const std::string& field) {
  if (m.rows() != m.cols() || m.rows() == 0)
    Fail(field, "a " + Size(m.rows(), m.cols()) + " matrix", "a non-empty square matrix");
}

/// Throws "<field> = a RxC matrix: expected a NxN matrix (the size of <of>)".
template <class M>
void CheckSizeOf(const M& m, Eigen::Index n, const std::string& field, const std::string& of) {
  if (m.rows() != n || m.cols() != n)
    Fail(field, "a " + Size(m.rows(), m.cols()) + " matrix",
         "a " + Size(n, n) + " matrix (the size of " + of + ")");
}

inline void CheckVectorSize(const Eigen::VectorXd& v, int n, const std::string& field) {
  if (v.size() != n)
    Fail(field, "a vector of length " + std::to_string(v.size()),
         "length " + std::to_string(n) + " (one entry per axis)");
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      Fail(field + "[" + std::to_string(i) + "]", Num(v[i]), "a finite number");
}

inline void CheckMatrixSize(const Eigen::MatrixXd& M, int rows, int cols,
                            const std::string& field) {
  if (M.rows() != rows || M.cols() != cols)
    Fail(field, "a " + Size(M.rows(), M.cols()) + " matrix", "a " + Size(rows, cols) + " matrix");
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (!std::isfinite(M(i, j)))
        Fail(field + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", Num(M(i, j)),
             "a finite number");
}

/// Throws "<field> = <x>: expected <rule>" unless rule accepts x.
inline void CheckRange(double x, const std::string& field, NumberRule rule) {
  if (!rule.Accepts(x)) Fail(field, Num(x), rule.Expected());
}

/// CheckRange for every entry, named "<field>[i]".
inline void CheckVectorRange(const Eigen::VectorXd& v, const std::string& field, NumberRule rule) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    CheckRange(v[i], field + "[" + std::to_string(i) + "]", rule);
}

/// CheckRange for every entry, named "<field>[i][j]".
inline void CheckMatrixRange(const Eigen::MatrixXd& M, const std::string& field, NumberRule rule) {
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      CheckRange(M(i, j), field + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", rule);
}

inline void CheckPositive(double x, const std::string& field) {
  if (!(x > 0.0) || !std::isfinite(x)) Fail(field, Num(x), "a positive finite number");
}

/// Gains given for gains_n axes must match a plant of plant_n axes.
inline void CheckGainsMatchPlant(Eigen::Index gains_n, int plant_n) {
  if (gains_n != plant_n)
    Fail("gains", "gains for " + std::to_string(gains_n) + " axes",
         "one gain per axis of the plant (" + std::to_string(plant_n) + ")");
}

}  // namespace adrcert::internal
