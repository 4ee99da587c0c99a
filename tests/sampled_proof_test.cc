// The sampled loop's proofs cover the one-step map the loop really has: the enclosed
// exponential contains the exact one, and the verdicts agree with an independent 100-digit
// construction (sampled_reference.h) on a seeded campaign.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "adrcert/analysis/robust_exact.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/analysis/sampled_robust.h"
#include "adrcert/analysis/sampled_robust_certificate.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/enclosed_exp.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/taylor_box.h"
#include "adrcert/numerics/verified.h"
#include "adrcert/simulation/simulation.h"
#include "analysis/sampled_box.h"
#include "analysis/sampled_cover.h"
#include "numerics/multi_taylor.h"
#include "sampled_reference.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::F100;
using testing::Mat100;
using testing::Schur100;
using D = HurwitzVerdict::Decision;

Mat100 To100(const MatrixXd& a) {
  Mat100 m = testing::Zeros100(static_cast<int>(a.rows()), static_cast<int>(a.cols()));
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) m[i][j] = a(i, j);
  return m;
}

// Whether every entry of the 100-digit matrix lies in the box (widened by the reference's
// own rounding, `slack`, where a long 100-digit product leaves ~1e-100 in an exact zero).
bool Contains(const EnclosedMatrix& box, const Mat100& exact, double slack = 0.0) {
  for (int i = 0; i < box.rows(); ++i)
    for (int j = 0; j < box.cols(); ++j)
      if (abs(exact[i][j] - F100(box.mid(i, j))) > F100(box.rad(i, j)) + F100(slack))
        return false;
  return true;
}

TEST(EnclosedExp, RotationIsEnclosedTightly) {
  // exp([0 t; −t 0]) = [cos t, sin t; −sin t, cos t].
  for (const double t : {1e-8, 0.3, 2.0, 40.0}) {
    MatrixXd X(2, 2);
    X << 0, t, -t, 0;
    const EnclosedMatrix E = EnclosedExp(X);
    Mat100 exact = testing::Zeros100(2, 2);
    exact[0][0] = exact[1][1] = cos(F100(t));
    exact[0][1] = sin(F100(t));
    exact[1][0] = -sin(F100(t));
    EXPECT_TRUE(Contains(E, exact)) << t;
    EXPECT_LT(E.max_radius(), 1e-14) << t;
  }
}

TEST(EnclosedExp, UnbalancedObserverMatrixIsEnclosedEntryByEntry) {
  // The Van Loan matrix of a fast observer: entries from h to K3·h (ω³h). A plain Padé in
  // double loses the small entries; the box must contain the 100-digit exponential and be
  // narrow relative to each entry.
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> lw(-1.0, 6.0), lwh(-3.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double w = std::pow(10.0, lw(rng)), h = std::pow(10.0, lwh(rng)) / w;
    MatrixXd M = MatrixXd::Zero(5, 5);
    M.topLeftCorner(3, 3) << -3 * w, 1, 0, -3 * w * w, 0, 1, -w * w * w, 0, 0;
    M.col(3).head(3) << 3 * w, 3 * w * w, w * w * w;
    M(1, 4) = 1.0;
    M *= h;
    const EnclosedMatrix E = EnclosedExp(M);
    ASSERT_TRUE(Contains(E, testing::Exp100(To100(M)))) << "w = " << w << " h = " << h;
    // With an input box (the rounding of forming K·h): the exponential of a matrix one ulp
    // away in every entry lies in it too.
    const MatrixXd rad = RoundingGamma(2.0) * M.cwiseAbs();
    MatrixXd M1 = M;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        if (M(i, j) != 0.0) M1(i, j) = std::nextafter(M(i, j), (i + j) % 2 ? 1e300 : -1e300);
    ASSERT_TRUE(Contains(EnclosedExp(M, rad), testing::Exp100(To100(M1))))
        << "w = " << w << " h = " << h;
    // In double arithmetic (the Taylor models' cheaper exponentials) the box still holds it.
    ASSERT_TRUE(Contains(EnclosedExp(M, rad, ExpPrecision::kDouble), testing::Exp100(To100(M1))))
        << "double: w = " << w << " h = " << h;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        if (E.mid(i, j) != 0.0) {
          EXPECT_LT(E.rad(i, j), 1e-9 * std::abs(E.mid(i, j)) + 1e-300);
        }
    ++checked;
  }
  EXPECT_EQ(checked, 60);
}

// A reproducer found by a 50-digit campaign: ZOH observer with a one-sample delay at ωh = 2.2; the truth is
// ρ = 1.3188 (100-digit Schur–Cohn: unstable), which an unbalanced Padé exponential had
// turned into a proved ρ = 0.9994.
TEST(SampledProof, ZohReproducerIsProvedUnstable) {
  const Plant p = MakePlant(MatrixXd::Constant(1, 1, 0.0169020849128291),
                            VectorXd::Constant(1, 3.82619081502882e-06));
  ScaledGains sg = BandwidthGains(1, 119751.96730508575, 0.03816969869763474);
  const PhysicalGains g = ToPhysical(sg);
  const SampledLoop loop{1.0 / 54010.249542080994, ObserverDiscretization::kZeroOrderHold, true};
  const SampledStability st =
      AnalyzeSampledStability(p, g, DisturbanceCompensation::kObserver, loop);
  EXPECT_EQ(st.verdict, D::kUnstable);
  EXPECT_NEAR(st.spectral_radius, 1.3188, 5e-4);
  testing::Sampled100Case c{p.B,  p.B_model, p.T,         g.Kp,    g.Kd, g.K1, g.K2,
                            g.K3, true,      loop.period, true,    true, {},   {},
                            {},   {},        {},          F100(0), {}};
  EXPECT_EQ(testing::DecideSampled100(c), Schur100::kUnstable);
  EXPECT_FALSE(SolveSteinCertificate(EnclosedSampledLoopMatrix(
                                         p, g, DisturbanceCompensation::kObserver, loop))
                   .certified);
}

struct CampaignCase {
  Plant plant;
  PhysicalGains gains;
  DisturbanceCompensation wc;
  SampledLoop loop;
  ScaledGains scaled;  ///< the gains as scaled ones (BandwidthGains): gains = ToPhysical(scaled).
};

testing::Sampled100Case Reference(const CampaignCase& k) {
  return {k.plant.B,
          k.plant.B_model,
          k.plant.T,
          k.gains.Kp,
          k.gains.Kd,
          k.gains.K1,
          k.gains.K2,
          k.gains.K3,
          k.wc == DisturbanceCompensation::kObserver,
          k.loop.period,
          k.loop.observer == ObserverDiscretization::kZeroOrderHold,
          k.loop.delay,
          {},
          {},
          {},
          {},
          {},
          F100(0),
          {}};
}

// A random case: 1 or 2 axes (coupled), B_model ≠ B on a share, lags and ωh over decades.
CampaignCase RandomCase(std::mt19937& rng, double omega_h) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = u(rng) < 0.7 ? 1 : 2;
  MatrixXd B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      B(i, j) = (i == j ? 1.0 : 0.3 * (2 * u(rng) - 1)) * std::pow(10.0, 4 * u(rng) - 2);
  const double w = std::pow(10.0, 8 * u(rng) - 1), h = omega_h / w;
  VectorXd T(n);
  for (int i = 0; i < n; ++i) T[i] = h * std::pow(10.0, 4 * u(rng) - 2);
  Plant p = MakePlant(B, T);
  if (u(rng) < 0.3) p.B_model = B * (0.7 + 0.6 * u(rng));
  const ScaledGains sg = BandwidthGains(n, w, std::pow(10.0, -2 + 2 * u(rng)));
  const PhysicalGains g = ToPhysical(sg);
  const auto obs =
      u(rng) < 0.6 ? ObserverDiscretization::kZeroOrderHold : ObserverDiscretization::kForwardEuler;
  return {p, g, DisturbanceCompensation::kObserver, SampledLoop{h, obs, u(rng) < 0.5}, sg};
}

