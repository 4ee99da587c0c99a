#include "adrcert/analysis/error_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "adrcert/analysis/interconnection.h"
#include "adrcert/model/scaling.h"
#include "adrcert/numerics/spectral.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// ζ = Φ s for xd = 0, h = q = h_u = 0 (so z3 = 0): e = −[x1; x2], z̃ = [x1 − ẑ1; x2 − ẑ2; −ẑ3],
// ũ = v − u with v = B⁻¹(−Kp ẑ1 − Kd ẑ2 − ẑ3) (docs/theory.md §1–§3).
MatrixXd ErrorCoordinateMap(const Plant& plant, const PhysicalGains& g) {
  const int n = plant.n();
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd Phi = MatrixXd::Zero(6 * n, 6 * n);
  Phi.block(0, 0, n, n) = -I;
  Phi.block(n, n, n, n) = -I;
  Phi.block(2 * n, 0, n, n) = I;
  Phi.block(2 * n, 3 * n, n, n) = -I;
  Phi.block(3 * n, n, n, n) = I;
  Phi.block(3 * n, 4 * n, n, n) = -I;
  Phi.block(4 * n, 5 * n, n, n) = -I;
  MatrixXd F(n, 3 * n);
  F << -MatrixXd(g.Kp.asDiagonal()), -MatrixXd(g.Kd.asDiagonal()), -I;
  Phi.block(5 * n, 3 * n, n, 3 * n) = plant.B.inverse() * F;
  Phi.block(5 * n, 2 * n, n, n) = -I;
  return Phi;
}

TEST(Scaling, DeltaAndS) {
  const MatrixXd D = Delta(3, 2.0, 2);
  EXPECT_EQ(D.rows(), 6);
  const VectorXd expect = (VectorXd(6) << 4, 4, 2, 2, 1, 1).finished();
  EXPECT_TRUE(D.diagonal().isApprox(expect, 0.0));
  EXPECT_TRUE(MatrixXd(D).isDiagonal(0.0));
  // ē = (κω)⁻¹Δ2(κω)e and z̄ = ω⁻²Δ3(ω)z̃ (docs/theory.md §4) equal the blocks of S.
  const double w = 3.0, k = 0.2;
  const VectorXd s = ErrorScalingDiagonal(1, w, k);
  const MatrixXd Se = Delta(2, k * w, 1) / (k * w), Sz = Delta(3, w, 1) / (w * w);
  EXPECT_NEAR(s[0], Se(0, 0), 1e-15);
  EXPECT_NEAR(s[1], Se(1, 1), 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[2 + i], Sz(i, i), 1e-15);
  EXPECT_EQ(s[5], 1.0);
  EXPECT_THROW(Delta(0, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(Delta(2, -1.0, 1), std::invalid_argument);
}

TEST(ErrorDynamics, BandwidthPolesOfHcAndHo) {
  // K̄o = (3,3,1): det(sI − H̄o) = (s+1)³; K̄c = (1,2): det(sI − H̄c) = (s+1)² (Table 1).
  const ScaledGains g = BandwidthGains(1, 1.0, 1.0);
  const MatrixXd ho = Ho(g.k1, g.k2, g.k3), hc = Hc(g.kp, g.kd);
  for (double s : {0.3, -2.0, 5.0}) {
    EXPECT_NEAR((s * MatrixXd::Identity(3, 3) - ho).determinant(), std::pow(s + 1, 3), 1e-12);
    EXPECT_NEAR((s * MatrixXd::Identity(2, 2) - hc).determinant(), std::pow(s + 1, 2), 1e-12);
  }
}

TEST(ErrorDynamics, OriginalCoordinatesAreSimilar) {
  // docs/theory.md §3: for w_c = ẑ3 and B0 = B the interconnection M and A are similar through the
  // explicit change of coordinates ζ = Φ s, i.e. Φ M = A Φ; so their spectra coincide.
  std::mt19937 rng(42);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 3;
    const Plant plant = testing::RandomPlant(rng, n);
    const PhysicalGains g = ToPhysical(testing::RandomScaledGains(rng, n));
    const MatrixXd A = ErrorDynamicsMatrix(plant, g);
    const MatrixXd M = InterconnectionMatrix(plant, g, DisturbanceCompensation::kObserver);
    const MatrixXd Phi = ErrorCoordinateMap(plant, g);
    const double scale = A.norm() * Phi.norm() + Phi.norm() * M.norm();
    EXPECT_LE((Phi * M - A * Phi).norm(), 1e-13 * scale) << "trial " << trial;
    // The spectra agree (eigenvalues of a similar pair; tolerance for the conditioning of
    // the bandwidth tuning's clustered eigenvalues).
    const Eigen::VectorXcd ea = Eigenvalues(A), em = Eigenvalues(M);
    const double rho = ea.cwiseAbs().maxCoeff();
    EXPECT_LE(testing::SpectrumDistance(ea, em), 1e-5 * rho) << "trial " << trial;
  }
}

TEST(ErrorDynamics, ScaledEqualsSimilarityTransform) {
  // docs/theory.md §4: A_s from the block formulas equals S A S⁻¹ with S = diag(I, (κω)⁻¹I, I,
  // ω⁻¹I, ω⁻²I, I).
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 3;
    const Plant plant = testing::RandomPlant(rng, n);
    const ScaledGains g = testing::RandomScaledGains(rng, n);
    const MatrixXd As = ScaledErrorDynamicsMatrix(plant, g);
    const VectorXd s = ErrorScalingDiagonal(n, g.omega, g.kappa);
    const MatrixXd ref =
        s.asDiagonal() * ErrorDynamicsMatrix(plant, ToPhysical(g)) * s.cwiseInverse().asDiagonal();
    // Entry-wise relative comparison: the entries span ω⁻¹ … ω³.
    for (Eigen::Index i = 0; i < As.rows(); ++i)
      for (Eigen::Index j = 0; j < As.cols(); ++j)
        EXPECT_NEAR(As(i, j), ref(i, j), 1e-13 * (std::abs(ref(i, j)) + 1e-300) + 1e-300)
            << "trial " << trial << " (" << i << "," << j << ")";
  }
}

