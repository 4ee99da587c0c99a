#include "adrcert/numerics/taylor_box.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "adrcert/numerics/enclosed_exp.h"
#include "adrcert/numerics/verified.h"
#include "common/check.h"

namespace adrcert {

using Eigen::Index;
using Eigen::MatrixXd;

namespace {
constexpr double kTiny = 16.0 * std::numeric_limits<double>::min();

// t·Y for every t ∈ [−1, 1] (and so t²·Y): the box centred at 0 that holds ±Y.
EnclosedMatrix Symmetric(const EnclosedMatrix& y) {
  EnclosedMatrix out;
  out.mid = MatrixXd::Zero(y.rows(), y.cols());
  out.rad = ((y.mid.cwiseAbs() + y.rad) * kRadiusInflation).array() + kTiny;
  return out;
}

EnclosedMatrix Zeros(Index r, Index c) { return EnclosedMatrix::Exact(MatrixXd::Zero(r, c)); }

}  // namespace

TaylorBox TaylorBox::Constant(const EnclosedMatrix& m) {
  return {m, Zeros(m.rows(), m.cols()), Zeros(m.rows(), m.cols())};
}

EnclosedMatrix TaylorBox::Range() const {
  EnclosedMatrix out;
  out.mid = c0.mid;
  out.rad = ((c0.rad + c1.mid.cwiseAbs() + c1.rad + c2.mid.cwiseAbs() + c2.rad) * kRadiusInflation)
                .array() +
            kTiny;
  return out;
}

TaylorBox Multiply(const TaylorBox& a, const TaylorBox& b) {
  // (a0 + t a1 + t² a2)(b0 + t b1 + t² b2) = a0b0 + t(a0b1 + a1b0)
  //   + t²(a1b1 + a0b2 + a2b0 + t(a1b2 + a2b1) + t² a2b2).
  TaylorBox out;
  out.c0 = Multiply(a.c0, b.c0);
  out.c1 = Add(Multiply(a.c0, b.c1), Multiply(a.c1, b.c0));
  // t³(a1b2 + a2b1) = t²·t(…) and t⁴a2b2 = t²·t²(…): each of t, t² in [−1, 1], taken apart
  // (the two may not cancel: they are different powers of t).
  const EnclosedMatrix higher = Add(Symmetric(Add(Multiply(a.c1, b.c2), Multiply(a.c2, b.c1))),
                                    Symmetric(Multiply(a.c2, b.c2)));
  out.c2 = Add(Add(Multiply(a.c1, b.c1), Multiply(a.c0, b.c2)), Add(Multiply(a.c2, b.c0), higher));
  return out;
}

TaylorBox Add(const TaylorBox& a, const TaylorBox& b) {
  return {Add(a.c0, b.c0), Add(a.c1, b.c1), Add(a.c2, b.c2)};
}

void SetBlock(TaylorBox& M, Index r, Index c, const TaylorBox& b) {
  SetBlock(M.c0, r, c, b.c0);
  SetBlock(M.c1, r, c, b.c1);
  SetBlock(M.c2, r, c, b.c2);
}

void SetEntry(EnclosedMatrix& M, Index i, Index j, const EnclosedMatrix& b, Index r, Index c) {
  M.mid(i, j) = b.mid(r, c);
  M.rad(i, j) = b.rad(r, c);
}

void SetEntry(TaylorBox& M, Index i, Index j, const TaylorBox& b, Index r, Index c) {
  SetEntry(M.c0, i, j, b.c0, r, c);
  SetEntry(M.c1, i, j, b.c1, r, c);
  SetEntry(M.c2, i, j, b.c2, r, c);
}

TaylorBox SemigroupExp(const Eigen::Ref<const MatrixXd>& Z, const Eigen::Ref<const MatrixXd>& Z_rad,
                       double x0, double r, ExpPrecision precision) {
  internal::CheckSquare(Z, "Z");
  const Index n = Z.rows();
  internal::CheckSizeOf(Z_rad, n, "Z_rad", "Z");
  if (!(std::isfinite(x0) && std::isfinite(r) && r >= 0.0))
    internal::Fail("SemigroupExp", "x0 = " + std::to_string(x0) + ", r = " + std::to_string(r),
                   "finite x0 and r >= 0");
  // x0·Z and r·Z, formed in double: one rounding an entry.
  const MatrixXd X0 = x0 * Z, A = r * Z;
  const MatrixXd X0_rad =
      (std::abs(x0) * Z_rad + RoundingGamma(1.0) * X0.cwiseAbs()) * kRadiusInflation;
  // No floor where Z is exactly zero (r·0 is exact): a floor there would give the balancing
  // of |A| below rows that are not there, and scalings far beyond the matrix's own.
  const MatrixXd A_rad = (r * Z_rad + RoundingGamma(1.0) * A.cwiseAbs()) * kRadiusInflation;
  const EnclosedMatrix Ae{
      A, ((A.array() != 0.0) || (Z_rad.array() != 0.0)).select(A_rad.array() + kTiny, 0.0)};
  const EnclosedMatrix E0 = EnclosedExp(X0, X0_rad, precision);
  // exp(tA) = I + tA + t²(A²/2 + R(t)), |R(t)| ≤ Σ_{k≥3}|A|^k/k! ≤ |A|³/6 · e^{|A|}.
  const MatrixXd Aa = (Ae.mid.cwiseAbs() + Ae.rad) * kRadiusInflation;
  const double g = 1.0 + RoundingGamma(2.0 * static_cast<double>(n) + 4.0);
  const MatrixXd tail = ((Aa * Aa * Aa) * (g / 6.0)) * ExpUpperBound(Aa) * g;
  EnclosedMatrix A2 = Multiply(Ae, Ae);
  A2.mid *= 0.5;  // exact
  A2.rad = (0.5 * A2.rad + tail) * kRadiusInflation;
  if (!A2.rad.allFinite())
    throw std::overflow_error("SemigroupExp: the cell is too wide for the series' bound");
  const TaylorBox P{EnclosedMatrix::Exact(MatrixXd::Identity(n, n)), Ae, A2};
  return Multiply(TaylorBox::Constant(E0), P);
}

}  // namespace adrcert