// The reference at the real ω (the gains K̄_i ω^i, K̄p (κω)², K̄d κω in 100 digits, with no
// rounding of ToPhysical) or at the real period h.
testing::Sampled100Case ReferenceAtOmega(const CampaignCase& k, const F100& w) {
  testing::Sampled100Case c = Reference(k);
  const ScaledGains& g = k.scaled;
  const F100 cw = F100(g.kappa) * w;
  for (int i = 0; i < k.plant.n(); ++i) {
    c.K1_exact.push_back(F100(g.k1[i]) * w);
    c.K2_exact.push_back(F100(g.k2[i]) * w * w);
    c.K3_exact.push_back(F100(g.k3[i]) * w * w * w);
    c.Kp_exact.push_back(F100(g.kp[i]) * cw * cw);
    c.Kd_exact.push_back(F100(g.kd[i]) * cw);
  }
  return c;
}

// Whether the 100-digit A at t lies in the model's c0 + t c1 + t² c2.
bool ModelContains(const TaylorBox& F, const F100& t, const Mat100& exact, double slack) {
  for (int i = 0; i < F.rows(); ++i)
    for (int j = 0; j < F.cols(); ++j) {
      const F100 mid = F100(F.c0.mid(i, j)) + t * F100(F.c1.mid(i, j)) +
                       t * t * F100(F.c2.mid(i, j));
      const F100 rad = F100(F.c0.rad(i, j)) + abs(t) * F100(F.c1.rad(i, j)) +
                       t * t * F100(F.c2.rad(i, j));
      if (abs(exact[i][j] - mid) > rad + F100(slack)) return false;
    }
  return true;
}

// ≥ 500 sampled cases, ωh from 1e-3 to 10: every proved verdict agrees with the 100-digit
// truth, and most are decided.
TEST(SampledProof, CampaignAgreesWithHundredDigitTruth) {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> lwh(-3.0, 1.0);
  int cases = 0, decided = 0, far = 0, far_decided = 0, wrong = 0;
  for (int trial = 0; trial < 520; ++trial) {
    const CampaignCase k = RandomCase(rng, std::pow(10.0, lwh(rng)));
    const SampledStability st = AnalyzeSampledStability(k.plant, k.gains, k.wc, k.loop);
    const Schur100 truth = testing::DecideSampled100(Reference(k));
    ++cases;
    if (st.verdict != D::kUndecided) {
      ++decided;
      if (truth == Schur100::kUndecided ||
          (st.verdict == D::kStable) != (truth == Schur100::kStable)) {
        ++wrong;
        ADD_FAILURE() << "trial " << trial << ": proved " << ToString(st.verdict)
                      << ", rho = " << st.spectral_radius << ", h = " << k.loop.period;
      }
    }
    if (std::abs(st.spectral_radius - 1.0) > 1e-8) {
      ++far;
      if (st.verdict != D::kUndecided) ++far_decided;
    }
  }
  std::printf("[sampled campaign] %d cases, %d decided (%.1f %%), %d of %d away from |rho| = 1 "
              "decided (%.1f %%), %d wrong\n",
              cases, decided, 100.0 * decided / cases, far_decided, far,
              100.0 * far_decided / std::max(far, 1), wrong);
  EXPECT_GE(cases, 500);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(far_decided, 0.9 * far);
}

// The ends of the reported sampled ω intervals: each reported end is proved stable and its
// outside point proved unstable, and the 100-digit truth agrees at both.
TEST(SampledProof, IntervalEndsAgreeWithHundredDigitTruth) {
  std::mt19937 rng(34);
  int ends = 0;
  for (int trial = 0; trial < 12; ++trial) {
    CampaignCase k = RandomCase(rng, 1.0);
    const double kappa = 0.05 + 0.2 * (trial % 3);
    const ScaledGains sg = BandwidthGains(k.plant.n(), 1.0, kappa);
    LogScanOptions scan;
    scan.lo = 1e-2 / k.loop.period;
    scan.hi = 1e2 / k.loop.period;
    scan.points_per_decade = 20;
    scan.relative_tolerance = 1e-6;
    const IntervalSet set = SampledStableOmegaIntervals(k.plant, sg, k.wc, k.loop, scan);
    for (const Interval& iv : set.intervals) {
      if (!iv.verified) continue;
      const auto check = [&](double w, Schur100 expected) {
        ScaledGains g = sg;
        g.omega = w;
        k.gains = ToPhysical(g);
        EXPECT_EQ(testing::DecideSampled100(Reference(k)), expected) << "omega = " << w;
        ++ends;
      };
      if (iv.hi && iv.hi_outside) {
        check(*iv.hi, Schur100::kStable);
        check(*iv.hi_outside, Schur100::kUnstable);
      }
      if (!iv.lo_at_range_start && iv.lo_outside) {
        check(iv.lo, Schur100::kStable);
        check(*iv.lo_outside, Schur100::kUnstable);
      }
    }
  }
  EXPECT_GE(ends, 12);
}

// A box over a range of gains and periods (SampledLoopRange) contains the exact one-step
// map of every loop in the range: the 100-digit A_d at the range's ends and at points
// inside lies in it, for ZOH and Euler, with and without the delay.
TEST(SampledProof, RangeBoxContainsEveryLoopOfTheRange) {
  std::mt19937 rng(35);
  std::uniform_real_distribution<double> u(0.0, 1.0), lwh(-3.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const CampaignCase k = RandomCase(rng, std::pow(10.0, lwh(rng)));
    const double dg = std::pow(10.0, -6 + 4 * u(rng)), dh = trial % 2 ? 1e-4 : 0.0;
    SampledLoopRange range;
    range.gains_rad = k.gains;
    range.period_rad = dh * k.loop.period;
    for (Eigen::VectorXd* v : {&range.gains_rad.Kp, &range.gains_rad.Kd, &range.gains_rad.K1,
                               &range.gains_rad.K2, &range.gains_rad.K3})
      *v = dg * v->cwiseAbs();
    const EnclosedMatrix box = EnclosedSampledLoopMatrix(k.plant, k.gains, k.wc, k.loop, range);
    // t = ±1 less a hair: the point, rounded to double, stays inside the range.
    for (const double t : {-1.0 + 1e-9, -0.37, 0.0, 0.81, 1.0 - 1e-9}) {
      CampaignCase at = k;
      for (auto [g, r] : {std::pair{&at.gains.Kp, &range.gains_rad.Kp},
                          {&at.gains.Kd, &range.gains_rad.Kd}, {&at.gains.K1, &range.gains_rad.K1},
                          {&at.gains.K2, &range.gains_rad.K2}, {&at.gains.K3, &range.gains_rad.K3}})
        *g += t * *r;
      at.loop.period += -t * range.period_rad;
      const Mat100 exact = testing::SampledMatrix100(Reference(at));
      ASSERT_TRUE(Contains(box, exact, 1e-90 * box.mid.cwiseAbs().maxCoeff()))
          << "trial " << trial << ", t = " << t;
      ++checked;
    }
    // The box is first-order tight entry by entry: the radius of an entry that the range
    // moves at all stays within a modest factor of the relative range (no normwise spread
    // onto the small entries).
    const EnclosedMatrix point = EnclosedSampledLoopMatrix(k.plant, k.gains, k.wc, k.loop);
    for (Eigen::Index i = 0; i < box.rows(); ++i)
      for (Eigen::Index j = 0; j < box.cols(); ++j)
        if (point.mid(i, j) != 0.0) {
          EXPECT_LT(box.rad(i, j), 1e4 * std::max(dg, dh) * std::abs(point.mid(i, j)) +
                                       1e-12 * box.mid.cwiseAbs().maxCoeff())
              << "trial " << trial << " entry " << i << "," << j;
        }
  }
  EXPECT_EQ(checked, 24 * 5);
}

