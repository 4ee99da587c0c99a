// Robust analyses (docs/theory.md §11): the loop in (x, ẑ, ũ) coordinates against the
// interconnection of §3, the exact robust set against dense sampling, the common-V
// certificate against eigenvalues on a grid of the box and against the Lyapunov decrease
// at random time-varying parameters, the hierarchy paper ⊆ optimized ⊆ robust certified ⊆
// robust exact ⊆ exact, the reference figures of docs/theory.md §11, and the two SDP solvers.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/interconnection.h"
#include "adrcert/analysis/robust_certificate.h"
#include "adrcert/analysis/robust_exact.h"
#include "adrcert/io/report.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/workflows/certify.h"
#include "adrcert/workflows/scenario_models.h"
#include "numerics/sdp/dsdp.h"
#include "test_util.h"

namespace adrcert {
namespace {

// The robust exact ω set as the search finds it, without the covering proof (the tests of
// the certified sets inside it).
RobustExactOptions SearchOnly() {
  RobustExactOptions o;
  o.prove_sets = false;
  return o;
}

using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;
using testing::LogUniform;
using testing::Uniform;

RobustBox NominalBox(const Plant& p, DisturbanceCompensation wc) {
  RobustBox b;
  b.B_ref = p.B;
  b.B_model = p.B_model;
  b.s_lo = b.s_hi = VectorXd::Ones(p.n());
  b.T_lo = b.T_hi = p.T;
  b.friction_lo = b.friction_hi = b.compensation_lo = b.compensation_hi = VectorXd::Zero(p.n());
  b.w_c = wc;
  return b;
}

RobustPoint PointAt(const VectorXd& s, const VectorXd& T, const VectorXd& f, const VectorXd& sec,
                    const VectorXd& slope) {
  RobustPoint p;
  p.s = s;
  p.tau = T.cwiseInverse();
  p.friction = f;
  p.secant = sec;
  p.slope = slope;
  return p;
}

// The (x, ẑ, ũ) loop has the spectrum of the §3 interconnection (s = 1, no friction), and
// with a frozen friction slope δ and compensation slope δc the spectrum of the §3 matrix
// modified by hand: x2' gets −δ x2, u' gets T⁻¹B0⁻¹δc ẑ2 (h_u cancels in ẑ2').
TEST(RobustLoop, SpectrumMatchesTheInterconnection) {
  std::mt19937 rng(1101);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 2;
    Plant plant = testing::RandomPlant(rng, n);
    if (trial % 3 == 0) plant.B_model = plant.B * Uniform(rng, 0.7, 1.4);
    const DisturbanceCompensation wc =
        trial % 4 == 1 ? DisturbanceCompensation::kOff : DisturbanceCompensation::kObserver;
    ScaledGains g = testing::RandomScaledGains(rng, n);
    const PhysicalGains pg = ToPhysical(g);
    const RobustBox box = NominalBox(plant, wc);
    VectorXd delta(n), dc(n);
    for (int i = 0; i < n; ++i) {
      delta[i] = trial % 2 ? LogUniform(rng, 1e-2, 10.0) * g.omega * g.kappa : 0.0;
      dc[i] = trial % 5 < 2 ? LogUniform(rng, 1e-2, 1.0) * plant.B_model(i, i) * pg.Kd[i] : 0.0;
    }
    const MatrixXd R =
        RobustLoopMatrix(box, pg, PointAt(VectorXd::Ones(n), plant.T, delta, dc, dc));
    MatrixXd M = InterconnectionMatrix(plant, pg, wc);
    // s = [x1 x2 u ẑ1 ẑ2 ẑ3]
    for (int i = 0; i < n; ++i) M(n + i, n + i) -= delta[i];
    const MatrixXd add =
        plant.T.cwiseInverse().asDiagonal() * plant.B_model.inverse() * MatrixXd(dc.asDiagonal());
    M.block(2 * n, 4 * n, n, n) += add;
    // x2' = B u: with the compensation, B·v gains B B0⁻¹ δc ẑ2 only through u (no direct term).
    const VectorXcd a = Eigenvalues(R), b = Eigenvalues(M);
    const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
    EXPECT_LT(testing::SpectrumDistance(a, b), 1e-6 * scale) << "trial " << trial;
    EXPECT_LT(testing::SpectrumDistance(b, a), 1e-6 * scale) << "trial " << trial;
  }
}

TEST(RobustLoop, ReducedLoopIsTheLagFreeLimit) {
  // The leading 5n block equals the (x, ẑ) loop with u ≡ v: ReducedInterconnectionMatrix.
  std::mt19937 rng(1102);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 2;
    const Plant plant = testing::RandomPlant(rng, n);
    const PhysicalGains pg = ToPhysical(testing::RandomScaledGains(rng, n));
    const RobustBox box = NominalBox(plant, DisturbanceCompensation::kObserver);
    const MatrixXd R =
        RobustReducedLoopMatrix(box, pg,
                                PointAt(VectorXd::Ones(n), plant.T, VectorXd::Zero(n),
                                        VectorXd::Zero(n), VectorXd::Zero(n)));
    const MatrixXd M = ReducedInterconnectionMatrix(plant, pg, DisturbanceCompensation::kObserver);
    EXPECT_LT((R - M).norm(), 1e-12 * M.norm()) << trial;
  }
}

