#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/QR>
#include <random>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/interconnection.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "routh50.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::Decide50;
using testing::Routh;

TEST(Routh50, KnownPolynomials) {
  // Companion-like matrices with known spectra: −1, −2, −3 (stable); 0.5 ± 2i, −1 (unstable).
  MatrixXd A(3, 3);
  A << -1, 1, 0, 0, -2, 1, 0, 0, -3;
  EXPECT_EQ(Decide50(A), Routh::kStable);
  MatrixXd B(3, 3);
  B << 0.5, 2, 0, -2, 0.5, 0, 0, 0, -1;  // λ³ + 3.25λ + 4.25: a zero coefficient, undecided
  EXPECT_EQ(Decide50(B), Routh::kUndecided);
  B(2, 2) = -3;  // (λ + 3)(λ² − λ + 4.25) = λ³ + 2λ² + 1.25λ + 12.75: Routh finds the pair
  EXPECT_EQ(Decide50(B), Routh::kUnstable);
  MatrixXd D(3, 3);
  D << 1, 1, 0, 0, -2, 1, 0, 0, -3;  // λ³ + 4λ² + λ − 6
  EXPECT_EQ(Decide50(D), Routh::kUnstable);
  MatrixXd C(2, 2);
  C << 0, 1, -1, 0;  // ±i: on the axis
  EXPECT_EQ(Decide50(C), Routh::kUndecided);
}

TEST(VerifiedPositiveDefinite, DecidesAtTheRoundingLevel) {
  MatrixXd A = MatrixXd::Identity(4, 4);
  EXPECT_TRUE(VerifiedPositiveDefinite(A));
  A(3, 3) = 1e-12;  // tiny but positive, far above the shift 2γ₅·tr ≈ 1e-17 (long double)
  EXPECT_TRUE(VerifiedPositiveDefinite(A));
  A(3, 3) = -1e-300;
  EXPECT_FALSE(VerifiedPositiveDefinite(A));
  // Badly scaled but positive definite: the power-of-two scaling handles it.
  VectorXd d(4);
  d << 1e-150, 1.0, 1e100, 1e150;
  std::mt19937 rng(3);
  const MatrixXd S = testing::RandomSpd(rng, 4);
  const MatrixXd T = d.asDiagonal() * S * d.asDiagonal();
  EXPECT_TRUE(VerifiedPositiveDefinite(0.5 * (T + T.transpose())));
  // An uncertainty as large as the smallest eigenvalue defeats the proof.
  const MatrixXd I = MatrixXd::Identity(4, 4);
  EXPECT_TRUE(VerifiedPositiveDefinite(I, MatrixXd::Constant(4, 4, 0.2)));
  EXPECT_FALSE(VerifiedPositiveDefinite(I, MatrixXd::Constant(4, 4, 0.3)));
  EXPECT_THROW(VerifiedPositiveDefinite(MatrixXd::Ones(2, 3)), std::invalid_argument);
  MatrixXd U = I;
  U(0, 1) = 0.1;
  EXPECT_THROW(VerifiedPositiveDefinite(U), std::invalid_argument);
}

TEST(VerifyHurwitz, ProvesBothWaysAndAbstainsOnTheAxis) {
  MatrixXd A(3, 3);
  A << -1, 1, 0, 0, -2, 1, 0, 0, -3;
  EXPECT_EQ(VerifyHurwitz(A).decision, HurwitzVerdict::Decision::kStable);
  A(2, 2) = 0.1;
  EXPECT_EQ(VerifyHurwitz(A).decision, HurwitzVerdict::Decision::kUnstable);
  MatrixXd C(2, 2);
  C << 0, 1, -1, 0;
  EXPECT_EQ(VerifyHurwitz(C).decision, HurwitzVerdict::Decision::kUndecided);
  EXPECT_THROW(VerifyHurwitz(MatrixXd(2, 3)), std::invalid_argument);
}

// One case of the campaign: plant, scaled gains, compensation.
struct Case {
  Plant plant;
  ScaledGains gains;
  DisturbanceCompensation wc = DisturbanceCompensation::kObserver;
};