// The Taylor models of A_d over a cell (SampledLoopOmegaModel, SampledLoopPeriodModel)
// contain the 100-digit one-step map at every real point of the cell: the loop at
// ω = c + t·w with the exact gains K̄_i ω^i (no double holds them), and at h = c + t·w; ZOH
// and Euler, with and without the delay, cells from 1e-6 to 0.3 of their centre.
TEST(SampledProof, TaylorModelsContainEveryLoopOfTheCell) {
  std::mt19937 rng(36);
  std::uniform_real_distribution<double> u(0.0, 1.0), lwh(-3.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const CampaignCase k = RandomCase(rng, std::pow(10.0, lwh(rng)));
    const double rel = std::pow(10.0, -6 + 5.5 * u(rng));
    const bool omega = trial % 2 == 0;
    const double centre = omega ? k.scaled.omega : k.loop.period;
    const SampledCell cell{centre, rel * centre};
    const TaylorBox F = omega ? SampledLoopOmegaModel(k.plant, k.scaled, k.wc, k.loop, cell)
                              : SampledLoopPeriodModel(k.plant, k.gains, k.wc, k.loop, cell);
    for (const double t : {-1.0, -0.37, 0.0, 0.81, 1.0}) {
      const F100 x = F100(cell.center) + F100(t) * F100(cell.half_width);
      testing::Sampled100Case c = Reference(k);
      if (omega) {
        c = ReferenceAtOmega(k, x);
      } else {
        c.h_exact = x;
      }
      const Mat100 exact = testing::SampledMatrix100(c);
      ASSERT_TRUE(ModelContains(F, F100(t), exact, 1e-90 * F.c0.mid.cwiseAbs().maxCoeff()))
          << "trial " << trial << (omega ? " (omega" : " (period") << " cell, rel " << rel
          << "), t = " << t;
      ++checked;
    }
    // The point model (half_width 0) is the enclosed point: it holds the loop there.
    const TaylorBox P = omega ? SampledLoopOmegaModel(k.plant, k.scaled, k.wc, k.loop,
                                                      SampledCell{centre, 0.0})
                              : SampledLoopPeriodModel(k.plant, k.gains, k.wc, k.loop,
                                                       SampledCell{centre, 0.0});
    testing::Sampled100Case c = Reference(k);
    if (omega) c = ReferenceAtOmega(k, F100(centre));
    EXPECT_TRUE(Contains(P.c0, testing::SampledMatrix100(c),
                         1e-90 * P.c0.mid.cwiseAbs().maxCoeff()))
        << "trial " << trial;
  }
  EXPECT_EQ(checked, 24 * 5);
}

// Every interval whose interior the covering proves (kInteriorByGuardian) is stable at
// 100 digits at points spread over the proved part and next to both its ends; ω sets and
// period sets, ZOH and Euler, delay on and off, 1 and 2 axes, ωh from 1e-3 to 10.
TEST(SampledProof, CoveredIntervalsHoldAtHundredDigits) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> lwh(-3.0, 1.0);
  int intervals = 0, covered = 0, whole = 0, points = 0, wrong = 0;
  double proved_log = 0.0, total_log = 0.0;
  for (int trial = 0; trial < 32; ++trial) {
    const CampaignCase k = RandomCase(rng, std::pow(10.0, lwh(rng)));
    const bool omega = trial % 2 == 0;
    IntervalSet set;
    if (omega) {
      LogScanOptions scan;
      scan.lo = 1e-2 / k.loop.period;
      scan.hi = 1e2 / k.loop.period;
      scan.points_per_decade = 20;
      scan.relative_tolerance = 1e-8;
      set = SampledStableOmegaIntervals(k.plant, k.scaled, k.wc, k.loop, scan);
    } else {
      set = MaxStableSamplePeriod(k.plant, k.gains, k.wc, k.loop.observer, k.loop.delay)
                .intervals;
    }
    for (const Interval& iv : set.intervals) {
      if (!iv.verified) continue;
      ++intervals;
      const double top = iv.hi.value_or(set.range_hi);
      total_log += std::log(top / iv.lo);
      if (iv.interior != kInteriorByGuardian) continue;
      ++covered;
      const double from = std::max(iv.lo, iv.interior_from);
      if (from <= iv.lo) ++whole;
      proved_log += std::log(top / from);
      std::vector<double> xs = {from, from * (1 + 1e-9), top * (1 - 1e-9), top};
      for (int q = 1; q <= 6; ++q) xs.push_back(from * std::pow(top / from, q / 7.0));
      for (const double x : xs) {
        testing::Sampled100Case c = Reference(k);
        if (omega) {
          c = ReferenceAtOmega(k, F100(x));
        } else {
          c.h_exact = F100(x);
        }
        ++points;
        if (testing::DecideSampled100(c) != Schur100::kStable) {
          ++wrong;
          ADD_FAILURE() << "trial " << trial << (omega ? ": omega = " : ": h = ") << x
                        << " inside the proved [" << from << ", " << top << "]";
        }
      }
    }
  }
  std::printf("[sampled covering] %d intervals, %d covered (%d whole), %.1f %% of their log "
              "length proved; %d points at 100 digits, %d wrong\n",
              intervals, covered, whole, 100.0 * proved_log / std::max(total_log, 1e-300),
              points, wrong);
  EXPECT_GE(intervals, 24);
  EXPECT_GE(covered, 16);
  EXPECT_GE(points, 160);
  EXPECT_EQ(wrong, 0);
}

// ---- The uncertain sampled loop (sampled_robust.h): a box of gains B = s·B_ref and lags.

// A box around a random case: lags T(1 ± δ), or [0, f·T] on every third trial (the lag may
// vanish), and one scale s ∈ [1 − ε, 1 + ε] of B.
struct BoxCase {
  CampaignCase k;
  RobustBox box;
};

BoxCase RandomBox(std::mt19937& rng, int trial, double omega_h) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BoxCase b{RandomCase(rng, omega_h), {}};
  const int n = b.k.plant.n();
  const double delta = std::pow(10.0, -5 + 4.5 * u(rng)), eps = std::pow(10.0, -5 + 4.3 * u(rng));
  b.box.B_ref = b.k.plant.B;
  b.box.B_model = b.k.plant.B_model;
  b.box.s_lo = VectorXd::Constant(n, 1.0 - eps);
  b.box.s_hi = VectorXd::Constant(n, 1.0 + eps);
  b.box.s_common = true;
  b.box.T_lo = trial % 3 == 0 ? VectorXd::Zero(n) : VectorXd(b.k.plant.T * (1.0 - delta));
  b.box.T_hi = b.k.plant.T * (trial % 3 == 0 ? 1.0 + 3.0 * u(rng) : 1.0 + delta);
  b.box.w_c = b.k.wc;
  return b;
}

// The case at the box point (s, T): T = 0 stands for the limit, a lag of 1e-9 of the period.
testing::Sampled100Case ReferenceAt(const BoxCase& b, double s, const VectorXd& T) {
  CampaignCase at = b.k;
  at.plant.B = s * b.box.B_ref;
  at.plant.T = T.cwiseMax(1e-9 * b.k.loop.period);
  return Reference(at);
}

