#include "adrcert/analysis/exact_stability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "adrcert/analysis/numerical_warnings.h"
#include "adrcert/numerics/spectral.h"
#include "numerics/hurwitz_crossings.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

Plant PaperPlant(double T) { return MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, T)); }

double OmegaMax(const Plant& plant, double kappa, DisturbanceCompensation wc) {
  const IntervalSet set =
      StableOmegaIntervals(plant, BandwidthGains(plant.n(), 1.0, kappa), wc, LogScanOptions{});
  EXPECT_EQ(set.intervals.size(), 1u);
  EXPECT_TRUE(set.sup().has_value());
  EXPECT_EQ(set.intervals.front().lo, 0.0);
  return set.sup().value_or(0.0);
}

// Reference values: the Routh–Hurwitz boundary Δ5(ω) = 0 of the closed-form characteristic
// polynomial of the n = 1, B = B0 = 1 loop with K̄o = (3,3,1), K̄c = (1,2) (derived with
// sympy from the §3 interconnection; roots bisected in 30-digit mpmath arithmetic):
//   T p(s) = T s⁶ + (2Tκω + 3Tω + 1) s⁵ + (Tκ²ω² + 6Tκω² + 3Tω² + 2κω + 3ω) s⁴
//          + (κ² + 6κ + 3) ω² s³ + (3κ² + 6κ + 1) ω³ s² + (3κ² + 2κ) ω⁴ s + κ² ω⁵  (w_c on).
// (The ends are proved on the enclosed loop matrix, whose box resolves the edge to ~1e-8.)
TEST(ExactStability, PaperPlantOmegaMaxMatchesRouthHurwitz) {
  EXPECT_NEAR(OmegaMax(PaperPlant(0.1), 0.01, DisturbanceCompensation::kObserver) /
                  336.128452535848088878889798791,
              1.0, 1e-8);
  EXPECT_NEAR(OmegaMax(PaperPlant(0.1), 0.01, DisturbanceCompensation::kOff) /
                  1997.56519225987046850787409158,
              1.0, 1e-8);
  EXPECT_NEAR(OmegaMax(PaperPlant(1.0), 0.5, DisturbanceCompensation::kObserver) /
                  0.999738556389860910140206925336,
              1.0, 1e-8);
  EXPECT_NEAR(OmegaMax(PaperPlant(1.0), 0.5, DisturbanceCompensation::kOff) /
                  1.44413631092348409387530071361,
              1.0, 1e-8);
}

TEST(ExactStability, HandCheckedCharacteristicPolynomial) {
  // The eigenvalues of the §3 interconnection are the roots of the polynomial above.
  const double T = 0.1, k = 0.01, w = 4.0;
  const double c[7] = {T,
                       2 * T * k * w + 3 * T * w + 1,
                       T * k * k * w * w + 6 * T * k * w * w + 3 * T * w * w + 2 * k * w + 3 * w,
                       (k * k + 6 * k + 3) * w * w,
                       (3 * k * k + 6 * k + 1) * w * w * w,
                       (3 * k * k + 2 * k) * std::pow(w, 4),
                       k * k * std::pow(w, 5)};
  const ExactStability ex = AnalyzeExactStability(
      PaperPlant(T), ToPhysical(BandwidthGains(1, w, k)), DisturbanceCompensation::kObserver);
  ASSERT_EQ(ex.poles.size(), 6);
  for (Eigen::Index i = 0; i < 6; ++i) {
    std::complex<double> p = 0.0;
    double mag = 0.0;
    for (int j = 0; j < 7; ++j) {
      p = p * ex.poles[i] + c[j];
      mag = mag * std::abs(ex.poles[i]) + std::abs(c[j]);
    }
    EXPECT_LE(std::abs(p), 1e-9 * mag) << ex.poles[i];
  }
  EXPECT_TRUE(ex.stable());  // ω = 4 < ω_max = 336.13 at κ = 0.01, T = 0.1
  EXPECT_LT(ex.spectral_abscissa, 0.0);
}

TEST(ExactStability, OmegaMaxTimesTIsConstant) {
  // docs/theory.md §3: for the paper plant the stable set is (0, ω_max) with ω_max ∝ 1/T.
  const double ref = OmegaMax(PaperPlant(1.0), 0.01, DisturbanceCompensation::kObserver);
  for (double T : {1e-3, 0.01, 0.1, 3.0, 30.0})
    EXPECT_NEAR(OmegaMax(PaperPlant(T), 0.01, DisturbanceCompensation::kObserver) * T / ref, 1.0,
                1e-8)
        << "T = " << T;
}