// The paper plant (B = 1, T = 0.1 s), default box (B as given, T ∈ [0, T]): docs/theory.md §11's
// reference figures — robust certified ω_max 24.9, 16.3, 5.29 for κ = 0.01, 0.1, 1,
// against the block-diagonal 24.75, 14.93, 1.23 and the exact 336, 36.3, 6.98.
TEST(RobustCertificate, ReferenceFiguresOfTheWrittenTheory) {
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  RobustBox box = NominalBox(plant, DisturbanceCompensation::kObserver);
  box.T_lo.setZero();
  const double kappas[] = {0.01, 0.1, 1.0};
  const double cert[] = {24.9, 16.3, 5.29}, exact[] = {336.0, 36.3, 6.98};
  int covered = 0;  // sets whose interior the covering proves (the proved end backed off)
  for (int k = 0; k < 3; ++k) {
    const ScaledGains g = BandwidthGains(1, 1.0, kappas[k]);
    LogScanOptions scan;
    scan.lo = 1e-2;
    scan.hi = 1e4;
    const IntervalSet ex = RobustExactOmegaIntervals(box, g, scan);
    ASSERT_FALSE(ex.empty());
    ASSERT_TRUE(ex.sup());
    EXPECT_NEAR(*ex.sup(), exact[k], 5e-3 * exact[k]) << kappas[k];
    // The robust exact set over T ∈ [0, T] equals the nominal exact set here (the lag
    // only destabilizes as it grows).
    const IntervalSet nominal =
        StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
    // (within the bracket of the proved end: the covering backs the end off the edge)
    EXPECT_NEAR(*ex.sup(), *nominal.sup(),
                (1e-8 + 1.01 * ex.intervals.back().bracket) * *nominal.sup());
    covered += ex.intervals.back().interior == kInteriorByCovering;
    LogScanOptions coarse = scan;
    coarse.points_per_decade = 10;
    const IntervalSet rc = RobustCertifiedOmegaIntervals(box, g, ex, coarse);
    ASSERT_FALSE(rc.empty());
    ASSERT_TRUE(rc.sup());
    EXPECT_NEAR(*rc.sup(), cert[k], 5e-3 * cert[k]) << kappas[k];
    const IntervalSet opt = OptimizedCertificateOmegaIntervals(plant, g, ex, coarse);
    ASSERT_TRUE(opt.sup());
    EXPECT_GE(*rc.sup(), *opt.sup() * (1.0 - 1e-6)) << kappas[k];
    EXPECT_LE(*rc.sup(), *ex.sup());
  }
  EXPECT_GE(covered, 2);
}

// A random box for the campaign: n = 1 or 2, coupled B, B_model ≠ B, friction and
// compensation slopes, T ranges with and without T_lo = 0, w_c on and off.
struct Case {
  RobustBox box;
  ScaledGains gains;
};

Case RandomCase(std::mt19937& rng, int trial) {
  const int n = trial % 4 == 3 ? 2 : 1;
  Case c;
  RobustBox& b = c.box;
  b.B_ref = testing::RandomB(rng, n);
  if (n == 2 && trial % 8 == 7) b.B_ref = MatrixXd(b.B_ref.diagonal().asDiagonal());
  b.B_model = b.B_ref;
  if (trial % 3 == 0) {
    MatrixXd E(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) E(i, j) = Uniform(rng, -0.15, 0.15) * std::abs(b.B_ref(i, i));
    if (n == 2 && trial % 8 == 7) E(0, 1) = E(1, 0) = 0.0;
    b.B_model += E;
  }
  const double sc = Uniform(rng, 0.8, 1.25), w = trial % 5 == 0 ? 0.0 : Uniform(rng, 0.0, 0.4);
  b.s_common = true;
  b.s_lo = VectorXd::Constant(n, sc * (1.0 - w));
  b.s_hi = VectorXd::Constant(n, sc * (1.0 + w));
  b.T_hi.resize(n);
  b.T_lo.resize(n);
  for (int i = 0; i < n; ++i) {
    b.T_hi[i] = LogUniform(rng, 1e-3, 1.0);
    b.T_lo[i] = trial % 2 ? 0.0 : b.T_hi[i] * Uniform(rng, 0.2, 1.0);
  }
  c.gains = trial % 2 ? BandwidthGains(n, 1.0, LogUniform(rng, 0.01, 1.0))
                      : testing::RandomScaledGains(rng, n);
  c.gains.omega = LogUniform(rng, 1e-2, 3.0) / b.T_hi.maxCoeff();
  const double kw = c.gains.omega * c.gains.kappa;
  b.friction_lo = b.friction_hi = b.compensation_lo = b.compensation_hi = VectorXd::Zero(n);
  if (trial % 2 == 0 || trial % 7 == 1)
    for (int i = 0; i < n; ++i) b.friction_hi[i] = LogUniform(rng, 1e-3, 3.0) * kw;
  if (trial % 6 == 4)
    for (int i = 0; i < n; ++i)
      b.compensation_hi[i] =
          LogUniform(rng, 1e-3, 0.3) * std::abs(b.B_model(i, i)) * ToPhysical(c.gains).Kd[i];
  b.w_c = trial % 10 == 9 ? DisturbanceCompensation::kOff : DisturbanceCompensation::kObserver;
  return c;
}

