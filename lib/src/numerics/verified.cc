#include "adrcert/numerics/verified.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "adrcert/common/fields.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/spectral.h"
#include "common/check.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kUnit = kUnitRoundoff;
constexpr double Gamma(double k) { return RoundingGamma(k); }

// Σ a_k b_k by Ogita, Rump & Oishi's Dot2 ("Accurate sum and dot product", SIAM J. Sci.
// Comput. 26, 2005, Alg. 5.3): error-free products (FMA) and sums, so the result is as if
// computed in twice the working precision: |res − Σ| ≤ u|res| + γ_n² Σ|a_k b_k| (Prop. 5.5).
double Dot2(const double* a, const double* b, int n, int stride_a, int stride_b) {
  double p = 0.0, s = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = a[k * stride_a], y = b[k * stride_b];
    const double h = x * y;
    const double r = std::fma(x, y, -h);  // x·y = h + r exactly
    const double q = p + h;               // TwoSum(p, h) = (q, z)
    const double z = (p - (q - (q - p))) + (h - (q - p));
    p = q;
    s += z + r;
  }
  return p + s;
}

// R = −(MᵀP + PM) entry by entry with Dot2 over the 2N terms of P(i,:)M(:,j) + P(j,:)M(:,i),
// and F, an entrywise bound on |R_exact − R|: u|R| + γ_{2N}²(|P||M| + (|P||M|)ᵀ).
void DecreaseMatrix(const MatrixXd& P, const MatrixXd& M, MatrixXd& R, MatrixXd& F) {
  const int N = static_cast<int>(P.rows());
  R.resize(N, N);
  std::vector<double> a(2 * N), b(2 * N);
  for (int i = 0; i < N; ++i)
    for (int j = i; j < N; ++j) {
      for (int k = 0; k < N; ++k) {
        a[k] = P(i, k);
        b[k] = M(k, j);
        a[N + k] = P(j, k);
        b[N + k] = M(k, i);
      }
      R(i, j) = R(j, i) = -Dot2(a.data(), b.data(), 2 * N, 1, 1);
    }
  const MatrixXd G = P.cwiseAbs() * M.cwiseAbs();
  const double g2 = Gamma(2.0 * N + 2.0);
  F = (g2 * g2 * (1.0 + Gamma(N + 2.0))) * (G + G.transpose()) + Gamma(1.0) * R.cwiseAbs();
}

// The power of two nearest to 1/√a (a > 0): D A D has diagonal in [1/2, 2), exactly.
double PowerOfTwoScale(double a) { return std::ldexp(1.0, -std::ilogb(a) / 2); }
}  // namespace

std::string_view ToString(HurwitzVerdict::Decision d) {
  // In declaration order: kStable, kUnstable, kUndecided.
  return NameByIndex(d, {"stable", "unstable", "undecided"});
}