TEST(ExactStability, IntervalEndsAreSignChangesOfTheSpectralAbscissa) {
  std::mt19937 rng(3);
  int ends = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 1 + trial % 2;
    const Plant plant = testing::RandomPlant(rng, n);
    const ScaledGains g = testing::RandomScaledGains(rng, n);
    const auto wc = DisturbanceCompensation::kObserver;
    const IntervalSet set = StableOmegaIntervals(plant, g, wc, LogScanOptions{});
    ASSERT_FALSE(set.empty()) << trial;
    for (const Interval& iv : set.intervals) {
      if (!iv.hi) continue;
      ScaledGains a = g, b = g;
      a.omega = *iv.hi * (1 - 1e-7);
      b.omega = *iv.hi * (1 + 1e-7);
      EXPECT_TRUE(AnalyzeExactStability(plant, ToPhysical(a), wc).stable()) << trial;
      EXPECT_FALSE(AnalyzeExactStability(plant, ToPhysical(b), wc).stable()) << trial;
      ++ends;
    }
  }
  EXPECT_GE(ends, 10);  // open intervals are skipped: most trials must have a finite end
}

TEST(ExactStability, MaxStableTimeConstantMatchesOmegaMax) {
  // By the time scaling, T_max at ω = 1 equals ω_max · T at T = 1 (the scenario's own
  // T = 0.5 s lies in the stable interval; T = 1 s would not).
  const ScaledGains g = BandwidthGains(1, 1.0, 0.5);
  const TimeConstantLimit lim =
      MaxStableTimeConstant(PaperPlant(0.5), g, DisturbanceCompensation::kObserver);
  ASSERT_EQ(lim.status, TimeConstantLimit::Status::kFound);
  ASSERT_FALSE(lim.intervals.empty());
  EXPECT_EQ(lim.intervals.intervals.front().lo, 0.0);  // the reduced loop is Hurwitz
  EXPECT_TRUE(lim.intervals.intervals.front().verified);
  EXPECT_EQ(MaxStableTimeConstant(PaperPlant(1.0), g, DisturbanceCompensation::kObserver).status,
            TimeConstantLimit::Status::kScenarioUnstable);
  EXPECT_NEAR(lim.T_max[0] / 0.999738556389860910140206925336, 1.0, 1e-9);
  // Coupled two-axis plant: stable just below s_max, unstable just above.
  std::mt19937 rng(8);
  const Plant p2 = testing::RandomPlant(rng, 2);
  const ScaledGains sg2 = BandwidthGains(2, 20.0, 0.3);
  const PhysicalGains g2 = ToPhysical(sg2);
  const TimeConstantLimit l2 = MaxStableTimeConstant(p2, sg2, DisturbanceCompensation::kObserver);
  ASSERT_EQ(l2.status, TimeConstantLimit::Status::kFound);
  Plant below = p2, above = p2;
  below.T = l2.T_max * (1 - 1e-7);
  above.T = l2.T_max * (1 + 1e-7);
  EXPECT_TRUE(AnalyzeExactStability(below, g2, DisturbanceCompensation::kObserver).stable());
  EXPECT_FALSE(AnalyzeExactStability(above, g2, DisturbanceCompensation::kObserver).stable());
}

TEST(ExactStability, ModelMismatchAndCompensationOff) {
  // B0 = 3B (observer and law believe in a 3x stronger actuator): the reduced loop
  // remains Hurwitz here, the interconnection handles it, and the stable set changes.
  Plant p = PaperPlant(0.1);
  const double nominal = OmegaMax(p, 0.01, DisturbanceCompensation::kObserver);
  p.B_model(0, 0) = 3.0;
  const IntervalSet mism = StableOmegaIntervals(
      p, BandwidthGains(1, 1.0, 0.01), DisturbanceCompensation::kObserver, LogScanOptions{});
  ASSERT_FALSE(mism.empty());
  ASSERT_TRUE(mism.sup().has_value());
  EXPECT_GT(std::abs(*mism.sup() / nominal - 1.0), 1e-3);
  // Spectrum check at one point against an independent eigen-solve of the same matrix.
  const PhysicalGains g = ToPhysical(BandwidthGains(1, 5.0, 0.01));
  const MatrixXd M = InterconnectionMatrix(p, g, DisturbanceCompensation::kObserver);
  EXPECT_NEAR(SpectralAbscissa(M), Eigen::EigenSolver<MatrixXd>(M).eigenvalues().real().maxCoeff(),
              1e-9 * M.norm());
}