// Every point to check: a 7×7 grid of (s, T) (T on a log grid, down to 1e-6·T_hi and the
// lag-free loop when T_lo = 0; all axes' T at the same fraction, plus per-axis extremes for
// n = 2) times every frozen slope vertex.
bool EveryGridPointDecaysAtLeast(const RobustBox& b, const PhysicalGains& pg, double alpha,
                                 std::string* where) {
  const int n = b.n();
  for (int is = 0; is < 7; ++is)
    for (int it = 0; it < 7; ++it)
      for (int fv = 0; fv < 4; ++fv) {
        RobustPoint p;
        p.s = b.s_lo + (b.s_hi - b.s_lo) * (is / 6.0);
        p.tau.resize(n);
        for (int i = 0; i < n; ++i) {
          const double lo = b.T_lo[i] > 0.0 ? b.T_lo[i] : 1e-6 * b.T_hi[i];
          const double frac = n == 2 && fv >= 2 ? (i == 0 ? it / 6.0 : 1.0 - it / 6.0) : it / 6.0;
          p.tau[i] = 1.0 / (lo * std::pow(b.T_hi[i] / lo, frac));
        }
        p.friction = fv % 2 ? b.friction_hi : b.friction_lo;
        p.secant = p.slope = (fv / 2) % 2 || n == 1
                                 ? (fv % 2 ? b.compensation_lo : b.compensation_hi)
                                 : b.compensation_hi;
        const VectorXcd ev = Eigenvalues(RobustLoopMatrix(b, pg, p));
        const double worst = ev.real().maxCoeff();
        if (!(worst <= -alpha * (1.0 - 1e-6) + 1e-12 * ev.cwiseAbs().maxCoeff())) {
          *where = Describe(p, b) + ": max Re = " + std::to_string(worst);
          return false;
        }
        if (it == 0 && (b.T_lo.array() == 0.0).any()) {
          const double red = SpectralAbscissa(RobustReducedLoopMatrix(b, pg, p));
          if (!(red < 0.0)) {
            *where = "lag-free loop at " + Describe(p, b);
            return false;
          }
        }
      }
  return true;
}

// V' ≤ −2αV at random time-varying parameters (independent secant and slope; τ beyond
// 1/T_lo up to 1e3/T_hi when T_lo = 0).
bool DecreaseHoldsAtRandomPoints(std::mt19937& rng, const RobustBox& b, const PhysicalGains& pg,
                                 const MatrixXd& P, double alpha) {
  const int n = b.n();
  for (int k = 0; k < 20; ++k) {
    RobustPoint p;
    p.s = p.tau = p.friction = p.secant = p.slope = VectorXd(n);
    const double s = Uniform(rng, b.s_lo[0], b.s_hi[0]);
    for (int i = 0; i < n; ++i) {
      p.s[i] = b.s_common ? s : Uniform(rng, b.s_lo[i], b.s_hi[i]);
      const double tlo = 1.0 / b.T_hi[i];
      const double thi = b.T_lo[i] > 0.0 ? 1.0 / b.T_lo[i] : 1e3 / b.T_hi[i];
      p.tau[i] = Uniform(rng, tlo, thi);
      p.friction[i] = Uniform(rng, b.friction_lo[i], b.friction_hi[i]);
      p.secant[i] = Uniform(rng, b.compensation_lo[i], b.compensation_hi[i]);
      p.slope[i] = Uniform(rng, b.compensation_lo[i], b.compensation_hi[i]);
    }
    const MatrixXd A = RobustLoopMatrix(b, pg, p);
    const MatrixXd M = -(A.transpose() * P + P * A) - 2.0 * alpha * P;
    const double lmin =
        Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (M + M.transpose())).eigenvalues().minCoeff();
    if (!(lmin >= -1e-9 * M.norm())) return false;
  }
  return true;
}