void AddFriction(std::mt19937& rng, int trial, BoxCase& b);
testing::Sampled100Case ReferenceWithFriction(const BoxCase& b, double s, const VectorXd& T,
                                              const VectorXd& friction);

// The enclosure over a box of lags and B (and, with `friction`, of plant friction slopes)
// contains the 100-digit A_d at points of it, corners included; lag ranges from 0 included
// without friction.
void ExpectBoxEnclosureContainsTheLoops(unsigned seed, bool friction) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> lwh(-3.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    BoxCase b = RandomBox(rng, trial, std::pow(10.0, lwh(rng)));
    if (friction) AddFriction(rng, trial, b);
    const int n = b.k.plant.n();
    SampledLoopRange range;
    range.T_lo = b.box.T_lo;
    range.T_hi = b.box.T_hi;
    if (friction) {
      range.friction_lo = b.box.friction_lo;
      range.friction_hi = b.box.friction_hi;
    }
    const double eps = b.box.s_hi[0] - 1.0;
    range.B_rad = (eps * (1.0 + 1e-15)) * b.box.B_ref.cwiseAbs();
    Plant mid = b.k.plant;
    mid.T = 0.5 * (range.T_lo + range.T_hi);
    const EnclosedMatrix box = EnclosedSampledLoopMatrix(mid, b.k.gains, b.k.wc, b.k.loop, range);
    for (const double t : {-1.0, -0.37, 0.0, 0.81, 1.0}) {
      VectorXd T(n), f = VectorXd::Zero(n);
      for (int i = 0; i < n; ++i) {
        T[i] = mid.T[i] + t * 0.5 * (range.T_hi[i] - range.T_lo[i]) * (1.0 - 1e-12);
        if (friction)
          f[i] = range.friction_lo[i] +
                 0.5 * (1.0 - t) * (range.friction_hi[i] - range.friction_lo[i]);
      }
      const Mat100 exact =
          testing::SampledMatrix100(friction ? ReferenceWithFriction(b, 1.0 + t * eps, T, f)
                                             : ReferenceAt(b, 1.0 + t * eps, T));
      ASSERT_TRUE(Contains(box, exact, 1e-90 * box.mid.cwiseAbs().maxCoeff()))
          << "trial " << trial << ", t = " << t;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 24 * 5);
}

TEST(SampledRobust, BoxEnclosureContainsEveryLoopOfTheBox) {
  ExpectBoxEnclosureContainsTheLoops(37, false);
}

TEST(SampledRobust, FrictionEnclosureContainsEveryLoopOfTheBox) {
  ExpectBoxEnclosureContainsTheLoops(53, true);
}