bool VerifiedPositiveDefinite(const Eigen::Ref<const MatrixXd>& A,
                              const Eigen::Ref<const MatrixXd>& F) {
  const Eigen::Index N = A.rows();
  internal::CheckSquare(A, "A");
  if (F.size() != 0) internal::CheckSizeOf(F, N, "F", "A");
  if (!A.allFinite() || (F.size() != 0 && !F.allFinite())) return false;
  if (A != A.transpose())
    internal::Fail("A", "a matrix that is not exactly symmetric", "a symmetric matrix");
  VectorXd d(N);
  for (Eigen::Index i = 0; i < N; ++i) {
    if (!(A(i, i) > 0.0)) return false;
    d[i] = PowerOfTwoScale(A(i, i));
  }
  MatrixXd S = d.asDiagonal() * A * d.asDiagonal();  // exact: powers of two
  // The uncertainty after scaling, as a 2-norm bound: ‖D F D‖₂ ≤ ‖D F D‖_F.
  double e = 0.0;
  if (F.size() != 0) {
    e = (d.asDiagonal() * F * d.asDiagonal()).norm();
    e *= 1.0 + Gamma(static_cast<double>(N * N + 2));
  }
  // The factorization runs in extended precision (x86-64 long double, u = 2⁻⁶⁴; the
  // conversion of S is exact), so the shift, and with it the smallest eigenvalue that can
  // be proved positive, is 2¹¹ times smaller than in double.
  using Ld = long double;
  using MatrixLd = Eigen::Matrix<Ld, Eigen::Dynamic, Eigen::Dynamic>;
  constexpr Ld kUnitLd = std::numeric_limits<Ld>::epsilon() / 2;
  const Ld n = static_cast<Ld>(N);
  const auto gamma_ld = [&](Ld k) { return 2 * k * kUnitLd / (1 - k * kUnitLd); };
  // Shift: a multiple of the backward error bound γ_{N+1}‖L‖_F² ≈ γ_{N+1} tr(S), plus e and
  // an absolute term for gradual underflow.
  const Ld trace = static_cast<Ld>(S.trace());
  const Ld tiny = n * n * static_cast<Ld>(std::numeric_limits<double>::min());
  const Ld c = 2 * gamma_ld(n + 1) * trace +
               2 * kUnitLd * static_cast<Ld>(S.diagonal().maxCoeff()) +
               static_cast<Ld>(e) * (1 + 4 * kUnitLd) + tiny;
  MatrixLd T = S.cast<Ld>();
  T.diagonal().array() -= c;
  Eigen::LLT<MatrixLd> llt(T);
  if (llt.info() != Eigen::Success) return false;
  const MatrixLd L = llt.matrixL();
  for (Eigen::Index i = 0; i < N; ++i)
    if (!(L(i, i) > 0) || !std::isfinite(static_cast<double>(L(i, i)))) return false;
  // S = LLᵀ − ΔA + cI − δ (δ: rounding of s_ii − c), so S − E ≻ 0 whenever
  // c > γ_{N+1}‖L‖_F² + max|δ_ii| + e. Check it with the ‖L‖_F² actually obtained.
  const Ld lf2 = L.squaredNorm() * (1 + gamma_ld(n * n + 1));
  Ld delta = 0;
  for (Eigen::Index i = 0; i < N; ++i)
    delta = std::max(delta, kUnitLd * std::abs(static_cast<Ld>(S(i, i)) - c));
  return c > gamma_ld(n + 1) * lf2 + delta + static_cast<Ld>(e) + tiny;
}

std::optional<double> VerifiedPositiveLambdaMin(const Eigen::Ref<const MatrixXd>& A,
                                                const Eigen::Ref<const MatrixXd>& F) {
  const Eigen::Index N = A.rows();
  if (A.cols() != N || N == 0 || !A.allFinite()) return std::nullopt;
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(A, Eigen::EigenvaluesOnly);
  const double lam = es.eigenvalues()(0);
  const double scale = A.cwiseAbs().maxCoeff();
  const double unc = F.size() ? F.norm() : 0.0;
  // Eigen's symmetric QR is backward stable: |λ̂ − λ| ≲ N u ‖A‖; start below that.
  for (double factor : {1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0, 1000.0}) {
    const double c = lam - factor * (unc + 4.0 * N * kUnit * scale);
    if (!(c > 0.0)) return std::nullopt;
    MatrixXd B = A;
    B.diagonal().array() -= c;
    MatrixXd G = F.size() ? MatrixXd(F) : MatrixXd::Zero(N, N);
    for (Eigen::Index i = 0; i < N; ++i) G(i, i) += Gamma(1.0) * std::abs(B(i, i));
    if (VerifiedPositiveDefinite(B, G)) return c;
  }
  return std::nullopt;
}