// ≥ 2000 random boxes: no certificate is false. Each certified ω is checked by eigenvalues
// on the grid and at the slope vertices, by the Lyapunov decrease at random time-varying
// parameters, against the exact robust verdict, and for the ũ-decoupled structure.
TEST(RobustCertificate, NeverCertifiesAFalseBox) {
  std::mt19937 rng(1103);
  int certified = 0, not_found = 0, undecided = 0, exact_covered = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Case c = RandomCase(rng, trial);
    const PhysicalGains pg = ToPhysical(c.gains);
    RobustCertificateOptions o;
    o.maximize_decay = trial % 4 == 0;
    const RobustCertificate r = SearchRobustCertificate(c.box, pg, o);
    if (r.status == RobustCertificate::Status::kNotFound) ++not_found;
    if (r.status == RobustCertificate::Status::kUndecided) ++undecided;
    if (!r.certified()) continue;
    ++certified;
    ASSERT_GT(r.decay_rate, 0.0) << "trial " << trial << ": " << r.note;
    ASSERT_LE(r.decay_rate, r.decay_upper_bound * (1.0 + 1e-9));
    std::string where;
    ASSERT_TRUE(EveryGridPointDecaysAtLeast(c.box, pg, r.decay_rate, &where))
        << "trial " << trial << ": " << where;
    ASSERT_TRUE(DecreaseHoldsAtRandomPoints(rng, c.box, pg, r.P, r.decay_rate))
        << "trial " << trial;
    // A common V proves the box: the exact analysis finds nothing unstable (its covering may
    // stop short, e.g. at a lag range reaching T = 0, which the report then decides by V).
    const RobustExactResult ex = AnalyzeRobustExact(c.box, pg);
    EXPECT_NE(ex.worst_verdict, HurwitzVerdict::Decision::kUnstable) << "trial " << trial;
    if (ex.stable) ++exact_covered;
    else if (std::getenv("ADRCERT_ROBUST_STATS")) std::fprintf(stderr, "uncovered %d: %s %g\n", trial, ex.proof_note.c_str(), ex.uncovered_share);
    if (r.u_decoupled) {
      const int n = c.box.n();
      EXPECT_TRUE(r.P.block(5 * n, 0, n, 5 * n).isZero(0.0));
      const MatrixXd Pu = r.P.block(5 * n, 5 * n, n, n);
      EXPECT_TRUE(MatrixXd(Pu.diagonal().asDiagonal()).isApprox(Pu, 0.0) || n == 1);
    }
  }
  if (std::getenv("ADRCERT_ROBUST_STATS"))
    std::fprintf(stderr, "certified %d not_found %d undecided %d covered %d\n", certified,
                 not_found, undecided, exact_covered);
  // The campaign must exercise both answers.
  EXPECT_GT(certified, 400);
  EXPECT_GT(not_found, 200);
  EXPECT_LT(undecided, 100);
}

// The parameter-dependent row, V = ξᵀ(P0 + P1/T)ξ for a constant lag: on 250 random boxes
// with 0 < T_lo < T_hi, every certificate holds at 7 lags of the range (eigenvalues on the
// s grid and at the slope vertices) and its decrease holds at random lags with random
// time-varying gain and slopes; P1 has the structure the multi-convexity argument needs;
// it never says not_found where the common V is certified (its family contains P1 = 0).
TEST(RobustCertificate, ParameterDependentRowIsSound) {
  std::mt19937 rng(1107);
  int certified = 0, beyond_common = 0;
  for (int trial = 0; trial < 250; ++trial) {
    Case c = RandomCase(rng, 2 * trial);  // even trials: T_lo > 0
    RobustBox& b = c.box;
    if (!(b.T_lo.array() < b.T_hi.array()).all() || (b.n() > 1 && !b.decoupled())) continue;
    const PhysicalGains pg = ToPhysical(c.gains);
    RobustCertificateOptions o;
    o.maximize_decay = trial % 4 == 0;
    o.parameter_dependent = true;
    const RobustCertificate r = SearchRobustCertificate(b, pg, o);
    o.parameter_dependent = false;
    const RobustCertificate common = SearchRobustCertificate(b, pg, o);
    if (common.certified()) {
      EXPECT_NE(r.status, RobustCertificate::Status::kNotFound) << "trial " << trial;
    }
    if (!r.certified()) continue;
    ++certified;
    beyond_common += !common.certified();
    const int n = b.n(), N = 6 * n;
    for (int i = 0; i < n; ++i) {  // no ũ coupling in P1, P1(ũ,ũ) ≤ 0
      EXPECT_TRUE(r.P1.row(5 * n + i).head(5 * n).isZero(0.0));
      EXPECT_LE(r.P1(5 * n + i, 5 * n + i), 0.0);
    }
    for (int k = 0; k < 7; ++k) {
      RobustBox fixed = b;
      for (int i = 0; i < n; ++i)
        fixed.T_lo[i] = fixed.T_hi[i] = b.T_lo[i] * std::pow(b.T_hi[i] / b.T_lo[i], k / 6.0);
      std::string where;
      ASSERT_TRUE(EveryGridPointDecaysAtLeast(fixed, pg, r.decay_rate, &where))
          << "trial " << trial << ": " << where;
    }
    for (int k = 0; k < 20; ++k) {
      RobustPoint p;
      p.s = p.tau = p.friction = p.secant = p.slope = VectorXd(n);
      for (int i = 0; i < n; ++i) {
        p.s[i] = Uniform(rng, b.s_lo[0], b.s_hi[0]);
        p.tau[i] = 1.0 / Uniform(rng, b.T_lo[i], b.T_hi[i]);
        p.friction[i] = Uniform(rng, b.friction_lo[i], b.friction_hi[i]);
        p.secant[i] = Uniform(rng, b.compensation_lo[i], b.compensation_hi[i]);
        p.slope[i] = Uniform(rng, b.compensation_lo[i], b.compensation_hi[i]);
      }
      if (b.s_common) p.s.setConstant(p.s[0]);
      // P(τ) = P0 + P1·diag(τ per axis) on the interleaved coordinates c·n + i.
      VectorXd tau_full(N);
      for (int a = 0; a < 6; ++a)
        for (int i = 0; i < n; ++i) tau_full[a * n + i] = p.tau[i];
      MatrixXd P = r.P;
      for (int x = 0; x < N; ++x)
        for (int y = 0; y < N; ++y) P(x, y) += tau_full[x] * r.P1(x, y);  // per-axis blocks
      const MatrixXd A = RobustLoopMatrix(b, pg, p);
      const MatrixXd M = -(A.transpose() * P + P * A) - 2.0 * r.decay_rate * P;
      const double lmin = Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (M + M.transpose()))
                              .eigenvalues()
                              .minCoeff();
      ASSERT_GE(lmin, -1e-9 * M.norm()) << "trial " << trial;
    }
  }
  if (std::getenv("ADRCERT_ROBUST_STATS"))
    std::fprintf(stderr, "pd certified %d, beyond the common V %d\n", certified, beyond_common);
  EXPECT_GT(certified, 100);
  EXPECT_GE(beyond_common, 1);
}