// The cell's model in its parameters (SampledLoopBoxModel: B's scale and each lag) contains
// the 100-digit A_d at every point of the cell, t in [−1, 1]^p: c0 + Σ t_j c1_j + R.
TEST(SampledRobust, BoxModelContainsEveryLoopOfTheCell) {
  std::mt19937 rng(40);
  std::uniform_real_distribution<double> u(0.0, 1.0), lwh(-3.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    BoxCase b = RandomBox(rng, trial, std::pow(10.0, lwh(rng)));
    const int n = b.k.plant.n();
    if (trial % 4 == 0) {  // lags from 0 below h/16: the model linear in T
      b.box.T_lo.setZero();
      b.box.T_hi.setConstant(b.k.loop.period / 20.0);
    }
    const internal::SampledBoxCell cell{b.box.B_ref, b.box.B_model, b.box.s_lo, b.box.s_hi,
                                        true, b.box.T_lo, b.box.T_hi};
    const MultiTaylor F = internal::SampledLoopBoxModel(cell, b.k.gains, b.k.wc, b.k.loop);
    const double sc = 0.5 * (b.box.s_lo[0] + b.box.s_hi[0]), sr = b.box.s_hi[0] - sc;
    for (int p = 0; p < 5; ++p) {
      // The point at t: s = sc + t_0 sr; T_i = 1/(τc + t_i ρ) (the lag's own coordinate is
      // τ = 1/T) or, for a range from 0, any T of it.
      std::vector<double> t(static_cast<std::size_t>(1 + n));
      for (double& x : t) x = p == 0 ? -1.0 : p == 1 ? 1.0 : 2 * u(rng) - 1;
      VectorXd T(n);
      for (int i = 0; i < n; ++i) {
        const double lo = b.box.T_lo[i], hi = b.box.T_hi[i];
        if (lo == 0.0) {
          T[i] = hi * 0.5 * (1 + t[1 + i] * (1 - 1e-6));  // above ReferenceAt's floor
          // Above h/16 the closed form is one box (no linear term); below, linear in T.
          if (hi > b.k.loop.period / 16.0) t[1 + i] = 0.0;
        } else {
          const double tc = 0.5 * (1 / hi + 1 / lo), rho = 0.5 * (1 / lo - 1 / hi);
          t[1 + i] *= 1 - 1e-9;
          T[i] = 1.0 / (tc + t[1 + i] * rho);
          // F's t for this T, as the model parametrizes it (its own rounded τc, ρ).
        }
      }
      t[0] *= 1 - 1e-9;
      const double s = sc + t[0] * sr;
      const Mat100 exact = testing::SampledMatrix100(ReferenceAt(b, s, T));
      // Evaluate the model at the model's own t: τc, ρ as LagAxisModel computes them.
      EnclosedMatrix at = F.c0;
      for (std::size_t j = 0; j < F.c1.size(); ++j) {
        double tj = t[j];
        if (j >= 1) {
          const int i = static_cast<int>(j) - 1;
          const double lo = b.box.T_lo[i], hi = b.box.T_hi[i];
          if (lo == 0.0 && hi <= b.k.loop.period / 16.0) {
            tj = (T[i] - 0.5 * hi) / (0.5 * hi);
          } else if (lo > 0.0 && lo < hi) {
            const double g = RoundingGamma(1.0);
            const double tl = (1.0 / hi) * (1.0 - 2.0 * g), th = (1.0 / lo) * (1.0 + 2.0 * g);
            const double c = 0.5 * (tl + th), r = std::max(th - c, c - tl) * (1.0 + 4.0 * g);
            tj = (1.0 / T[i] - c) / r;
          }
        } else {
          const double r = std::max(b.box.s_hi[0] - sc, sc - b.box.s_lo[0]) * (1.0 + 4.0 * RoundingGamma(1.0));
          tj = (s - sc) / r;
        }
        at.mid += tj * F.c1[j].mid;
        at.rad += std::abs(tj) * F.c1[j].rad;
      }
      // The test's own t carries a rounding of ~1e-16 relative: slack on the linear terms.
      at.rad += F.R.rad;
      for (const EnclosedMatrix& c : F.c1) at.rad += 1e-13 * c.mid.cwiseAbs();
      ASSERT_TRUE(Contains(at, exact, 1e-90)) << "trial " << trial << ", point " << p;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 24 * 5);
}

// The box of one plant: the case's own B and lags.
RobustBox ZeroWidthBox(const CampaignCase& k) {
  RobustBox box;
  box.B_ref = k.plant.B;
  box.B_model = k.plant.B_model;
  box.s_lo = box.s_hi = VectorXd::Ones(k.plant.n());
  box.T_lo = box.T_hi = k.plant.T;
  box.w_c = k.wc;
  return box;
}

// A box of zero width is the nominal sampled loop: the covering never contradicts the
// nominal verdict, and decides as it does on most cases.
TEST(SampledRobust, ZeroWidthBoxIsTheNominalLoop) {
  std::mt19937 rng(38);
  std::uniform_real_distribution<double> lwh(-3.0, 1.0);
  int checked = 0, agree = 0;
  for (int trial = 0; trial < 60; ++trial) {
    CampaignCase k = RandomCase(rng, std::pow(10.0, lwh(rng)));
    const RobustBox box = ZeroWidthBox(k);
    const SampledRobustExact r = AnalyzeSampledRobustExact(box, k.gains, k.loop);
    const D nominal = AnalyzeSampledStability(k.plant, k.gains, k.wc, k.loop).verdict;
    if (r.outcome.proved()) {
      EXPECT_NE(nominal, D::kUnstable) << "trial " << trial;
    }
    if (r.outcome.refuted()) {
      EXPECT_NE(nominal, D::kStable) << "trial " << trial;
    }
    agree += (r.outcome.proved() && nominal == D::kStable) ||
             (r.outcome.refuted() && nominal == D::kUnstable) ||
             (r.outcome.verdict == Verdict::kUndecided && nominal == D::kUndecided);
    ++checked;
  }
  EXPECT_EQ(checked, 60);
  EXPECT_GE(agree, 54);
}

// ≥ 200 boxes, some across the stability edge: every proved box is Schur at 100 digits at
// its corners and random points, every refuting point is not Schur at 100 digits.
TEST(SampledRobust, CampaignAgreesWithHundredDigitTruth) {
  std::mt19937 rng(39);
  std::uniform_real_distribution<double> u(0.0, 1.0), lwh(-3.0, 1.0);
  int boxes = 0, proved = 0, refuted = 0, wrong = 0, points = 0;
  SampledRobustOptions opt;
  opt.max_cells = 96;
  for (int trial = 0; boxes < 210; ++trial) {
    BoxCase b = RandomBox(rng, trial, std::pow(10.0, lwh(rng)));
    const int n = b.k.plant.n();
    // A third of the boxes reach up to three times the lag: across the stability edge on
    // many, often with a narrow unstable band at the top of the box.
    if (trial % 3 == 1) b.box.T_hi = b.k.plant.T * (1.0 + 2.0 * u(rng));
    const SampledRobustExact r = AnalyzeSampledRobustExact(b.box, b.k.gains, b.k.loop, opt);
    ++boxes;
    if (r.outcome.proved()) {
      ++proved;
      for (int p = 0; p < 6; ++p) {
        VectorXd T(n);
        for (int i = 0; i < n; ++i) {
          const double t = p < 2 ? p : u(rng);
          T[i] = b.box.T_lo[i] + t * (b.box.T_hi[i] - b.box.T_lo[i]);
        }
        const double s = b.box.s_lo[0] + (p % 2 ? 1.0 : u(rng)) * (b.box.s_hi[0] - b.box.s_lo[0]);
        const Schur100 d = testing::DecideSampled100(ReferenceAt(b, s, T));
        ++points;
        if (d == Schur100::kUnstable) {
          ++wrong;
          ADD_FAILURE() << "trial " << trial << ": proved box has an unstable point";
        }
      }
    } else if (r.outcome.refuted()) {
      ++refuted;
      const Schur100 d = testing::DecideSampled100(ReferenceAt(b, r.worst_s[0], r.worst_T));
      ++points;
      if (d == Schur100::kStable) {
        ++wrong;
        ADD_FAILURE() << "trial " << trial << ": refuting point is stable at 100 digits";
      }
    }
  }
  std::printf("[sampled robust] %d boxes: %d proved, %d refuted, %d undecided (decided share "
              "%.2f); %d points checked at 100 digits, %d wrong\n",
              boxes, proved, refuted, boxes - proved - refuted,
              double(proved + refuted) / boxes, points, wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(boxes, 200);
  EXPECT_GE(proved + refuted, boxes / 2);
  EXPECT_GE(proved, 40);
  EXPECT_GE(refuted, 20);
}

// ---- A plant friction slope in the box: x2' = B u − δ x2 between samples.

// A random friction range: [0, d/h] (adrcert's sign) or, on a third, [−d/h, 0] (the paper's
// printed sign), d = δh from 1e-4 to 0.1; the lags kept away from 0.
void AddFriction(std::mt19937& rng, int trial, BoxCase& b) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = b.k.plant.n();
  const double d = std::pow(10.0, -4.0 + 3.0 * u(rng)) / b.k.loop.period;
  b.box.friction_lo = trial % 3 == 2 ? VectorXd::Constant(n, -d) : VectorXd::Zero(n);
  b.box.friction_hi = trial % 3 == 2 ? VectorXd::Zero(n) : VectorXd::Constant(n, d);
  b.box.compensation_lo = b.box.compensation_hi = VectorXd::Zero(n);
  if ((b.box.T_lo.array() == 0.0).any()) b.box.T_lo = 0.5 * b.k.plant.T;
}

testing::Sampled100Case ReferenceWithFriction(const BoxCase& b, double s, const VectorXd& T,
                                              const VectorXd& friction) {
  testing::Sampled100Case c = ReferenceAt(b, s, T);
  c.friction = friction;
  return c;
}

// The cell's model with a friction range (the whole plant's Van Loan model in s, τ = 1/T and
// δ) contains the 100-digit A_d at points of the cell, corners included: c0 + Σ t_j c1_j + R
// at the point's own t.
TEST(SampledRobust, FrictionModelContainsEveryLoopOfTheCell) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> u(0.0, 1.0), lwh(-3.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    BoxCase b = RandomBox(rng, trial, std::pow(10.0, lwh(rng)));
    AddFriction(rng, trial, b);
    const int n = b.k.plant.n();
    const internal::SampledBoxProblem P{b.box, b.k.gains, b.k.loop, n, {}};
    const internal::ParameterCell cell = internal::WholeCell(P);
    const MultiTaylor F = internal::CellModel(P, cell);
    const double g = RoundingGamma(1.0);
    for (int p = 0; p < 5; ++p) {
      std::vector<double> t(static_cast<std::size_t>(1 + 2 * n));
      for (double& x : t) x = (p == 0 ? -1.0 : p == 1 ? 1.0 : 2 * u(rng) - 1) * (1 - 1e-9);
      // The point at t, as the model parametrizes its coordinates (each radius rounded up).
      const double sc = 0.5 * (b.box.s_lo[0] + b.box.s_hi[0]);
      const double s = sc + t[0] * (b.box.s_hi[0] - sc) * (1.0 + 4.0 * g);
      VectorXd T(n), f(n);
      for (int i = 0; i < n; ++i) {
        const double tl = (1.0 / b.box.T_hi[i]) * (1.0 - 2.0 * g),
                     th = (1.0 / b.box.T_lo[i]) * (1.0 + 2.0 * g);
        const double tc = 0.5 * (tl + th), tr = std::max(th - tc, tc - tl) * (1.0 + 4.0 * g);
        T[i] = 1.0 / (tc + t[1 + i] * tr * (1 - 1e-9));
        const double fm = 0.5 * (b.box.friction_lo[i] + b.box.friction_hi[i]);
        const double fr =
            std::max(b.box.friction_hi[i] - fm, fm - b.box.friction_lo[i]) * (1.0 + 4.0 * g);
        f[i] = fm + t[1 + n + i] * fr;
      }
      const Mat100 exact = testing::SampledMatrix100(ReferenceWithFriction(b, s, T, f));
      EnclosedMatrix at = F.c0;
      for (std::size_t j = 0; j < F.c1.size(); ++j) {
        at.mid += t[j] * F.c1[j].mid;
        at.rad += std::abs(t[j]) * F.c1[j].rad + 1e-12 * F.c1[j].mid.cwiseAbs();
      }
      at.rad += F.R.rad;
      ASSERT_TRUE(Contains(at, exact, 1e-90)) << "trial " << trial << ", point " << p;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 24 * 5);
}

// The verdict with a friction range against the 100-digit Schur–Cohn test: every point
// checked of a proved box is Schur, every refuting point is not. A box whose lag range
// starts at 0 is not applicable with friction; the certificate is not applicable with it.
TEST(SampledRobust, FrictionBoxesAgreeWithHundredDigitTruth) {
  std::mt19937 rng(59);
  std::uniform_real_distribution<double> u(0.0, 1.0), lwh(-3.0, 1.0);
  int boxes = 0, proved = 0, refuted = 0, wrong = 0, points = 0;
  SampledRobustOptions opt;
  opt.max_cells = 96;
  for (int trial = 0; boxes < 120; ++trial) {
    BoxCase b = RandomBox(rng, trial, std::pow(10.0, lwh(rng)));
    AddFriction(rng, trial, b);
    const int n = b.k.plant.n();
    if (trial % 4 == 1) b.box.T_hi = b.k.plant.T * (1.0 + 2.0 * u(rng));
    const SampledRobustExact r = AnalyzeSampledRobustExact(b.box, b.k.gains, b.k.loop, opt);
    ++boxes;
    ASSERT_NE(r.outcome.verdict, Verdict::kNotApplicable) << r.note;
    if (r.outcome.proved()) {
      ++proved;
      for (int p = 0; p < 6; ++p) {
        VectorXd T(n), f(n);
        for (int i = 0; i < n; ++i) {
          const double t = p < 2 ? p : u(rng), tf = p < 2 ? 1 - p : u(rng);
          T[i] = b.box.T_lo[i] + t * (b.box.T_hi[i] - b.box.T_lo[i]);
          f[i] = b.box.friction_lo[i] + tf * (b.box.friction_hi[i] - b.box.friction_lo[i]);
        }
        const double s = b.box.s_lo[0] + (p % 2 ? 1.0 : u(rng)) * (b.box.s_hi[0] - b.box.s_lo[0]);
        ++points;
        if (testing::DecideSampled100(ReferenceWithFriction(b, s, T, f)) == Schur100::kUnstable) {
          ++wrong;
          ADD_FAILURE() << "trial " << trial << ": proved box has an unstable point";
        }
      }
    } else if (r.outcome.refuted()) {
      ++refuted;
      ASSERT_EQ(r.worst_friction.size(), n);
      ++points;
      if (testing::DecideSampled100(ReferenceWithFriction(b, r.worst_s[0], r.worst_T,
                                                          r.worst_friction)) == Schur100::kStable) {
        ++wrong;
        ADD_FAILURE() << "trial " << trial << ": refuting point is stable at 100 digits";
      }
    }
  }
  std::printf(
      "[sampled robust, friction] %d boxes: %d proved, %d refuted, %d undecided "
      "(decided share %.2f); %d points checked at 100 digits, %d wrong\n",
      boxes, proved, refuted, boxes - proved - refuted, double(proved + refuted) / boxes, points,
      wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(boxes, 120);
  EXPECT_GE(proved + refuted, boxes / 2);
  EXPECT_GE(proved, 20);
  EXPECT_GE(refuted, 10);

  BoxCase b = RandomBox(rng, 0, 0.1);  // trial 0: a lag range from 0
  AddFriction(rng, 0, b);
  b.box.T_lo.setZero();
  EXPECT_EQ(AnalyzeSampledRobustExact(b.box, b.k.gains, b.k.loop).outcome.verdict,
            Verdict::kNotApplicable);
  EXPECT_EQ(CertifySampledRobust(b.box, b.k.gains, b.k.loop).status, "not_applicable");
}

// ---- One V for the switched sampled loop (sampled_robust_certificate.h).

// (1 − m)·P − AᵀPA ≻ 0 in 100 digits (P given exactly as doubles): the certificate's claimed
// decrease V(Aξ) ≤ (1 − m)V(ξ) at the exact A_d, by a Cholesky factorization.
bool DecreaseHolds100(const MatrixXd& P, const Mat100& A, double m) {
  const int N = static_cast<int>(P.rows());
  Mat100 Pm = testing::Zeros100(N, N), At = testing::Zeros100(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      Pm[i][j] = F100(P(i, j));
      At[i][j] = A[j][i];
    }
  const Mat100 AtPA = testing::Mul100(At, testing::Mul100(Pm, A));
  Mat100 M = testing::Zeros100(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) M[i][j] = (1 - F100(m)) * Pm[i][j] - AtPA[i][j];
  for (int j = 0; j < N; ++j) {  // in place: M = L Lᵀ
    for (int k = 0; k < j; ++k) M[j][j] -= M[j][k] * M[j][k];
    if (!(M[j][j] > 0)) return false;
    M[j][j] = sqrt(M[j][j]);
    for (int i = j + 1; i < N; ++i) {
      for (int k = 0; k < j; ++k) M[i][j] -= M[i][k] * M[j][k];
      M[i][j] /= M[j][j];
    }
  }
  return true;
}

// A random point of the box (corners on the first two draws).
std::pair<double, VectorXd> BoxPoint(std::mt19937& rng, const RobustBox& box, int p) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = static_cast<int>(box.T_lo.size());
  VectorXd T(n);
  for (int i = 0; i < n; ++i) {
    const double t = p < 2 ? p : u(rng);
    T[i] = box.T_lo[i] + t * (box.T_hi[i] - box.T_lo[i]);
  }
  const double s = box.s_lo[0] + (p % 2 ? 1.0 - (p < 2) : u(rng)) * (box.s_hi[0] - box.s_lo[0]);
  return {s, T};
}

// Every certified P decreases, by its reported margin, at the 100-digit A_d of the box's
// corners and random points; the boxes reach across the stability edge, where no common V
// may exist, and nothing certified there may fail.
TEST(SampledRobustCertificate, DecreaseHoldsAtHundredDigits) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0), lwh(-3.0, 1.0);
  int boxes = 0, certified = 0, points = 0, wrong = 0;
  SampledRobustCertificateOptions opt;
  opt.max_cells = 128;
  for (int trial = 0; boxes < 80; ++trial) {
    BoxCase b = RandomBox(rng, trial, std::pow(10.0, lwh(rng)));
    if (trial % 3 == 1) b.box.T_hi = b.k.plant.T * (1.0 + 2.0 * u(rng));
    const SampledRobustCertificate r = CertifySampledRobust(b.box, b.k.gains, b.k.loop, opt);
    ++boxes;
    if (!r.certified()) continue;
    ++certified;
    EXPECT_GT(r.margin, 0.0);
    EXPECT_LT(r.decay_per_sample, 1.0);
    EXPECT_EQ(r.uncovered_share, 0.0);
    for (int p = 0; p < 5; ++p) {
      const auto [s, T] = BoxPoint(rng, b.box, p);
      ++points;
      if (!DecreaseHolds100(r.P, testing::SampledMatrix100(ReferenceAt(b, s, T)),
                            0.999 * r.margin)) {
        ++wrong;
        ADD_FAILURE() << "trial " << trial << ": P does not decrease at s = " << s;
      }
    }
  }
  std::printf("[sampled robust certificate] %d boxes: %d certified; %d points checked at 100 "
              "digits, %d wrong\n",
              boxes, certified, points, wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(certified, 15);
  EXPECT_GE(points, 75);
}