TEST(ErrorDynamics, TimeScalingOfTheLoop) {
  // docs/theory.md §3: spec M(ω, T) = ω · spec M(1, ωT) for bandwidth-scaled gains, any B, B0, w_c.
  std::mt19937 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 2;
    Plant plant = testing::RandomPlant(rng, n);
    plant.B_model = plant.B * (1.0 + 0.2 * testing::Uniform(rng, -1, 1));
    ScaledGains g = testing::RandomScaledGains(rng, n);
    const auto wc = trial % 2 ? DisturbanceCompensation::kOff : DisturbanceCompensation::kObserver;
    const double w = g.omega;
    const Eigen::VectorXcd e1 = Eigenvalues(InterconnectionMatrix(plant, ToPhysical(g), wc));
    Plant p1 = plant;
    p1.T = w * plant.T;
    g.omega = 1.0;
    const Eigen::VectorXcd e2 = w * Eigenvalues(InterconnectionMatrix(p1, ToPhysical(g), wc));
    EXPECT_LE(testing::SpectrumDistance(e1, e2), 1e-5 * e1.cwiseAbs().maxCoeff()) << trial;
  }
}

TEST(ErrorDynamics, ReducedLoopIsTheSmallTLimit) {
  const int n = 2;
  std::mt19937 rng(5);
  Plant plant = testing::RandomPlant(rng, n);
  // Reduced loop with w_c on and B0 = B: poles −ω (×3n) and −κω (×2n) by the separation
  // of observer and controller (Table 1's bandwidth tuning), here ω = 1, κ = 0.5. The
  // triple pole is defective, so its computed value is accurate to ~ε^(1/3).
  const PhysicalGains bw = ToPhysical(BandwidthGains(n, 1.0, 0.5));
  const Eigen::VectorXcd red_bw =
      Eigenvalues(ReducedInterconnectionMatrix(plant, bw, DisturbanceCompensation::kObserver));
  for (Eigen::Index i = 0; i < red_bw.size(); ++i)
    EXPECT_LE(std::min(std::abs(red_bw[i] + 1.0), std::abs(red_bw[i] + 0.5)), 1e-4) << red_bw[i];
  // As T → 0 the 6n poles tend to the reduced loop's 5n poles plus n poles near −1/T
  // (gains with simple poles, so the perturbation is O(T)).
  plant.T.setConstant(1e-6);
  ScaledGains sg = testing::RandomScaledGains(rng, n);
  sg.omega = 1.0;
  const PhysicalGains g = ToPhysical(sg);
  const Eigen::VectorXcd full =
      Eigenvalues(InterconnectionMatrix(plant, g, DisturbanceCompensation::kObserver));
  const Eigen::VectorXcd red =
      Eigenvalues(ReducedInterconnectionMatrix(plant, g, DisturbanceCompensation::kObserver));
  int fast = 0;
  Eigen::VectorXcd slow(5 * n);
  for (Eigen::Index i = 0, k = 0; i < full.size(); ++i) {
    if (full[i].real() < -1e5) {
      ++fast;
    } else {
      ASSERT_LT(k, 5 * n);
      slow[k++] = full[i];
    }
  }
  EXPECT_EQ(fast, n);
  EXPECT_LE(testing::SpectrumDistance(slow, red), 1e-3 * red.cwiseAbs().maxCoeff());
}

TEST(ErrorDynamics, SizeMismatchThrows) {
  const Plant plant = MakePlant(MatrixXd::Identity(2, 2), VectorXd::Constant(2, 0.1));
  const ScaledGains g = BandwidthGains(1, 1.0, 1.0);
  EXPECT_THROW(ErrorDynamicsMatrix(plant, ToPhysical(g)), std::invalid_argument);
  EXPECT_THROW(ScaledErrorDynamicsMatrix(plant, g), std::invalid_argument);
  EXPECT_THROW(InterconnectionMatrix(plant, ToPhysical(g), DisturbanceCompensation::kObserver),
               std::invalid_argument);
}

}  // namespace
}  // namespace adrcert
