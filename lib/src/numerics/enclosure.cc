#include "adrcert/numerics/enclosure.h"

#include <Eigen/LU>
#include <algorithm>
#include <limits>

#include "adrcert/numerics/verified.h"
#include "common/check.h"

namespace adrcert {

using Eigen::MatrixXd;

namespace {
// An absolute floor added to every radius, far below any scale the loop has, so that a
// radius computed from products that underflow stays an upper bound.
constexpr double kTiny = 16.0 * std::numeric_limits<double>::min();
}  // namespace

EnclosedMatrix EnclosedMatrix::Exact(const Eigen::Ref<const MatrixXd>& m) {
  return {MatrixXd(m), MatrixXd::Zero(m.rows(), m.cols())};
}

double EnclosedMatrix::max_radius() const { return rad.size() ? rad.maxCoeff() : 0.0; }

EnclosedMatrix Multiply(const EnclosedMatrix& a, const EnclosedMatrix& b) {
  if (a.cols() != b.rows())
    internal::Fail("EnclosedMatrix", "operands of inconsistent sizes", "a.cols() == b.rows()");
  EnclosedMatrix c;
  c.mid = a.mid * b.mid;
  const MatrixXd A = a.mid.cwiseAbs(), B = b.mid.cwiseAbs();
  const double k = static_cast<double>(a.cols());
  // |(A + ΔA)(B + ΔB) − fl(AB)| ≤ γ_k|A||B| + |A|rB + rA|B| + rA rB.
  // The radius itself sums 3k non-negative terms in double: inflated by 1 + γ_{3k+4}.
  c.rad = (RoundingGamma(k + 2.0) * (A * B) + A * b.rad + a.rad * (B + b.rad)) *
          (1.0 + RoundingGamma(3.0 * k + 4.0));
  c.rad.array() += kTiny;
  return c;
}

void SetBlock(EnclosedMatrix& M, Eigen::Index r, Eigen::Index c, const EnclosedMatrix& b) {
  M.mid.block(r, c, b.rows(), b.cols()) = b.mid;
  M.rad.block(r, c, b.rows(), b.cols()) = b.rad;
}

EnclosedMatrix Add(const EnclosedMatrix& a, const EnclosedMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    internal::Fail("EnclosedMatrix", "operands of inconsistent sizes", "equal sizes");
  EnclosedMatrix c;
  c.mid = a.mid + b.mid;
  c.rad = (a.rad + b.rad + RoundingGamma(1.0) * c.mid.cwiseAbs()) * kRadiusInflation;
  c.rad.array() += kTiny;
  return c;
}

EnclosedMatrix EnclosedInverse(const Eigen::Ref<const MatrixXd>& A) {
  internal::CheckSquare(A, "A");
  const Eigen::Index n = A.rows();
  if (!A.allFinite()) return {};
  const MatrixXd X = A.partialPivLu().inverse();
  if (!X.allFinite()) return {};
  // R = I − AX with |R_exact − R| ≤ γ_{n+1}|A||X| + u|R|.
  MatrixXd R = MatrixXd::Identity(n, n) - A * X;
  const MatrixXd Rb =
      (R.cwiseAbs() * (1.0 + RoundingGamma(1.0)) +
       RoundingGamma(static_cast<double>(n) + 2.0) * (A.cwiseAbs() * X.cwiseAbs())) *
      (1.0 + RoundingGamma(static_cast<double>(n) + 4.0));
  const double rho =
      Rb.rowwise().sum().maxCoeff() * (1.0 + RoundingGamma(static_cast<double>(n) + 2.0));
  if (!(rho < 0.5)) return {};
  // A⁻¹ = X(I − R)⁻¹ = X + XR + XR²(I − R)⁻¹: |A⁻¹ − X| ≤ |X||R| + ‖X‖∞ρ²/(1 − ρ).
  const double xnorm = X.cwiseAbs().rowwise().sum().maxCoeff() *
                       (1.0 + RoundingGamma(static_cast<double>(n) + 2.0));
  const double delta = xnorm * rho * rho / (1.0 - rho) * kRadiusInflation;
  EnclosedMatrix out;
  out.mid = X;
  out.rad = (X.cwiseAbs() * Rb) * (1.0 + RoundingGamma(static_cast<double>(n) + 2.0));
  out.rad.array() += delta + kTiny;
  return out;
}

}  // namespace adrcert