std::optional<double> VerifiedGeneralizedLambdaMin(const Eigen::Ref<const MatrixXd>& Q,
                                                   const Eigen::Ref<const MatrixXd>& P) {
  internal::CheckSquare(Q, "Q");
  internal::CheckSizeOf(P, Q.rows(), "P", "Q");
  const MatrixXd Qs = 0.5 * (Q + Q.transpose()), Ps = 0.5 * (P + P.transpose());
  if (!Qs.allFinite() || !Ps.allFinite() || !VerifiedPositiveDefinite(Ps)) return std::nullopt;
  const std::optional<double> mu = GeneralizedLambdaMin(Qs, Ps);
  if (!mu || !(*mu > 0.0)) return std::nullopt;
  for (double back : {1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2, 0.1, 0.5}) {
    const double c = *mu * (1.0 - back);
    // B = Q − cP with |B_exact − B| ≤ u(|Q| + 2|c||P|) (one product, one subtraction).
    MatrixXd B = Qs - c * Ps;
    B = (0.5 * (B + B.transpose())).eval();
    const MatrixXd F = Gamma(2.0) * (Qs.cwiseAbs() + c * Ps.cwiseAbs()) * kRadiusInflation;
    if (VerifiedPositiveDefinite(B, F)) return c;
  }
  return std::nullopt;
}

double VerifiedLambdaMaxUpperBound(const Eigen::Ref<const MatrixXd>& A) {
  const Eigen::Index N = A.rows();
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(A, Eigen::EigenvaluesOnly);
  const double scale = A.cwiseAbs().maxCoeff();
  double c = es.eigenvalues()(N - 1) + 4.0 * N * kUnit * scale;
  for (int k = 0; k < 60; ++k, c += std::max(std::abs(c), scale) * 1e-12 * std::ldexp(1.0, k)) {
    MatrixXd B = -A;
    B.diagonal().array() += c;
    MatrixXd G = MatrixXd::Zero(N, N);
    for (Eigen::Index i = 0; i < N; ++i) G(i, i) = Gamma(1.0) * std::abs(B(i, i));
    if (VerifiedPositiveDefinite(B, G)) return c;
  }
  return std::numeric_limits<double>::infinity();
}