TEST(ExactStability, UnstableReducedLoopHasNoTLimit) {
  // B0 = −B reverses the control action: unstable even for T → 0.
  Plant p = PaperPlant(0.1);
  p.B_model(0, 0) = -1.0;
  const PhysicalGains g = ToPhysical(BandwidthGains(1, 1.0, 0.5));
  EXPECT_FALSE(ReducedLoopIsHurwitz(p, g, DisturbanceCompensation::kObserver));
  const TimeConstantLimit lim =
      MaxStableTimeConstant(p, BandwidthGains(1, 1.0, 0.5), DisturbanceCompensation::kObserver);
  EXPECT_EQ(lim.status, TimeConstantLimit::Status::kScenarioUnstable);
  EXPECT_TRUE(lim.intervals.empty());
  EXPECT_EQ(AnalyzeExactStability(p, g, DisturbanceCompensation::kObserver).verdict,
            HurwitzVerdict::Decision::kUnstable);
  EXPECT_TRUE(StableOmegaIntervals(p, BandwidthGains(1, 1.0, 0.5),
                                   DisturbanceCompensation::kObserver, LogScanOptions{})
                  .empty());
}

// The bialternate sum's eigenvalues are the pairwise sums λ_i + λ_j, i < j (its defining
// property, checked on random matrices against an eigen-solve of A).
TEST(HurwitzCrossings, BialternateSumHasThePairwiseSums) {
  std::mt19937 rng(1320);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 2 + trial % 5;
    MatrixXd A(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = testing::Uniform(rng, -2.0, 2.0);
    const Eigen::VectorXcd ev = Eigen::EigenSolver<MatrixXd>(A).eigenvalues();
    Eigen::VectorXcd got = Eigen::EigenSolver<MatrixXd>(internal::BialternateSum(A)).eigenvalues();
    ASSERT_EQ(got.size(), n * (n - 1) / 2);
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const std::complex<double> s = ev[i] + ev[j];
        double best = std::numeric_limits<double>::infinity();
        for (Eigen::Index k = 0; k < got.size(); ++k) best = std::min(best, std::abs(got[k] - s));
        EXPECT_LE(best, 1e-9 * (1.0 + A.norm())) << trial;
      }
  }
}

