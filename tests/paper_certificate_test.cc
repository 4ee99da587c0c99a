#include "adrcert/analysis/paper_certificate.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/numerics/spectral.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

CertificateWeights RandomWeights(std::mt19937& rng, int n) {
  return {testing::RandomSpd(rng, 2 * n), testing::RandomSpd(rng, 3 * n)};
}

TEST(PaperCertificate, QY1IdentityOnRandomCases) {
  // docs/theory.md §6: Q_Y1 (block formula) = −(P A_s + A_sᵀ P)/ω, P = diag(P̄c, P̄o, I), for random
  // n ∈ {1,2,3}, coupled B, T, ω, κ, Q̄.
  std::mt19937 rng(20261213);
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 1 + trial % 3;
    const Plant plant = testing::RandomPlant(rng, n);
    const ScaledGains g = testing::RandomScaledGains(rng, n);
    const ScaledLyapunovPair lp = SolveScaledLyapunov(g, RandomWeights(rng, n));
    const MatrixXd a = QY1Matrix(plant, g, lp.Pc, lp.Po);
    const MatrixXd b = QY1FromScaledDynamics(plant, g, lp.Pc, lp.Po);
    EXPECT_LE((a - b).norm(), 1e-12 * a.norm()) << "trial " << trial;
    EXPECT_LE((a - a.transpose()).norm(), 1e-15 * a.norm());
    // The ω-family reproduces the block formula at other ω.
    const QY1Family fam(plant, g, lp.Pc, lp.Po);
    for (double w : {0.37, 5.0, 120.0}) {
      ScaledGains gw = g;
      gw.omega = w;
      const MatrixXd ref = QY1Matrix(plant, gw, lp.Pc, lp.Po);
      EXPECT_LE((fam.Evaluate(w) - ref).norm(), 1e-14 * ref.norm());
    }
  }
}

TEST(PaperCertificate, LyapunovBlocksSolveTheCorrectedEquation) {
  // docs/theory.md §5: H̄ᵀP̄ + P̄H̄ = −Q̄ (not the paper's printed P̄H̄ᵀ + H̄P̄ = −Q̄).
  std::mt19937 rng(1);
  const ScaledGains g = testing::RandomScaledGains(rng, 2);
  const CertificateWeights w = RandomWeights(rng, 2);
  const ScaledLyapunovPair lp = SolveScaledLyapunov(g, w);
  const MatrixXd hc = Hc(g.kp, g.kd), ho = Ho(g.k1, g.k2, g.k3);
  EXPECT_LE((hc.transpose() * lp.Pc + lp.Pc * hc + w.Qc).norm(), 1e-13 * w.Qc.norm());
  EXPECT_LE((ho.transpose() * lp.Po + lp.Po * ho + w.Qo).norm(), 1e-12 * w.Qo.norm());
  EXPECT_GT((hc * lp.Pc + lp.Pc * hc.transpose() + w.Qc).norm(), 1e-3);  // the printed form fails
  EXPECT_LE(lp.residual_c, 1e-13);
  EXPECT_LE(lp.residual_o, 1e-12);
}

// Weights that make the paper's certificate hold on part of the ω axis (small Q̄c).
CertificateWeights SmallQc(int n) {
  return {0.01 * MatrixXd::Identity(2 * n, 2 * n), MatrixXd::Identity(3 * n, 3 * n)};
}

// Random plants with fast lags and moderate (ω, κ), where the small-Q̄c certificate often
// holds.
struct Case {
  Plant plant;
  ScaledGains gains;
};
Case RandomCertifiableCase(std::mt19937& rng, int n) {
  Case c{testing::RandomPlant(rng, n), testing::RandomScaledGains(rng, n)};
  c.plant.T *= 1e-2;
  c.gains.omega = testing::LogUniform(rng, 0.05, 5.0);
  c.gains.kappa = testing::LogUniform(rng, 0.3, 3.0);
  return c;
}

TEST(PaperCertificate, CertificateImpliesStabilityAndDecayRate) {
  // Lyapunov: Q_Y1 ≻ 0 ⇒ A_s Hurwitz, and V' ≤ −ωμV ⇒ every pole has Re λ ≤ −ωμ/2.
  std::mt19937 rng(77);
  int certified = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 2;
    const auto [plant, g] = RandomCertifiableCase(rng, n);
    const CertificateWeights w = trial % 3 ? SmallQc(n) : RandomWeights(rng, n);
    const PaperCertificate pc = EvaluatePaperCertificate(plant, g, w);
    ASSERT_NE(pc.status, PaperCertificate::Status::kVerificationFailed);
    EXPECT_LE(pc.identity_mismatch, 1e-12);
    const double alpha = SpectralAbscissa(ScaledErrorDynamicsMatrix(plant, g));
    if (pc.certified()) {
      ++certified;
      EXPECT_GT(pc.lambda_min, 0.0);
      EXPECT_GT(pc.decay_margin, 0.0);
      EXPECT_LT(alpha, 0.0) << "certified but unstable, trial " << trial;
      EXPECT_LE(alpha, -0.5 * g.omega * pc.decay_margin * (1 - 1e-6)) << "trial " << trial;
      EXPECT_TRUE(
          AnalyzeExactStability(plant, ToPhysical(g), DisturbanceCompensation::kObserver).stable());
      ASSERT_TRUE(pc.T_scale.has_value());
      EXPECT_GT(*pc.T_scale, 1.0);
    } else {
      EXPECT_LE(pc.check.scaled_lambda_min, kDefaultPositiveDefiniteMargin + 1e-13);
    }
  }
  EXPECT_GT(certified, 20);  // the test exercises the certified branch
}