namespace {
// R = P − AᵀPA (symmetrized) and F, an entrywise bound on |R_exact − R|: two products of
// N-term dot products, γ_N(2 + γ_N)|A|ᵀ|P||A|, and the final subtraction, u|R|.
void SteinDecreaseMatrix(const MatrixXd& P, const MatrixXd& A, MatrixXd& R, MatrixXd& F) {
  const double g = Gamma(static_cast<double>(A.rows()) + 2.0);
  R = P - A.transpose() * (P * A);
  R = (0.5 * (R + R.transpose())).eval();  // eval: R aliases its transpose
  const MatrixXd G = A.cwiseAbs().transpose() * (P.cwiseAbs() * A.cwiseAbs());
  F = (g * (2.0 + g)) * 0.5 * (G + G.transpose()) + Gamma(1.0) * R.cwiseAbs();
}

// SteinDecreaseMatrix with the box's perturbation: F also bounds |ΔᵀPA + AᵀPΔ + ΔᵀPΔ| over
// every |Δ| ≤ rad, the change of P − AᵀPA when A moves within its box.
void BoxSteinDecreaseMatrix(const MatrixXd& P, const MatrixXd& A, const MatrixXd& rad, MatrixXd& R,
                            MatrixXd& F) {
  SteinDecreaseMatrix(P, A, R, F);
  if (!rad.any()) return;
  const MatrixXd aP = P.cwiseAbs();
  const MatrixXd G = rad.transpose() * (aP * A.cwiseAbs());
  const double k = static_cast<double>(A.rows());
  // Sums of 2k² non-negative terms in double: inflated by 1 + γ_{2k²+4}.
  F += ((G + G.transpose()) + rad.transpose() * (aP * rad)) * (1.0 + Gamma(2.0 * k * k + 4.0));
}

void CheckEnclosure(const EnclosedMatrix& A) {
  internal::CheckSquare(A.mid, "A");
  internal::CheckSizeOf(A.rad, A.mid.rows(), "A.rad", "A");
  if (!A.mid.allFinite() || !A.rad.allFinite() || (A.rad.array() < 0.0).any())
    internal::Fail("A", "a box with non-finite entries or a negative radius",
                   "finite entries and radii >= 0");
}

// The box D⁻¹ A D of the balanced coordinates (D = diag(d) from Balance, powers of two: the
// midpoint's and the radius' scaling are exact), after CheckEnclosure.
EnclosedMatrix BalancedEnclosure(const EnclosedMatrix& A) {
  CheckEnclosure(A);
  VectorXd d;
  EnclosedMatrix B;
  B.mid = Balance(A.mid, &d);
  B.rad = d.cwiseInverse().asDiagonal() * A.rad * d.asDiagonal();
  return B;
}

// The inertia argument behind VerifyHurwitz and VerifySchur. `solve(Q)` solves the
// (continuous or discrete) Lyapunov equation with right side Q; `decrease(P, R, F)` forms
// its decrease matrix R (= I for the exact solution) with the rounding bound F. With R ≻ 0
// proved, P ≻ 0 proves stability and xᵀPx < 0 instability (Ostrowski & Schneider 1962 for
// MᵀP + PM; for P − AᵀPA the discrete inertia theorem, Wimmer 1974).
template <class Solve, class Decrease>
HurwitzVerdict VerifyByInertia(Eigen::Index N, const Solve& solve, const Decrease& decrease) {
  HurwitzVerdict out;
  const double n = static_cast<double>(N);
  const MatrixXd I = MatrixXd::Identity(N, N);
  MatrixXd P;
  try {
    P = solve(I);
  } catch (const std::invalid_argument&) {
    return out;  // no unique solution at working precision (an eigenvalue on the boundary)
  }
  // Up to three steps of iterative refinement when the inequality is not yet proved: near
  // the stability boundary P is large and one solve leaves a residual of order ε‖M‖‖P‖.
  MatrixXd R, F;
  bool proved = false;
  for (int refine = 0; refine <= 3; ++refine) {
    if (!P.allFinite()) return out;
    // Exactly symmetric P (the inertia theorems need a symmetric P; any such P will do).
    for (Eigen::Index i = 0; i < N; ++i)
      for (Eigen::Index j = i + 1; j < N; ++j) P(i, j) = P(j, i) = 0.5 * (P(i, j) + P(j, i));
    decrease(P, R, F);
    if (VerifiedPositiveDefinite(R, F)) {
      proved = true;
      break;
    }
    if (refine == 3) break;
    try {
      P += solve(I - R);  // the correction Δ with decrease(Δ) = I − R
    } catch (const std::invalid_argument&) {
      return out;
    }
  }
  if (!proved) return out;
  if (VerifiedPositiveDefinite(P)) {
    out.decision = HurwitzVerdict::Decision::kStable;
    return out;
  }
  // A direction of negative curvature of P, with the rounding of xᵀPx bounded by
  // γ_{N+1}|x|ᵀ|P||x|.
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(P);
  const VectorXd x = es.eigenvectors().col(0);
  const double v = x.dot(P * x);
  const double bound = Gamma(n + 2.0) * x.cwiseAbs().dot(P.cwiseAbs() * x.cwiseAbs()) * 2.0;
  if (v + bound < 0.0) out.decision = HurwitzVerdict::Decision::kUnstable;
  return out;
}
}  // namespace

HurwitzVerdict VerifyHurwitz(const Eigen::Ref<const MatrixXd>& M) {
  internal::CheckSquare(M, "M");
  if (!M.allFinite()) internal::Fail("M", "a matrix with non-finite entries", "finite entries");
  return VerifyHurwitz(EnclosedMatrix::Exact(M));
}

std::optional<double> VerifiedSteinDecreaseLambdaMin(const Eigen::Ref<const MatrixXd>& P,
                                                     const Eigen::Ref<const MatrixXd>& A) {
  internal::CheckSquare(A, "A");
  return VerifiedSteinDecreaseLambdaMin(P, EnclosedMatrix::Exact(A));
}

namespace {
// DecreaseMatrix with the box's perturbation: |ΔᵀP + PΔ| ≤ Rᵀ|P| + |P|R, sums of 2k
// non-negative terms inflated by 1 + γ_{2k+4}.
void BoxDecreaseMatrix(const MatrixXd& P, const MatrixXd& M, const MatrixXd& rad, MatrixXd& R,
                       MatrixXd& F) {
  DecreaseMatrix(P, M, R, F);
  if (!rad.any()) return;
  const MatrixXd G = P.cwiseAbs() * rad;
  F += (G + G.transpose()) * (1.0 + Gamma(2.0 * static_cast<double>(M.rows()) + 4.0));
}
}  // namespace