// The switched sampled loop, the plant redrawn inside the box at every sample: along 20
// certified boxes' trajectories V(ξ_k) = ξ_kᵀPξ_k falls by (1 − margin) at every step, as
// the certificate states (the one-step maps in double precision, SampledLoopMatrix; the
// tolerance is their rounding).
TEST(SampledRobustCertificate, SwitchedLoopDecays) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> lwh(-2.5, 0.5), g(-1.0, 1.0);
  int cases = 0, steps = 0;
  for (int trial = 0; cases < 20 && trial < 200; ++trial) {
    const BoxCase b = RandomBox(rng, trial, std::pow(10.0, lwh(rng)));
    // One axis (the campaign above has the coupled ones): the 12-state SDPs of two axes cost
    // seconds where no V is found.
    if (b.k.plant.n() != 1) continue;
    SampledRobustCertificateOptions opt;
    opt.max_cells = 128;
    const SampledRobustCertificate r = CertifySampledRobust(b.box, b.k.gains, b.k.loop, opt);
    if (!r.certified()) continue;
    ++cases;
    VectorXd xi(r.P.rows());
    for (Eigen::Index i = 0; i < xi.size(); ++i) xi[i] = g(rng);
    double V = xi.dot(r.P * xi);
    const double V0 = V;
    for (int k = 0; k < 200; ++k) {
      const auto [s, T] = BoxPoint(rng, b.box, 2 + k);
      Plant at = b.k.plant;
      at.B = s * b.box.B_ref;
      at.T = T.cwiseMax(1e-9 * b.k.loop.period);
      xi = SampledLoopMatrix(at, b.k.gains, b.k.wc, b.k.loop) * xi;
      const double next = xi.dot(r.P * xi);
      ASSERT_LE(next, (1.0 - r.margin) * V + 1e-10 * V0) << "trial " << trial << ", step " << k;
      V = next;
      ++steps;
    }
    EXPECT_LE(V, std::pow(1.0 - r.margin, 200) * V0 * (1 + 1e-6) + 1e-8 * V0);
  }
  EXPECT_EQ(cases, 20);
  EXPECT_EQ(steps, 20 * 200);
}