TEST(PaperCertificate, TimeConstantMonotonicity) {
  // docs/theory.md §6: T enters only through 2ω⁻¹T⁻¹; a certificate at T holds for all T' ≼ T.
  // The closed-form T_scale is checked against direct Cholesky tests at s·T.
  std::mt19937 rng(123);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 40; ++trial) {
    const int n = 1 + trial % 2;
    const auto [plant, g] = RandomCertifiableCase(rng, n);
    const PaperCertificate pc = EvaluatePaperCertificate(plant, g, SmallQc(n));
    if (!pc.T_scale) continue;
    ++checked;
    const double s_max = *pc.T_scale;
    for (double f : {1e-3, 0.1, 0.5, 0.99}) {
      Plant p = plant;
      p.T = f * s_max * plant.T;
      EXPECT_TRUE(CheckPositiveDefinite(QY1Matrix(p, g, pc.lyapunov.Pc, pc.lyapunov.Po), 0.0)
                      .positive_definite)
          << "trial " << trial << " f " << f;
    }
    Plant p = plant;
    p.T = 1.01 * s_max * plant.T;
    EXPECT_FALSE(CheckPositiveDefinite(QY1Matrix(p, g, pc.lyapunov.Pc, pc.lyapunov.Po), 0.0)
                     .positive_definite)
        << "trial " << trial;
    if (pc.certified()) {
      EXPECT_GT(s_max, 1.0);
    }
  }
  EXPECT_GE(checked, 40);
}

TEST(PaperCertificate, PaperPlantIdentityWeightsCertifyNothing) {
  // docs/theory.md §7: with Q̄c = Q̄o = I the condition certifies no ω for the paper's plant.
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  for (double kappa : {0.01, 0.1, 1.0}) {
    const IntervalSet set = PaperCertificateOmegaIntervals(plant, BandwidthGains(1, 1.0, kappa),
                                                           IdentityWeights(1), LogScanOptions{});
    EXPECT_TRUE(set.empty()) << kappa;
  }
  // The structural reason: the upper-left [κQ̄c, X; Xᵀ, Q̄o] block alone is indefinite
  // (‖X‖² ≥ κ with X = −κ⁻¹P̄cW̄1Δ3(κ)), independent of ω and T.
  const ScaledGains g = BandwidthGains(1, 1.0, 1.0);
  const ScaledLyapunovPair lp = SolveScaledLyapunov(g, IdentityWeights(1));
  const MatrixXd Q = QY1Matrix(plant, g, lp.Pc, lp.Po);
  EXPECT_FALSE(CheckPositiveDefinite(Q.topLeftCorner(5, 5), 0.0).positive_definite);
}

TEST(PaperCertificate, IntervalsWithSmallQcAreCertifiedInside) {
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 1e-3));
  const ScaledGains g = BandwidthGains(1, 1.0, 1.0);
  const IntervalSet set = PaperCertificateOmegaIntervals(plant, g, SmallQc(1), LogScanOptions{});
  ASSERT_EQ(set.intervals.size(), 1u);
  EXPECT_EQ(set.verification_failures, 0);
  const Interval iv = set.intervals[0];
  ASSERT_TRUE(iv.hi.has_value());
  for (double f : {1.0 + 1e-6, 2.0, 5.0}) {
    ScaledGains gi = g;
    gi.omega = std::min(iv.lo * f, *iv.hi);
    EXPECT_TRUE(EvaluatePaperCertificate(plant, gi, SmallQc(1)).certified()) << gi.omega;
  }
  ScaledGains out = g;
  out.omega = *iv.hi * (1 + 1e-6);
  EXPECT_FALSE(EvaluatePaperCertificate(plant, out, SmallQc(1)).certified());
  out.omega = iv.lo * (1 - 1e-6);
  EXPECT_FALSE(EvaluatePaperCertificate(plant, out, SmallQc(1)).certified());
  // The certified set lies inside the exact stable set (docs/theory.md §7 hierarchy).
  const IntervalSet exact =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, LogScanOptions{});
  ASSERT_EQ(exact.intervals.size(), 1u);
  EXPECT_LE(*iv.hi, *exact.sup());
}

TEST(PaperCertificate, NotApplicableWithModelMismatch) {
  Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 1e-3));
  plant.B_model(0, 0) = 1.1;
  const PaperCertificate pc =
      EvaluatePaperCertificate(plant, BandwidthGains(1, 1.0, 1.0), SmallQc(1));
  EXPECT_EQ(pc.status, PaperCertificate::Status::kNotApplicable);
  EXPECT_FALSE(pc.certified());
  EXPECT_TRUE(PaperCertificateOmegaIntervals(plant, BandwidthGains(1, 1.0, 1.0), SmallQc(1),
                                             LogScanOptions{})
                  .empty());
}

TEST(PaperCertificate, WeightValidation) {
  EXPECT_NO_THROW(ValidateWeights(IdentityWeights(2), 2));
  CertificateWeights w = IdentityWeights(1);
  w.Qc(0, 1) = 0.3;  // not symmetric
  EXPECT_THROW(ValidateWeights(w, 1), std::invalid_argument);
  w = IdentityWeights(1);
  w.Qo(2, 2) = -1.0;  // not PD
  EXPECT_THROW(ValidateWeights(w, 1), std::invalid_argument);
  EXPECT_THROW(ValidateWeights(IdentityWeights(1), 2), std::invalid_argument);  // size
}

}  // namespace
}  // namespace adrcert