// A lag-only box on the paper plant: the V affine in 1/T reaches the exact robust ω_max,
// which the common V does not (figures from robust.ipynb's lag boxes at κ = 0.1).
TEST(RobustCertificate, ParameterDependentRowClosesTheLagGap) {
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  RobustBox box = NominalBox(plant, DisturbanceCompensation::kObserver);
  box.T_lo[0] = 0.1 / 1.3;
  box.T_hi[0] = 0.13;
  const ScaledGains g = BandwidthGains(1, 1.0, 0.1);
  LogScanOptions scan;
  scan.lo = 1e-2;
  scan.hi = 1e4;
  const IntervalSet ex = RobustExactOmegaIntervals(box, g, scan);
  LogScanOptions coarse = scan;
  coarse.points_per_decade = 10;
  RobustCertificateOptions o;
  const IntervalSet common = RobustCertifiedOmegaIntervals(box, g, ex, coarse, o);
  o.parameter_dependent = true;
  const IntervalSet pd = RobustCertifiedOmegaIntervals(box, g, ex, coarse, o);
  ASSERT_TRUE(ex.sup() && common.sup() && pd.sup());
  EXPECT_NEAR(*ex.sup(), 27.8966, 1e-3 + 1.01 * ex.intervals.back().bracket * 27.8966);
  EXPECT_NEAR(*common.sup(), 22.066, 1e-2);
  EXPECT_NEAR(*pd.sup(), *ex.sup(), 1e-4 * *ex.sup());
  EXPECT_LE(*pd.sup(), *ex.sup());
}

