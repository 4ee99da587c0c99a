#pragma once
// Shared helpers for the test suites: seeded random models (fixed seeds only).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <random>

#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert::testing {

/// P = diag(P̄c, P̄o, γI) assembled entry by entry (independent of the library's
/// CompositeP, which certificate_test.cc compares with it).
inline Eigen::MatrixXd BlockP(const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& Po,
                              double gamma = 1.0) {
  const Eigen::Index n = Pc.rows() / 2;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    for (Eigen::Index j = 0; j < 2 * n; ++j) P(i, j) = Pc(i, j);
  for (Eigen::Index i = 0; i < 3 * n; ++i)
    for (Eigen::Index j = 0; j < 3 * n; ++j) P(2 * n + i, 2 * n + j) = Po(i, j);
  for (Eigen::Index i = 5 * n; i < 6 * n; ++i) P(i, i) = gamma;
  return P;
}

inline double Uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline double LogUniform(std::mt19937& rng, double lo, double hi) {
  return std::exp(Uniform(rng, std::log(lo), std::log(hi)));
}

/// A coupled, well-conditioned B: diagonal magnitudes in [0.05, 5] with random signs of
/// the off-diagonal coupling up to 30 % of the diagonal.
inline Eigen::MatrixXd RandomB(std::mt19937& rng, int n) {
  Eigen::MatrixXd B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = Uniform(rng, -0.3, 0.3);
  for (int i = 0; i < n; ++i) B(i, i) = LogUniform(rng, 0.05, 5.0) * (1.0 + std::abs(B(i, i)));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) B(i, j) *= std::sqrt(B(i, i) * B(j, j));
  return B;
}

inline Plant RandomPlant(std::mt19937& rng, int n) {
  Eigen::VectorXd T(n);
  for (int i = 0; i < n; ++i) T[i] = LogUniform(rng, 1e-3, 1.0);
  return MakePlant(RandomB(rng, n), T);
}

/// Random Hurwitz scaled gains: observer poles and controller poles drawn in the left
/// half-plane around −1 (real or complex pairs), per axis.
inline ScaledGains RandomScaledGains(std::mt19937& rng, int n) {
  ScaledGains g;
  g.omega = LogUniform(rng, 0.1, 100.0);
  g.kappa = LogUniform(rng, 0.01, 3.0);
  g.k1.resize(n);
  g.k2.resize(n);
  g.k3.resize(n);
  g.kp.resize(n);
  g.kd.resize(n);
  for (int i = 0; i < n; ++i) {
    // (s + a)(s² + 2ζ b s + b²)
    const double a = LogUniform(rng, 0.3, 3.0), b = LogUniform(rng, 0.3, 3.0);
    const double z = Uniform(rng, 0.3, 1.5);
    g.k1[i] = a + 2 * z * b;
    g.k2[i] = b * b + 2 * z * a * b;
    g.k3[i] = a * b * b;
    const double c = LogUniform(rng, 0.3, 3.0), zc = Uniform(rng, 0.3, 1.5);
    g.kp[i] = c * c;
    g.kd[i] = 2 * zc * c;
  }
  return g;
}

/// A random symmetric positive definite m×m matrix with condition number ≲ 100.
inline Eigen::MatrixXd RandomSpd(std::mt19937& rng, int m) {
  Eigen::MatrixXd A(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) A(i, j) = Uniform(rng, -1.0, 1.0);
  return A * A.transpose() + 0.1 * m * Eigen::MatrixXd::Identity(m, m);
}

/// max over eigenvalues of `a` of the distance to the nearest eigenvalue of `b`.
inline double SpectrumDistance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < b.size(); ++j) best = std::min(best, std::abs(a[i] - b[j]));
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace adrcert::testing
