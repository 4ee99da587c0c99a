#include "adrcert/numerics/enclosed_exp.h"

#include <algorithm>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <limits>
#include <type_traits>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "adrcert/common/fields.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "common/check.h"

namespace adrcert {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

using Quad = boost::multiprecision::cpp_bin_float_quad;
constexpr double kTiny = 16.0 * std::numeric_limits<double>::min();

double InfNorm(const MatrixXd& a) { return a.cwiseAbs().rowwise().sum().maxCoeff(); }

// D⁻¹XD with D powers of two (exact): Balance (spectral.h), then every column whose row is
// zero off the diagonal — a held input's — scaled to ∞-norm about 1, which Balance leaves.
MatrixXd BalanceForExp(const Eigen::Ref<const MatrixXd>& X, VectorXd* d) {
  MatrixXd B = Balance(X, d);
  const Eigen::Index n = B.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double row = B.row(j).cwiseAbs().sum() - std::abs(B(j, j));
    const double col = B.col(j).cwiseAbs().sum() - std::abs(B(j, j));
    if (row != 0.0 || col == 0.0) continue;
    const double f = std::ldexp(1.0, -std::ilogb(col));
    B.col(j) *= f;
    B(j, j) /= f;  // the diagonal entry is unchanged by the similarity
    (*d)[j] *= f;
  }
  return B;
}

// Square matrices of S (Quad or double), row-major.
template <class S>
struct ScalarMatrix {
  int n = 0;
  std::vector<S> a;
  explicit ScalarMatrix(int size) : n(size), a(static_cast<std::size_t>(size) * size) {}
  S& operator()(int i, int j) { return a[static_cast<std::size_t>(i) * n + j]; }
  const S& operator()(int i, int j) const { return a[static_cast<std::size_t>(i) * n + j]; }
};

template <class S>
ScalarMatrix<S> Product(const ScalarMatrix<S>& x, const ScalarMatrix<S>& y) {
  ScalarMatrix<S> z(x.n);
  for (int i = 0; i < x.n; ++i)
    for (int k = 0; k < x.n; ++k) {
      if (x(i, k) == 0) continue;
      for (int j = 0; j < x.n; ++j) z(i, j) += x(i, k) * y(k, j);
    }
  return z;
}

// |x| in double, rounded so that it bounds the exact |x| (conversion error ≤ u|x|).
template <class S>
MatrixXd AbsUpper(const ScalarMatrix<S>& x) {
  MatrixXd m(x.n, x.n);
  for (int i = 0; i < x.n; ++i)
    for (int j = 0; j < x.n; ++j)
      m(i, j) = std::abs(static_cast<double>(x(i, j))) * (1.0 + RoundingGamma(1.0)) + kTiny;
  return m;
}

// An entrywise upper bound of e^W for W ≥ 0 (entrywise): Taylor's series in double, every
// term non-negative, its rounding bounded by γ_{K(n+2)} of the sum, the remainder
// ‖W‖^{K+1}/(K+1)!·1/(1 − ‖W‖/(K+2)) added to every entry (each entry of a non-negative
// matrix is at most its ∞-norm).
MatrixXd ExpUpperIn(const MatrixXd& W) {
  const Eigen::Index n = W.rows();
  const double w = InfNorm(W) * (1.0 + RoundingGamma(static_cast<double>(n)));
  MatrixXd sum = MatrixXd::Identity(n, n), term = sum;
  double t = 1.0;  // ‖W‖^k / k!
  int K = 0;
  for (int k = 1; k < 400; ++k) {
    term = (term * W / k).eval();
    sum += term;
    t *= w / k;
    K = k;
    if (k + 2 > 2.0 * w && t * w / (k + 1) < 1e-30) break;
  }
  if (!(K + 2 > 2.0 * w)) return MatrixXd::Constant(n, n, std::numeric_limits<double>::infinity());
  const double remainder = t * w / (K + 1) / (1.0 - w / (K + 2));
  return (sum * (1.0 + RoundingGamma(static_cast<double>(K) * (n + 2))))
             .array() + (remainder * kRadiusInflation + kTiny);
}

}  // namespace