// The exact robust edge against dense sampling: the edge from a 7-point-per-coordinate
// grid of the box (bisected to 1e-10) never lies below ours by more than 1e-6 (our search
// covers the grid's corners and refines beyond them), and equals ours to 1e-6 when the
// grid's worst point is a corner (then both see the same crossing).
TEST(RobustExact, EdgesMatchDenseSampling) {
  std::mt19937 rng(1104);
  int compared = 0, corner_matches = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Case c = RandomCase(rng, 4 * trial);  // n = 1
    const RobustBox& b = c.box;
    LogScanOptions scan;
    scan.lo = 1e-3 / b.T_hi[0];
    scan.hi = 1e4 / b.T_hi[0];
    scan.points_per_decade = 20;
    const IntervalSet ex = RobustExactOmegaIntervals(b, c.gains, scan, SearchOnly());
    if (ex.empty() || !ex.intervals.front().hi) continue;
    const double edge = *ex.intervals.front().hi;
    // Dense grid: coordinates s, T (log; T → 0 as 1e-6·T_hi and the lag-free loop),
    // friction, compensation.
    const int m = 7;
    ScaledGains g = c.gains;
    auto grid_max = [&](double omega, bool* corner) {
      g.omega = omega;
      const PhysicalGains pg = ToPhysical(g);
      double worst = -1e300;
      for (int a = 0; a < m; ++a)
        for (int t = 0; t < m; ++t)
          for (int f = 0; f < m; ++f)
            for (int h = 0; h < m; ++h) {
              const bool sc = b.s_lo[0] == b.s_hi[0], tc = b.T_lo[0] == b.T_hi[0];
              const bool fc = b.friction_lo[0] == b.friction_hi[0];
              const bool hc = b.compensation_lo[0] == b.compensation_hi[0];
              if ((sc && a) || (tc && t) || (fc && f) || (hc && h)) continue;
              RobustPoint p;
              p.s = VectorXd::Constant(1, b.s_lo[0] + (b.s_hi[0] - b.s_lo[0]) * a / (m - 1.0));
              const double lo = b.T_lo[0] > 0.0 ? b.T_lo[0] : 1e-6 * b.T_hi[0];
              p.tau = VectorXd::Constant(1, 1.0 / (lo * std::pow(b.T_hi[0] / lo, t / (m - 1.0))));
              p.friction = VectorXd::Constant(
                  1, b.friction_lo[0] + (b.friction_hi[0] - b.friction_lo[0]) * f / (m - 1.0));
              p.secant = p.slope = VectorXd::Constant(
                  1, b.compensation_lo[0] +
                         (b.compensation_hi[0] - b.compensation_lo[0]) * h / (m - 1.0));
              double v = SpectralAbscissa(RobustLoopMatrix(b, pg, p));
              if (t == 0 && b.T_lo[0] == 0.0)
                v = std::max(v, SpectralAbscissa(RobustReducedLoopMatrix(b, pg, p)));
              if (v > worst) {
                worst = v;
                *corner = (sc || a == 0 || a == m - 1) && (tc || t == 0 || t == m - 1) &&
                          (fc || f == 0 || f == m - 1) && (hc || h == 0 || h == m - 1);
              }
            }
      return worst;
    };
    bool corner = false;
    // Bracket the sampled edge: stable by sampling just inside ours (a superset search
    // found it stable), unstable somewhere above.
    double lo = edge * (1.0 - 1e-7), hi = edge * 1.5;
    if (!(grid_max(lo, &corner) < 0.0) || !(grid_max(hi, &corner) >= 0.0)) continue;
    while (hi - lo > 1e-10 * hi) {
      const double mid = std::sqrt(lo * hi);
      (grid_max(mid, &corner) < 0.0 ? lo : hi) = mid;
    }
    grid_max(hi, &corner);
    ++compared;
    EXPECT_LE(edge, lo * (1.0 + 1e-6)) << "trial " << trial;
    if (corner) {
      ++corner_matches;
      EXPECT_NEAR(edge, lo, 1e-6 * lo) << "trial " << trial;
    }
  }
  if (std::getenv("ADRCERT_ROBUST_STATS"))
    std::fprintf(stderr, "compared %d corner %d\n", compared, corner_matches);
  EXPECT_GE(compared, 20);
  EXPECT_GE(corner_matches, 10);
}

// The paper's block-diagonal certificate (and the optimized one) is a ũ-decoupled V for
// every T ≤ T: the robust certified set contains the optimized set on random plants with
// B_model = B, w_c on, the default box.
TEST(RobustCertificate, ContainsTheOptimizedBlockDiagonalSet) {
  std::mt19937 rng(1105);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 1 + trial % 2;
    const Plant plant = testing::RandomPlant(rng, n);
    const ScaledGains g = trial % 3 ? BandwidthGains(n, 1.0, LogUniform(rng, 0.01, 1.0))
                                    : testing::RandomScaledGains(rng, n);
    RobustBox box = NominalBox(plant, DisturbanceCompensation::kObserver);
    box.T_lo.setZero();
    LogScanOptions scan;
    scan.lo = 1e-3 / plant.T.maxCoeff();
    scan.hi = 1e3 / plant.T.maxCoeff();
    scan.points_per_decade = 10;
    const IntervalSet ex = StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
    const IntervalSet opt = OptimizedCertificateOmegaIntervals(plant, g, ex, scan);
    if (opt.empty() || !opt.sup()) continue;
    const IntervalSet rex = RobustExactOmegaIntervals(box, g, scan, SearchOnly());
    const IntervalSet rc = RobustCertifiedOmegaIntervals(box, g, rex, scan);
    ASSERT_FALSE(rc.empty()) << trial;
    ASSERT_TRUE(rc.sup()) << trial;
    EXPECT_GE(*rc.sup(), *opt.sup() * (1.0 - 1e-5)) << trial;
    ASSERT_TRUE(rex.sup());
    EXPECT_LE(*rc.sup(), *rex.sup() * (1.0 + 1e-9)) << trial;
  }
}

// The barrier method and DSDP never contradict each other: a box one solver certifies
// (with its P verified independently) is never declared not_found by the other.
TEST(RobustCertificate, BarrierAndDsdpAgree) {
  if (!adrcert::internal::DsdpAvailable()) GTEST_SKIP() << "built without DSDP";
  std::mt19937 rng(1106);
  int both = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Case c = RandomCase(rng, trial);
    const PhysicalGains pg = ToPhysical(c.gains);
    RobustCertificateOptions o;
    o.maximize_decay = false;
    const RobustCertificate a = SearchRobustCertificate(c.box, pg, o);
    o.solver = RobustCertificateOptions::Solver::kDsdp;
    const RobustCertificate d = SearchRobustCertificate(c.box, pg, o);
    EXPECT_FALSE(a.certified() && d.status == RobustCertificate::Status::kNotFound)
        << "trial " << trial << ": " << d.note;
    EXPECT_FALSE(d.certified() && a.status == RobustCertificate::Status::kNotFound)
        << "trial " << trial << ": " << a.note;
    both += a.certified() && d.certified();
  }
  if (std::getenv("ADRCERT_ROBUST_STATS")) std::fprintf(stderr, "both certified %d\n", both);
  EXPECT_GT(both, 20);
}