// B = U diag(σ) Vᵀ with condition number `cond` (random orthogonal U, V).
MatrixXd IllConditionedB(std::mt19937& rng, int n, double cond) {
  auto orth = [&] {
    MatrixXd X(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) X(i, j) = testing::Uniform(rng, -1, 1);
    return MatrixXd(Eigen::HouseholderQR<MatrixXd>(X).householderQ());
  };
  VectorXd s(n);
  for (int i = 0; i < n; ++i) s[i] = std::pow(cond, -static_cast<double>(i) / std::max(1, n - 1));
  return orth() * s.asDiagonal() * orth().transpose() * testing::LogUniform(rng, 0.1, 10.0);
}

// Four hard classes (tiny ωT, ill-conditioned coupled B, an observer at its Hurwitz
// boundary, three coupled mismatched axes), and ordinary random cases.
Case MakeCase(std::mt19937& rng, int cls) {
  Case c;
  switch (cls) {
    case 0: {  // tiny ωT with κ ≥ 1
      c.plant = testing::RandomPlant(rng, 1);
      c.gains = testing::RandomScaledGains(rng, 1);
      c.gains.kappa = testing::LogUniform(rng, 1.0, 5.0);
      c.gains.omega = testing::LogUniform(rng, 1e-9, 1e-5) / c.plant.T[0];
      break;
    }
    case 1: {  // coupled B with condition 1e6 … 1e9
      const int n = 2 + static_cast<int>(rng() % 2);
      c.plant = MakePlant(IllConditionedB(rng, n, testing::LogUniform(rng, 1e6, 1e9)),
                          VectorXd::Constant(n, testing::LogUniform(rng, 1e-3, 1.0)));
      c.gains = testing::RandomScaledGains(rng, n);
      break;
    }
    case 2: {  // observer polynomial within 1e-8 of the Hurwitz boundary (K̄1K̄2 − K̄3)
      c.plant = testing::RandomPlant(rng, 1);
      c.gains = testing::RandomScaledGains(rng, 1);
      c.gains.k3[0] = c.gains.k1[0] * c.gains.k2[0] / (1.0 + testing::LogUniform(rng, 1e-10, 1e-8));
      break;
    }
    case 3: {  // three coupled axes, B_model ≠ B, w_c off, small ω
      c.plant = testing::RandomPlant(rng, 3);
      MatrixXd E(3, 3);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) E(i, j) = testing::Uniform(rng, -0.3, 0.3);
      c.plant.B_model = c.plant.B * (MatrixXd::Identity(3, 3) + E);
      c.gains = testing::RandomScaledGains(rng, 3);
      c.gains.omega = testing::LogUniform(rng, 1e-5, 1.0);
      c.wc = DisturbanceCompensation::kOff;
      break;
    }
    default: {  // ordinary: n = 1, 2, random everything
      const int n = 1 + static_cast<int>(rng() % 2);
      c.plant = testing::RandomPlant(rng, n);
      c.gains = testing::RandomScaledGains(rng, n);
      if (rng() % 2) c.wc = DisturbanceCompensation::kOff;
    }
  }
  return c;
}

// ≥ 3000 verdicts against the independent 50-digit Routh decision of the same double
// matrix: every verdict that is not undecided agrees. The undecided share is bounded.
TEST(VerifyHurwitz, CampaignAgreesWithFiftyDigitRouth) {
  std::mt19937 rng(2026);
  int decided = 0, undecided = 0, compared = 0, double_sign_wrong = 0;
  int undecided_by_class[5] = {0, 0, 0, 0, 0}, stable_by_class[5] = {0, 0, 0, 0, 0};
  for (int trial = 0; trial < 3000; ++trial) {
    const int cls = trial % 5;
    Case c = MakeCase(rng, cls);
    const MatrixXd M = InterconnectionMatrix(c.plant, ToPhysical(c.gains), c.wc);
    const HurwitzVerdict v = VerifyHurwitz(M);
    const Routh ref = Decide50(M);
    // The former decision, the sign of the double-precision spectral abscissa.
    if (ref != Routh::kUndecided && (SpectralAbscissa(M) < 0.0) != (ref == Routh::kStable))
      ++double_sign_wrong;
    if (v.decision == HurwitzVerdict::Decision::kUndecided) {
      ++undecided;
      ++undecided_by_class[cls];
      continue;
    }
    ++decided;
    stable_by_class[cls] += v.stable();
    if (ref == Routh::kUndecided) continue;
    ++compared;
    EXPECT_EQ(v.stable(), ref == Routh::kStable) << "trial " << trial << " class " << cls;
  }
  // Recorded in the XML report (--gtest_output=xml), not printed.
  ::testing::Test::RecordProperty("decided", decided);
  ::testing::Test::RecordProperty("compared", compared);
  ::testing::Test::RecordProperty("undecided", undecided);
  ::testing::Test::RecordProperty("double_sign_wrong", double_sign_wrong);
  for (int k = 0; k < 5; ++k) {
    ::testing::Test::RecordProperty("undecided_class" + std::to_string(k), undecided_by_class[k]);
    ::testing::Test::RecordProperty("stable_class" + std::to_string(k), stable_by_class[k]);
  }
  EXPECT_EQ(decided + undecided, 3000);
  EXPECT_GE(compared, 2700);
  EXPECT_LE(undecided, 150) << "undecided " << undecided << " of 3000";
}