// One axis: the set from the crossings equals the scan's (same verified ends to the
// tolerance, same interval count) on random plants — B_model ≠ B, w_c off, gains near the
// Hurwitz boundary, κ over four decades — with far fewer eigenvalue solves.
// The Routh–Hurwitz test of the characteristic polynomial against the eigenvalues: it
// agrees wherever it answers, answers wherever the spectral abscissa is clear of the axis
// (here > 1e-3·‖A‖), and declines on the axis. References: companion matrices of
// (s + 1)⁶ (stable, a sextuple root) and (s − 0.1)(s + 1)⁵ (unstable), a ±i pair.
TEST(HurwitzCrossings, RouthTestAgreesWithTheEigenvalues) {
  std::mt19937 rng(1218);
  int declined = 0, total = 0;
  for (int n = 1; n <= 8; ++n)
    for (int rep = 0; rep < 40; ++rep) {
      MatrixXd A(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A(i, j) = testing::Uniform(rng, -1.0, 1.0);
      const double shift = SpectralAbscissa(A) + testing::Uniform(rng, -0.5, 0.5);
      A -= shift * MatrixXd::Identity(n, n);
      A *= std::pow(10.0, testing::Uniform(rng, -3.0, 3.0));  // scale-free
      const double alpha = SpectralAbscissa(A);
      const std::optional<bool> r = internal::RouthHurwitzStable(A);
      ++total;
      if (!r) {
        ++declined;
        EXPECT_LE(std::abs(alpha), 1e-3 * A.norm()) << n << " " << rep;
        continue;
      }
      if (std::abs(alpha) > 1e-9 * A.norm()) {
        EXPECT_EQ(*r, alpha < 0.0) << n << " " << rep;
      }
    }
  EXPECT_LE(declined, total / 20);
  auto companion = [](const std::vector<double>& c) {  // monic, c lowest degree first
    const int n = static_cast<int>(c.size());
    MatrixXd C = MatrixXd::Zero(n, n);
    for (int i = 1; i < n; ++i) C(i, i - 1) = 1.0;
    for (int i = 0; i < n; ++i) C(i, n - 1) = -c[static_cast<std::size_t>(i)];
    return C;
  };
  // (s + 1)⁶ = s⁶ + 6s⁵ + 15s⁴ + 20s³ + 15s² + 6s + 1
  EXPECT_EQ(internal::RouthHurwitzStable(companion({1, 6, 15, 20, 15, 6})), true);
  // (s − 0.1)(s + 1)⁵ = s⁶ + 4.9s⁵ + 9.5s⁴ + 9s³ + 4s² + 0.5s − 0.1
  EXPECT_EQ(internal::RouthHurwitzStable(companion({-0.1, 0.5, 4.0, 9.0, 9.5, 4.9})), false);
  MatrixXd rot(2, 2);
  rot << 0.0, 1.0, -1.0, 0.0;
  EXPECT_FALSE(internal::RouthHurwitzStable(rot).has_value());
}

TEST(ExactStability, CrossingsEqualTheScan) {
  std::mt19937 rng(1321);
  const DisturbanceCompensation modes[] = {DisturbanceCompensation::kObserver,
                                           DisturbanceCompensation::kOff};
  int multi = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Plant p = testing::RandomPlant(rng, 1);
    if (trial % 3 == 1) p.B_model(0, 0) *= testing::Uniform(rng, 0.5, 2.0);
    ScaledGains g = trial % 2 ? BandwidthGains(1, 1.0, testing::LogUniform(rng, 1e-3, 10.0))
                              : testing::RandomScaledGains(rng, 1);
    if (trial % 7 == 3) {  // K̄o = (3, 3, 8.99): near the observer's Hurwitz boundary (k1k2 = 9)
      g.k1[0] = g.k2[0] = 3.0;
      g.k3[0] = 8.99;
    }
    const DisturbanceCompensation wc = modes[trial % 2];
    LogScanOptions scan;
    scan.lo = 1e-3 / p.T[0];
    scan.hi = 1e5 / p.T[0];
    const IntervalSet fast = StableOmegaIntervals(p, g, wc, scan);
    const IntervalSet slow = StableOmegaIntervalsByScan(p, g, wc, scan);
    ASSERT_EQ(fast.intervals.size(), slow.intervals.size()) << trial;
    multi += fast.intervals.size() > 1;
    for (std::size_t k = 0; k < fast.intervals.size(); ++k) {
      const Interval &a = fast.intervals[k], &b = slow.intervals[k];
      EXPECT_EQ(a.verified, b.verified) << trial;
      // Both ends lie in verified brackets of the boundary: within their widths.
      const double tol = 1e-9 + 2.0 * std::max(a.bracket, b.bracket);
      EXPECT_NEAR(a.lo, b.lo, tol * std::max(b.lo, 1e-300)) << trial;
      ASSERT_EQ(a.hi.has_value(), b.hi.has_value()) << trial;
      if (a.hi) {
        EXPECT_NEAR(*a.hi / *b.hi, 1.0, tol) << trial;
      }
    }
    EXPECT_LT(4 * fast.evaluations, slow.evaluations) << trial;
  }
  EXPECT_GE(multi, 1);  // some plant has a stable set in pieces
}