// A C++ caller of Certify() sees the robust exact verdict that a certificate implies
// (docs/theory.md §11): with T = 1e-6 s and κ = 1e-4 the box search is undecided
// (double-precision eigenvalues within rounding of the axis at the lag-free corner), the
// common ũ-decoupled V is verified, and the verdict is proved by it — in the library, and the
// JSON says what the library decided. The implication itself is checked at 60 fixed lags
// over the box, T from 1e-4·T_hi to T_hi: AᵀP + PA ≺ 0 proved on the enclosed loop matrix
// with the certificate's P.
TEST(RobustCertify, ACertificateImpliesTheExactVerdictInTheLibrary) {
  const Scenario s = ParseScenario(R"({"plant": {"B": 1.0, "T": 1e-6},
      "gains": {"omega": 1.0, "kappa": 1e-4}})",
                                   "test");
  const CertifySummary r = Certify(s);
  ASSERT_FALSE(r.robust.exact.stable) << "the search alone decides this box now";
  ASSERT_TRUE(r.robust.certified.certified()) << r.robust.certified.note;
  EXPECT_EQ(r.verdicts.robust_exact.verdict, Verdict::kProved);
  EXPECT_EQ(r.verdicts.robust_exact.decided_by, "robust_certificate");
  const auto j = nlohmann::json::parse(CertifyJson(s, r));
  EXPECT_EQ(j["robust"]["exact"]["stable"], true);
  EXPECT_EQ(j["robust"]["exact"]["decided_by"], "robust_certificate");

  const PhysicalGains physical = s.physical();
  RobustPoint theta = r.robust.certified.vertices.front().point;
  int proved = 0;
  for (int k = 0; k < 60; ++k) {
    const double T = 1e-6 * std::pow(1e-4, k / 59.0);
    theta.tau = VectorXd::Constant(1, 1.0 / T);
    const EnclosedMatrix M = EnclosedRobustLoopMatrix(r.robust.box, physical, theta);
    ASSERT_GT(M.mid.rows(), 0);
    EXPECT_TRUE(VerifiedLyapunovDecrease(r.robust.certified.P, M)) << "T = " << T;
    proved += VerifiedLyapunovDecrease(r.robust.certified.P, M);
  }
  EXPECT_EQ(proved, 60);
}

// Every robust certificate holds for the loop's own vertex matrices, not only for their
// double-precision midpoints: over 81 extreme one-axis loops (B 1e-8 … 1e8, T 1e-6 … 10 s,
// ω 1e-3 … 1e3, κ 1e-5 … 1, the default box) each certified P is proved, independently of
// the search, to satisfy P ≻ 0 and −(ÃᵀP + PÃ) ≻ 0 for every matrix Ã of each vertex's
// enclosure. Among them the paper plant at κ = 1e-5, ω = 0.001, whose margin-tested P was
// not such a proof, is no longer certified.
TEST(RobustCertificate, EveryCertificateHoldsOnTheEnclosedVertexMatrices) {
  int certified = 0, cases = 0;
  for (const char* B : {"1e-8", "1", "1e8"})
    for (const char* T : {"1e-6", "0.1", "10"})
      for (const char* w : {"1e-3", "1", "1e3"})
        for (const char* k : {"1e-5", "1e-2", "1"}) {
          const Scenario s = ParseScenario(std::string(R"({"plant": {"B": )") + B +
                                               R"(, "T": )" + T + R"(}, "gains": {"omega": )" + w +
                                               R"(, "kappa": )" + k + "}}",
                                           "test");
          const RobustBox box = RobustBoxOf(s);
          const PhysicalGains p = s.physical();
          const RobustCertificate c = SearchRobustCertificate(box, p);
          ++cases;
          if (!c.certified()) continue;
          ++certified;
          for (const RobustVertex& v : c.vertices) {
            const EnclosedMatrix M = EnclosedRobustLoopMatrix(box, p, v.point);
            EXPECT_TRUE(VerifiedLyapunovCertificate(c.P, MatrixXd::Zero(c.P.rows(), c.P.cols()), M))
                << "B " << B << ", T " << T << ", omega " << w << ", kappa " << k;
          }
          if (std::string(B) == "1" && std::string(T) == "0.1" && std::string(w) == "1e-3" &&
              std::string(k) == "1e-5")
            ADD_FAILURE() << "the margin-tested P at kappa = 1e-5 is certified again";
        }
  EXPECT_EQ(cases, 81);
  EXPECT_GE(certified, 40);
}