MatrixXd ExpUpperBound(const Eigen::Ref<const MatrixXd>& W) {
  internal::CheckSquare(W, "W");
  if (!W.allFinite() || (W.array() < 0.0).any())
    internal::Fail("W", "a matrix with negative or non-finite entries", "entries >= 0");
  // e^W = D e^{D⁻¹WD} D⁻¹ (D powers of two): the series converges fastest balanced.
  VectorXd d;
  const MatrixXd Wb = BalanceForExp(W, &d);
  return d.asDiagonal() * ExpUpperIn(Wb) * d.cwiseInverse().asDiagonal();
}

MatrixXd BalancedExp(const Eigen::Ref<const MatrixXd>& X) {
  internal::CheckSquare(X, "X");
  VectorXd d;
  const MatrixXd E = BalanceForExp(X, &d).exp();
  return d.asDiagonal() * E * d.cwiseInverse().asDiagonal();
}

namespace {
// The unit roundoff of S and γ_k for it.
template <class S>
double UnitOf() {
  return std::ldexp(1.0, -std::numeric_limits<S>::digits);
}
template <class S>
double GammaOf(double k) {
  const double u = UnitOf<S>();
  return 2.0 * k * u / (1.0 - k * u);
}

template <class S>
EnclosedMatrix EnclosedExpIn(const Eigen::Ref<const MatrixXd>& X,
                             const Eigen::Ref<const MatrixXd>& X_rad) {
  internal::CheckSquare(X, "X");
  if (!X.allFinite()) internal::Fail("X", "a matrix with non-finite entries", "finite entries");
  if (X_rad.size() != 0) {
    internal::CheckSizeOf(X_rad, X.rows(), "X_rad", "X");
    if (!X_rad.allFinite() || (X_rad.array() < 0.0).any())
      internal::Fail("X_rad", "a radius with negative or non-finite entries", "entries >= 0");
  }
  const int n = static_cast<int>(X.rows());
  VectorXd d;
  const MatrixXd Xb = BalanceForExp(X, &d);
  // Y = Xb·2⁻ˢ with ‖Y‖∞ ≤ 1/8 (an exact scaling).
  const double norm = InfNorm(Xb) * (1.0 + RoundingGamma(static_cast<double>(n)));
  int s = 0;
  if (norm > 0.125) s = std::max(0, std::ilogb(norm / 0.125) + 1);
  const MatrixXd Yd = std::ldexp(1.0, -s) * Xb;
  const double ynorm = norm * std::ldexp(1.0, -s);
  ScalarMatrix<S> Y(n), T(n), Z(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) Y(i, j) = S(Yd(i, j));
  for (int i = 0; i < n; ++i) T(i, i) = Z(i, i) = 1;
  // Taylor's series to a remainder below the unit roundoff of S (2⁻¹²⁰ for Quad; relative to
  // e^{‖Y‖} ≥ 1).
  const double target = std::ldexp(UnitOf<S>(), -7);
  double term = 1.0;  // ‖Y‖^k / k!
  int K = 0;
  for (int k = 1; k < 200; ++k) {
    Z = Product(Z, Y);
    const S inv_k = S(1) / k;
    for (S& z : Z.a) z *= inv_k;
    for (std::size_t e = 0; e < T.a.size(); ++e) T.a[e] += Z.a[e];
    term *= ynorm / k;
    K = k;
    const double remainder = term * ynorm / (k + 1) / (1.0 - ynorm / (k + 2));
    if (remainder < target) break;
  }
  const double remainder =
      term * ynorm / (K + 1) / (1.0 - ynorm / (K + 2)) * kRadiusInflation;
  // The series' rounding: each term Z_k carries k products of n-term dot products and a
  // division, and the K additions: γ_{K(n+3)} Σ‖Y‖^k/k! ≤ γ_{K(n+3)} e^{‖Y‖}.
  const double series_rounding =
      GammaOf<S>(static_cast<double>(K) * (n + 3)) * std::exp(ynorm) * kRadiusInflation;
  // The input's box, entrywise: e^{Y+Δ} − e^Y = ∫₀¹ e^{t(Y+Δ)} Δ e^{(1−t)Y} dt, and
  // |e^{tW}| ≤ e^{|W|} for t ∈ [0, 1], so |e^{Y+Δ} − e^Y| ≤ e^{|Y|+D} D e^{|Y|} for every
  // |Δ| ≤ D = D⁻¹X_rad D·2⁻ˢ (exact scaling); each factor bounded by ExpUpper.
  MatrixXd R;
  if constexpr (!std::is_same_v<S, double>) {
    R = MatrixXd::Constant(n, n, remainder + series_rounding + kTiny);
  } else {
    // In double the normwise bounds above would swamp the small entries: entrywise instead,
    // the rounding γ_{K(n+3)} Σ|Y|^k/k! ≤ γ_{K(n+3)} e^{|Y|} and the remainder
    // Σ_{k>K}|Y|^k/k! ≤ |Y|^{K+1}/(K+1)!·e^{|Y|}, the power bounded from above.
    const MatrixXd Ya = Yd.cwiseAbs();
    MatrixXd P = MatrixXd::Identity(n, n);
    for (int k = 1; k <= K + 1; ++k) P = (P * Ya / k).eval();
    P *= 1.0 + RoundingGamma(static_cast<double>(K + 1) * (n + 2));
    R = (ExpUpperIn(Ya) * (GammaOf<S>(static_cast<double>(K) * (n + 3))) + P * ExpUpperIn(Ya)) *
        (1.0 + RoundingGamma(2.0 * n + 2.0));
    R.array() += kTiny;
  }
  if (X_rad.size() != 0) {
    const MatrixXd Db = (std::ldexp(1.0, -s) * (d.cwiseInverse().asDiagonal() * X_rad *
                                                d.asDiagonal())) *
                        (1.0 + RoundingGamma(static_cast<double>(n) + 2.0));
    const MatrixXd Ya = Yd.cwiseAbs();
    R += (ExpUpperIn(Ya + Db) * Db * ExpUpperIn(Ya)) * (1.0 + RoundingGamma(2.0 * n + 2.0));
  }
  // Squarings with an entrywise radius.
  for (int j = 0; j < s; ++j) {
    const MatrixXd A = AbsUpper(T);
    T = Product(T, T);
    R = ((A * R + R * A + R * R + GammaOf<S>(n + 2.0) * (A * A)) *
         (1.0 + RoundingGamma(4.0 * n + 4.0)))
            .eval();  // the sum of 4n non-negative terms: relative rounding ≤ γ_{4n}
    R.array() += kTiny;
  }
  EnclosedMatrix out;
  out.mid.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out.mid(i, j) = static_cast<double>(T(i, j));
  // The conversion to double: ≤ u|mid| (and gradual underflow's absolute part).
  R = (R + RoundingGamma(1.0) * out.mid.cwiseAbs()) * kRadiusInflation;
  R.array() += kTiny;
  // Undo the balancing: exp(X) = D exp(Xb) D⁻¹ (powers of two: exact).
  const VectorXd dinv = d.cwiseInverse();
  out.mid = d.asDiagonal() * out.mid * dinv.asDiagonal();
  out.rad = d.asDiagonal() * R * dinv.asDiagonal();
  if (!out.mid.allFinite() || !out.rad.allFinite())
    throw std::overflow_error("EnclosedExp: the exponential overflows double precision");
  return out;
}

}  // namespace

EnclosedMatrix EnclosedExp(const Eigen::Ref<const MatrixXd>& X,
                           const Eigen::Ref<const MatrixXd>& X_rad, ExpPrecision precision) {
  return precision == ExpPrecision::kQuad ? EnclosedExpIn<Quad>(X, X_rad)
                                          : EnclosedExpIn<double>(X, X_rad);
}

}  // namespace adrcert