// Four coupled axes (the most the commands take): the ω and lag sets come from the
// crossings, every interval's interior proved by them, and the ω set equals the scan's.
TEST(ExactStability, FourCoupledAxesAreDecidedByCrossings) {
  std::mt19937 rng(1322);
  int intervals = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const Plant p = testing::RandomPlant(rng, 4);
    const ScaledGains g = trial % 2 ? BandwidthGains(4, 1.0, testing::LogUniform(rng, 1e-2, 1.0))
                                    : testing::RandomScaledGains(rng, 4);
    LogScanOptions scan;
    scan.lo = 1e-3 / p.T.maxCoeff();
    scan.hi = 1e5 / p.T.minCoeff();
    const IntervalSet fast = StableOmegaIntervals(p, g, DisturbanceCompensation::kObserver, scan);
    const IntervalSet slow =
        StableOmegaIntervalsByScan(p, g, DisturbanceCompensation::kObserver, scan);
    ASSERT_EQ(fast.intervals.size(), slow.intervals.size()) << trial;
    for (std::size_t k = 0; k < fast.intervals.size(); ++k) {
      const Interval &a = fast.intervals[k], &b = slow.intervals[k];
      EXPECT_EQ(a.interior, kInteriorByCrossings) << trial;
      EXPECT_TRUE(b.interior.empty()) << trial;  // a scan proves the ends only
      const double tol = 1e-9 + 2.0 * std::max(a.bracket, b.bracket);
      ASSERT_EQ(a.hi.has_value(), b.hi.has_value()) << trial;
      if (a.hi) {
        EXPECT_NEAR(*a.hi / *b.hi, 1.0, tol) << trial;
      }
      ++intervals;
    }
    const TimeConstantLimit lag = MaxStableTimeConstant(p, g, DisturbanceCompensation::kObserver);
    for (const Interval& iv : lag.intervals.intervals) {
      EXPECT_EQ(iv.interior, kInteriorByCrossings) << trial;
      ++intervals;
    }
  }
  EXPECT_GE(intervals, 8);
}

TEST(Spectral, BalancingPreservesEigenvalues) {
  // A badly scaled similarity D A D⁻¹ of a matrix with known eigenvalues −1, −2, −3.
  MatrixXd A(3, 3);
  A << -1, 1, 0, 0, -2, 1, 0, 0, -3;
  const VectorXd d = (VectorXd(3) << 1e-6, 1.0, 1e6).finished();
  const MatrixXd B = d.asDiagonal() * A * d.cwiseInverse().asDiagonal();
  const MatrixXd Bb = Balance(B);
  EXPECT_LT(Bb.cwiseAbs().maxCoeff(), 1e3);
  const Eigen::VectorXcd ev = Eigenvalues(B);
  const Eigen::VectorXcd ref = (Eigen::VectorXcd(3) << -1.0, -2.0, -3.0).finished();
  EXPECT_LE(testing::SpectrumDistance(ev, ref), 1e-12);
  EXPECT_NEAR(SpectralAbscissa(B), -1.0, 1e-12);
  EXPECT_THROW(SpectralAbscissa(MatrixXd(2, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace adrcert

namespace adrcert {
namespace {

TEST(NumericalWarnings, NameTheFieldAndTheValue) {
  const Plant p = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  EXPECT_TRUE(NumericalWarnings(p, BandwidthGains(1, 1.0, 0.1)).empty());
  ScaledGains g = BandwidthGains(1, 1.0, 0.1);
  g.k3[0] = 9.0 / (1.0 + 1e-9);  // K̄1K̄2 − K̄3 ≈ 1e-9 K̄1K̄2
  std::vector<std::string> w = NumericalWarnings(p, g);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("gains.observer[0]: Hurwitz margin", 0), 0u) << w[0];
  g = BandwidthGains(1, 1.0, 0.1);
  g.kd[0] = 1e-8;
  w = NumericalWarnings(p, g);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("gains.controller[0]: damping", 0), 0u) << w[0];
  MatrixXd B(2, 2);
  B << 1, 0, 0, 1e-8;
  Plant q = MakePlant(B, VectorXd::Constant(2, 0.1));
  w = NumericalWarnings(q, BandwidthGains(2, 1.0, 0.1));
  ASSERT_EQ(w.size(), 1u);  // B_model = B: reported once
  EXPECT_EQ(w[0].rfind("plant.B: condition number 100000000", 0), 0u) << w[0];
  q.B_model = MatrixXd::Identity(2, 2);
  EXPECT_EQ(NumericalWarnings(q, BandwidthGains(2, 1.0, 0.1)).size(), 1u);
}

TEST(Plant, ModelMatchesUpToRepresentation) {
  Plant p = MakePlant(MatrixXd::Constant(1, 1, 0.3), VectorXd::Constant(1, 0.1));
  EXPECT_TRUE(p.model_matches());
  p.B_model(0, 0) = 0.3 * (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
  EXPECT_TRUE(p.model_matches());  // within 8ε: the same matrix up to its decimal digits
  p.B_model(0, 0) = 0.3 * (1.0 + 1e-12);
  EXPECT_FALSE(p.model_matches());
}

}  // namespace
}  // namespace adrcert