bool VerifiedLyapunovDecrease(const Eigen::Ref<const MatrixXd>& P, const EnclosedMatrix& M) {
  CheckEnclosure(M);
  internal::CheckSizeOf(P, M.rows(), "P", "M");
  MatrixXd R, F;
  BoxDecreaseMatrix(P, M.mid, M.rad, R, F);
  return VerifiedPositiveDefinite(R, F);
}

bool VerifiedLyapunovCertificate(const Eigen::Ref<const MatrixXd>& P,
                                 const Eigen::Ref<const MatrixXd>& P_rad, const EnclosedMatrix& M) {
  CheckEnclosure(M);
  internal::CheckSizeOf(P, M.rows(), "P", "M");
  internal::CheckSizeOf(P_rad, M.rows(), "P_rad", "M");
  if (!P_rad.allFinite() || (P_rad.array() < 0.0).any())
    throw std::invalid_argument("P_rad: expected finite entries >= 0");
  if (!VerifiedPositiveDefinite(P, P_rad)) return false;
  MatrixXd R, F;
  BoxDecreaseMatrix(P, M.mid, M.rad, R, F);
  const MatrixXd G = (M.mid.cwiseAbs() + M.rad).transpose() * P_rad;
  F += (G + G.transpose()) * (1.0 + Gamma(2.0 * static_cast<double>(M.rows()) + 4.0));
  return VerifiedPositiveDefinite(R, F);
}

HurwitzVerdict VerifyHurwitz(const EnclosedMatrix& M) {
  const EnclosedMatrix B = BalancedEnclosure(M);
  const std::optional<ContinuousLyapunovSolver> solver = ContinuousLyapunovSolver::TryFactor(B.mid);
  if (!solver) return HurwitzVerdict{};
  return VerifyByInertia(
      B.rows(), [&](const MatrixXd& Q) { return solver->Solve(Q).P; },
      [&](const MatrixXd& P, MatrixXd& R, MatrixXd& F) {
        BoxDecreaseMatrix(P, B.mid, B.rad, R, F);
      });
}

std::optional<double> VerifiedSteinDecreaseLambdaMin(const Eigen::Ref<const MatrixXd>& P,
                                                     const EnclosedMatrix& A) {
  CheckEnclosure(A);
  internal::CheckSizeOf(P, A.rows(), "P", "A");
  MatrixXd R, F;
  BoxSteinDecreaseMatrix(P, A.mid, A.rad, R, F);
  return VerifiedPositiveLambdaMin(R, F);
}

HurwitzVerdict VerifySchur(const EnclosedMatrix& A) {
  const EnclosedMatrix B = BalancedEnclosure(A);
  return VerifyByInertia(
      B.rows(), [&](const MatrixXd& Q) { return SolveDiscreteLyapunov(B.mid, Q).P; },
      [&](const MatrixXd& P, MatrixXd& R, MatrixXd& F) {
        BoxSteinDecreaseMatrix(P, B.mid, B.rad, R, F);
      });
}

HurwitzVerdict VerifySchur(const Eigen::Ref<const MatrixXd>& A) {
  internal::CheckSquare(A, "A");
  if (!A.allFinite()) internal::Fail("A", "a matrix with non-finite entries", "finite entries");
  return VerifySchur(EnclosedMatrix::Exact(A));
}

Outcome StabilityOutcome(HurwitzVerdict::Decision d, std::string_view method) {
  Outcome o;
  if (d == HurwitzVerdict::Decision::kStable) o.verdict = Verdict::kProved;
  if (d == HurwitzVerdict::Decision::kUnstable) o.verdict = Verdict::kRefuted;
  if (o.decided()) o.decided_by = std::string(method);
  return o;
}

}  // namespace adrcert