// The nonlinear simulator's sampled mode (simulation.h) with the plant redrawn inside the box
// at every sample (plant_at_sample): on 20 certified one-axis boxes, V = ξᵀPξ of the
// simulated state at the samples (x1, x2, u, ẑ1, ẑ2, ẑ3; xd = 0, no disturbance) falls by
// the certified (1 − margin) at every one of 200 samples. The plant is integrated by RK4
// between samples (50 substeps, lags ≥ h: its error is far below the margin, 1e-6 allowed).
TEST(SampledRobustCertificate, SimulatorWithSwitchingPlantDecays) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> lwh(-2.5, 0.5), g(-1.0, 1.0);
  int cases = 0, steps = 0;
  for (int trial = 0; cases < 20 && trial < 600; ++trial) {
    const BoxCase b = RandomBox(rng, trial, std::pow(10.0, lwh(rng)));
    const double h = b.k.loop.period;
    if (b.k.plant.n() != 1 || b.k.loop.delay || b.box.T_lo[0] < h) continue;
    SimulationRequest q;
    q.plant = b.k.plant;
    q.gains = b.k.scaled;
    q.w_c = b.k.wc;
    AxisTrajectory still;
    still.type = AxisTrajectory::Type::kConstant;
    still.amplitude = 0.0;
    q.trajectory = Trajectory({still});
    SimulationSettings& st = q.settings;
    st.mode = SimulationSettings::Mode::kSampled;
    st.sample_rate = 1.0 / h;
    st.t_final = 200.0 * h;
    st.output_rate = st.sample_rate;
    st.substeps = 50;
    st.observer = b.k.loop.observer;
    st.delay = false;
    for (VectorXd* v : {&st.x1, &st.x2, &st.u, &st.z1, &st.z2, &st.z3})
      *v = VectorXd::Constant(1, g(rng));
    std::mt19937 draw(static_cast<unsigned>(trial));
    q.plant_at_sample = [&](long long k, MatrixXd& B, VectorXd& T) {
      const auto [s, Tk] = BoxPoint(draw, b.box, 2 + static_cast<int>(k % 1000));
      B = s * b.box.B_ref;
      T = Tk;
    };
    q.record = true;
    // Rates and lengths the simulator accepts (simulation.h's ranges and work limits).
    if (!ValidateSimulationSettings(st, 1).empty() || !SimulationWorkError(q).empty()) continue;
    SampledRobustCertificateOptions opt;
    opt.max_cells = 128;
    const SampledRobustCertificate r = CertifySampledRobust(b.box, b.k.gains, b.k.loop, opt);
    if (!r.certified()) continue;
    const SimulationResult sim = Simulate(q);
    ASSERT_EQ(sim.status, SimulationResult::Status::kOk)
        << "trial " << trial << ": " << sim.message;
    ASSERT_GE(sim.rows.size(), 200u);
    // The schedule is applied: without it (the nominal plant throughout) the states differ.
    SimulationRequest fixed = q;
    fixed.plant_at_sample = nullptr;
    EXPECT_NE(Simulate(fixed).rows[199][1], sim.rows[199][1]) << "trial " << trial;
    if (cases == 0) {
      SimulationRequest bad = q;
      bad.plant_at_sample = [](long long, MatrixXd&, VectorXd& T) { T[0] = 0.0; };
      EXPECT_THROW(Simulate(bad), std::invalid_argument);
      bad = q;
      bad.settings.mode = SimulationSettings::Mode::kContinuous;
      EXPECT_THROW(Simulate(bad), std::invalid_argument);
    }
    ++cases;
    double V0 = 0.0, V = 0.0;
    for (std::size_t k = 0; k < 200; ++k) {
      const std::vector<double>& row = sim.rows[k];  // xd, x1, x2, u, v, z1, z2, z3, e1, e2
      VectorXd xi(6);
      xi << row[1], row[2], row[3], row[5], row[6], row[7];
      const double next = xi.dot(r.P * xi);
      if (k == 0) {
        V0 = V = next;
        continue;
      }
      ASSERT_LE(next, (1.0 - r.margin + 1e-6) * V + 1e-12 * V0)
          << "trial " << trial << ", sample " << k;
      V = next;
      ++steps;
    }
  }
  std::printf(
      "[sampled robust certificate] simulator, plant switching at every sample: %d "
      "certified boxes, %d samples, V fell at the certified rate at each\n",
      cases, steps);
  EXPECT_EQ(cases, 20);
  EXPECT_EQ(steps, 20 * 199);
}