// Friction that opposes motion only damps: a scenario's box covers the slopes [0, fc·ft];
// the printed sign gives [−fc·ft, 0]; h_u "estimate" adds the compensation's range.
TEST(RobustBoxOf, FromTheScenario) {
  Scenario s = ParseScenario(R"({"plant": {"B": [[2, 0], [0, 3]], "T": [0.01, 0.02]},
      "gains": {"omega": 5, "kappa": 0.1},
      "disturbance": {"friction": {"fc": [0.5, 0.15], "ft": 1000}},
      "compensation": {"h_u": "estimate"}})",
                             "test");
  RobustBox b = RobustBoxOf(s);
  EXPECT_EQ(b.T_lo, VectorXd::Zero(2));
  EXPECT_EQ(b.T_hi, s.plant.T);
  EXPECT_EQ(b.friction_lo, VectorXd::Zero(2));
  EXPECT_NEAR(b.friction_hi[0], 500.0, 1e-12);
  EXPECT_NEAR(b.friction_hi[1], 150.0, 1e-12);
  EXPECT_NEAR(b.compensation_hi[1], 150.0, 1e-12);
  EXPECT_TRUE(b.decoupled());
  s = ParseScenario(R"({"plant": {"B": 2, "B_model": 1.8, "T": 0.01},
      "gains": {"omega": 5, "kappa": 0.1},
      "uncertainty": {"B_scale": [0.8, 1.5], "T": [0.005, 0.02]},
      "disturbance": {"friction": {"fc": 0.5, "ft": 100, "paper_sign": true}}})",
                    "test");
  b = RobustBoxOf(s);
  EXPECT_EQ(b.B_ref(0, 0), 1.8);  // B = s·B_model
  EXPECT_EQ(b.s_lo[0], 0.8);
  EXPECT_EQ(b.s_hi[0], 1.5);
  EXPECT_EQ(b.T_lo[0], 0.005);
  EXPECT_NEAR(b.friction_lo[0], -50.0, 1e-12);
  EXPECT_EQ(b.friction_hi[0], 0.0);
  // An uncertainty field without T keeps the plant's T fixed.
  s = ParseScenario(R"({"plant": {"B": [[2, 0.1], [0, 1]], "T": [0.01, 0.02]},
      "gains": {"omega": 5, "kappa": 0.1}, "uncertainty": {"B_scale": [[0.9, 1.1], [1, 2]]}})",
                    "test");
  b = RobustBoxOf(s);
  EXPECT_EQ(b.T_lo, s.plant.T);
  EXPECT_FALSE(b.s_common);
  EXPECT_EQ(b.s_hi[1], 2.0);
  EXPECT_FALSE(b.decoupled());
}

TEST(Uncertainty, BadFieldsNameTheField) {
  const std::string base = R"({"plant": {"B": [[1, 0], [0, 2]], "T": [0.1, 0.1]},
      "gains": {"omega": 5, "kappa": 0.1}, "uncertainty": )";
  const std::pair<const char*, const char*> rows[] = {
      {R"({"B_scale": [2, 1]})", "uncertainty.B_scale = [2,1]: expected [lo, hi] with lo <= hi"},
      {R"({"B_scale": [0, 1]})", "uncertainty.B_scale[0] = 0"},
      {R"({"B_scale": [1]})", "uncertainty.B_scale = [1]: expected [lo, hi]"},
      {R"({"B_scale": [[1, 2]]})",
       "uncertainty.B_scale = [[1,2]]: expected one [lo, hi] pair per axis (2)"},
      {R"({"B_scale": "x"})", "uncertainty.B_scale = \"x\""},
      {R"({"T": [-1, 1]})", "uncertainty.T[0] = -1"},
      {R"({"T": [0, 0]})", "uncertainty.T = [0, 0]: expected hi"},
      {R"({"T": [1e5, 2e5]})", "uncertainty.T[0] = 100000"},
      {R"({"T": [[0, 0.1], [0.2, 0.1]]})",
       "uncertainty.T[1] = [0.2,0.1]: expected [lo, hi] with lo <= hi"},
      {R"({"Tmax": 1})", "uncertainty.Tmax"},
      {R"(3)", "uncertainty = 3"},
  };
  for (const auto& [u, needle] : rows) {
    try {
      ParseScenario(base + u + "}", "f");
      ADD_FAILURE() << u;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

TEST(RobustBox, ValidationNamesTheField) {
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  RobustBox b = NominalBox(plant, DisturbanceCompensation::kObserver);
  const PhysicalGains pg = ToPhysical(BandwidthGains(1, 1.0, 0.1));
  b.s_lo[0] = 2.0;
  EXPECT_THROW(AnalyzeRobustExact(b, pg), std::invalid_argument);
  b = NominalBox(plant, DisturbanceCompensation::kObserver);
  b.T_hi[0] = 0.0;
  b.T_lo[0] = 0.0;
  try {
    SearchRobustCertificate(b, pg);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robust.T[0] = 0: expected a positive upper end"),
              std::string::npos)
        << e.what();
  }
  b = NominalBox(plant, DisturbanceCompensation::kObserver);
  RobustCertificateOptions o;
  o.decay_tolerance = 0.0;
  EXPECT_THROW(SearchRobustCertificate(b, pg, o), std::invalid_argument);
  RobustExactOptions e;
  e.sweeps = -1;
  EXPECT_THROW(AnalyzeRobustExact(b, pg, e), std::invalid_argument);
}

}  // namespace
}  // namespace adrcert