// Interval ends: the reported end is stable and a point just outside (the verified outside
// point lies within the bracket) is unstable, by the 50-digit decision.
TEST(VerifyHurwitz, IntervalEndsBracketTheTruth) {
  std::mt19937 rng(77);
  int ends = 0;
  for (int trial = 0; trial < 120; ++trial) {
    Case c = MakeCase(rng, trial % 5);
    LogScanOptions opt;
    opt.points_per_decade = 20;
    const IntervalSet set = StableOmegaIntervals(c.plant, c.gains, c.wc, opt);
    ScaledGains g = c.gains;
    auto decide = [&](double omega) {
      g.omega = omega;
      return Decide50(InterconnectionMatrix(c.plant, ToPhysical(g), c.wc));
    };
    for (const Interval& iv : set.intervals) {
      if (!iv.verified) continue;
      if (iv.hi) {
        EXPECT_NE(decide(*iv.hi), Routh::kUnstable) << trial;
        ASSERT_TRUE(iv.hi_outside);
        EXPECT_GT(*iv.hi_outside, *iv.hi);
        EXPECT_LE(*iv.hi_outside, *iv.hi * (1.0 + 1.01 * iv.bracket / (1.0 - iv.bracket)));
        EXPECT_NE(decide(*iv.hi_outside), Routh::kStable)
            << trial << " hi " << *iv.hi << " bracket " << iv.bracket;
        ++ends;
      }
      if (iv.lo > 0.0 && !iv.lo_at_range_start) {
        EXPECT_NE(decide(iv.lo), Routh::kUnstable) << trial;
        ASSERT_TRUE(iv.lo_outside);
        EXPECT_LT(*iv.lo_outside, iv.lo);
        EXPECT_NE(decide(*iv.lo_outside), Routh::kStable) << trial;
        ++ends;
      }
    }
  }
  ::testing::Test::RecordProperty("ends", ends);
  EXPECT_GE(ends, 60);
}

}  // namespace
}  // namespace adrcert

namespace adrcert {
namespace {

// The T set in the hard class of tiny ωT with κ ≥ 1: the scenario's own T is stable, the
// interval containing it is found, and its proved ends agree with the 50-digit decision.
TEST(VerifyHurwitz, TimeConstantIntervalsAtTinyOmegaT) {
  std::mt19937 rng(99);
  int found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Case c = MakeCase(rng, 0);
    const TimeConstantLimit lim = MaxStableTimeConstant(c.plant, c.gains, c.wc);
    const PhysicalGains pg = ToPhysical(c.gains);
    ASSERT_TRUE(VerifyHurwitz(InterconnectionMatrix(c.plant, pg, c.wc)).stable()) << trial;
    ASSERT_NE(lim.status, TimeConstantLimit::Status::kScenarioUnstable) << trial;
    for (const Interval& iv : lim.intervals.intervals) {
      if (!iv.verified || !iv.hi) continue;
      Plant p = c.plant;
      p.T = *iv.hi * c.plant.T;
      EXPECT_NE(Decide50(InterconnectionMatrix(p, pg, c.wc)), Routh::kUnstable) << trial;
      p.T = *iv.hi_outside * c.plant.T;
      EXPECT_NE(Decide50(InterconnectionMatrix(p, pg, c.wc)), Routh::kStable) << trial;
      ++found;
    }
  }
  ::testing::Test::RecordProperty("T_ends", found);
  EXPECT_GE(found, 30);  // the campaign checks ends, not only verdicts
}

}  // namespace
}  // namespace adrcert