// Two decoupled axes (the telescope's gains at 10 kHz, B diagonal, one s, a lag range per
// axis): the loop is the direct sum of the axes' maps, so the certificate is the axes' own,
// block by block, at the slower axis's margin, and it decreases at the 100-digit A_d of
// random points where the axes' lags move independently. The verdict likewise: proved where
// each axis is, refuted (a point proved not Schur at 100 digits) where one axis is not.
TEST(SampledRobustCertificate, DecoupledAxesAreCertifiedOneByOne) {
  BoxCase b;
  b.k.plant.B = Eigen::Vector2d(0.2, 1.0 / 30.0).asDiagonal();
  b.k.plant.B_model = b.k.plant.B;
  b.k.plant.T = Eigen::Vector2d(5e-4, 5e-4);
  b.k.gains.Kp = Eigen::Vector2d(225, 225);
  b.k.gains.Kd = Eigen::Vector2d(24, 24);
  b.k.gains.K1 = Eigen::Vector2d(1200, 240);
  b.k.gains.K2 = Eigen::Vector2d(570000, 22800);
  b.k.gains.K3 = Eigen::Vector2d(1e8, 800000);
  b.k.wc = DisturbanceCompensation::kObserver;
  b.k.loop = SampledLoop{1e-4, ObserverDiscretization::kZeroOrderHold, false};
  b.box.B_ref = b.box.B_model = b.k.plant.B;
  b.box.s_lo = Eigen::Vector2d(0.8, 0.8);
  b.box.s_hi = Eigen::Vector2d(1.25, 1.25);
  b.box.T_lo = Eigen::Vector2d(3e-4, 3e-4);
  b.box.T_hi = Eigen::Vector2d(7e-4, 7e-4);
  b.box.w_c = b.k.wc;
  const SampledRobustCertificate r = CertifySampledRobust(b.box, b.k.gains, b.k.loop);
  ASSERT_TRUE(r.certified()) << r.status << ": " << r.note;
  ASSERT_EQ(r.P.rows(), 12);
  double slowest = 1.0;
  for (int i = 0; i < 2; ++i) {
    const SampledRobustCertificate a =
        CertifySampledRobust(b.box.Axis(i), AxisGains(b.k.gains, i), b.k.loop);
    ASSERT_TRUE(a.certified());
    slowest = std::min(slowest, a.margin);
    for (int r1 = 0; r1 < 6; ++r1)
      for (int q = 0; q < 6; ++q) {
        EXPECT_EQ(r.P(r1 * 2 + i, q * 2 + i), a.P(r1, q));
        EXPECT_EQ(r.P(r1 * 2 + i, q * 2 + 1 - i), 0.0);
      }
  }
  EXPECT_EQ(r.margin, slowest);
  std::mt19937 rng(47);
  int points = 0, wrong = 0;
  for (int p = 0; p < 12; ++p, ++points) {
    const auto [s, T] = BoxPoint(rng, b.box, p);
    if (!DecreaseHolds100(r.P, testing::SampledMatrix100(ReferenceAt(b, s, T)), 0.999 * r.margin))
      ++wrong;
  }
  std::printf(
      "[sampled robust certificate] decoupled telescope box: margin %.6g, %d cells; %d "
      "points checked at 100 digits, %d wrong\n",
      r.margin, r.cells, points, wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(points, 12);

  const SampledRobustExact e = AnalyzeSampledRobustExact(b.box, b.k.gains, b.k.loop);
  EXPECT_TRUE(e.outcome.proved()) << e.note;
  EXPECT_EQ(e.uncovered_share, 0.0);
  EXPECT_EQ(e.parameters, 3);  // one s, two lags: the box's, not the axes' sum
  // Axis 1's lag up to 1 s: its loop is not Schur there, nor is the whole one.
  b.box.T_hi[1] = 1.0;
  const SampledRobustExact f = AnalyzeSampledRobustExact(b.box, b.k.gains, b.k.loop);
  ASSERT_TRUE(f.outcome.refuted()) << f.note;
  EXPECT_EQ(f.uncovered_share, 1.0);  // as for one box: the covering does not run
  ASSERT_EQ(f.worst_T.size(), 2);
  EXPECT_EQ(f.worst_s[0], f.worst_s[1]);  // one s for both axes
  EXPECT_EQ(testing::DecideSampled100(ReferenceAt(b, f.worst_s[0], f.worst_T)),
            Schur100::kUnstable);
  const SampledRobustCertificate g = CertifySampledRobust(b.box, b.k.gains, b.k.loop);
  EXPECT_FALSE(g.certified());
  EXPECT_NE(g.note.find("axis 1"), std::string::npos) << g.note;
}

// A zero-width box is the nominal loop: certified exactly where the nominal Stein
// certificate is (its P is the first candidate), with at least its margin.
TEST(SampledRobustCertificate, ZeroWidthBoxIsTheNominalCertificate) {
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> lwh(-3.0, 1.0);
  int checked = 0, certified = 0;
  for (int trial = 0; trial < 40; ++trial) {
    CampaignCase k = RandomCase(rng, std::pow(10.0, lwh(rng)));
    const RobustBox box = ZeroWidthBox(k);
    const SampledRobustCertificate r = CertifySampledRobust(box, k.gains, k.loop);
    const SteinCertificate nominal = SolveSteinCertificate(
        EnclosedSampledLoopMatrix(k.plant, k.gains, k.wc, k.loop));
    EXPECT_EQ(r.certified(), nominal.certified) << "trial " << trial;
    if (r.certified() && nominal.certified) {
      // The nominal P is the first candidate; a faster decay may replace it.
      EXPECT_GE(r.margin, nominal.margin * (1 - 1e-6)) << "trial " << trial;
      ++certified;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 40);
  EXPECT_GE(certified, 20);
}

// As h → 0 the sampled loop's robust set approaches the continuous one (docs/theory.md §10):
// on the paper's plant (B = 1, T = 0.1 s, κ = 0.1) with the box B_scale [0.9, 1.1] ×
// T [0.08, 0.12] s, the robust sampled ω_max at 100 Hz, 300 Hz and 1 kHz (ZOH observer)
// grows with the rate, stays below the continuous robust ω_max (28.63 rad/s,
// RobustExactOmegaIntervals, proved by its covering) and at 1 kHz is within 5 % of it (the
// nominal sampled loop's gap there is 2 %).
TEST(SampledRobust, OmegaMaxApproachesTheContinuousOneAsTheRateGrows) {
  RobustBox box;
  box.B_ref = MatrixXd::Ones(1, 1);
  box.B_model = box.B_ref;
  box.s_lo = VectorXd::Constant(1, 0.9);
  box.s_hi = VectorXd::Constant(1, 1.1);
  box.T_lo = VectorXd::Constant(1, 0.08);
  box.T_hi = VectorXd::Constant(1, 0.12);
  box.friction_lo = box.friction_hi = box.compensation_lo = box.compensation_hi =
      VectorXd::Zero(1);
  box.w_c = DisturbanceCompensation::kObserver;
  const ScaledGains g = BandwidthGains(1, 4.0, 0.1);
  LogScanOptions scan;
  scan.lo = 1e-2;
  scan.hi = 1e3;
  scan.points_per_decade = 10;
  scan.relative_tolerance = 2e-3;
  const std::optional<double> continuous = RobustExactOmegaIntervals(box, g, scan).sup();
  ASSERT_TRUE(continuous.has_value());
  Plant plant;
  plant.B = plant.B_model = box.B_ref;
  plant.T = VectorXd::Constant(1, 0.1);
  std::vector<double> ends;
  for (const double h : {1e-2, 1.0 / 300.0, 1e-3}) {
    const SampledLoop loop{h, ObserverDiscretization::kZeroOrderHold, false};
    const IntervalSet nominal = SampledStableOmegaIntervals(plant, g, box.w_c, loop, scan);
    SampledRobustOptions o;
    o.max_cells = 256;
    const IntervalSet set = SampledRobustExactOmegaIntervals(box, g, loop, nominal, scan, o);
    ASSERT_FALSE(set.empty()) << "h = " << h;
    ASSERT_TRUE(set.intervals.front().lo_at_range_start) << "h = " << h;
    ASSERT_TRUE(set.intervals.front().hi.has_value()) << "h = " << h;
    ends.push_back(*set.intervals.front().hi);
    std::printf("[sampled robust] h = %g s: omega_max %.6g rad/s (continuous robust %.6g)\n", h,
                ends.back(), *continuous);
  }
  EXPECT_LT(ends[0], ends[1]);
  EXPECT_LT(ends[1], ends[2]);
  EXPECT_LE(ends[2], *continuous * (1 + 2e-3));
  EXPECT_GT(ends[2], 0.95 * *continuous);
}

}  // namespace
}  // namespace adrcert
