#include "adrcert/analysis/certificate_search.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/numerics/spectral.h"
#include "analysis/lmi/block_diagonal.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Margin μ = λ_min(Q_Y1, P) recomputed from the printed P̄c, P̄o only (block formula).
double IndependentMargin(const Plant& plant, const ScaledGains& g, const MatrixXd& Pc,
                         const MatrixXd& Po) {
  return GeneralizedLambdaMin(QY1Matrix(plant, g, Pc, Po), testing::BlockP(Pc, Po))
      .value_or(-std::numeric_limits<double>::infinity());
}

struct Case {
  Plant plant;
  ScaledGains gains;
};

Case RandomCase(std::mt19937& rng, int n) {
  Case c{testing::RandomPlant(rng, n), testing::RandomScaledGains(rng, n)};
  // ωT spread over the stable/unstable transition of typical loops.
  c.gains.omega = testing::LogUniform(rng, 1e-2, 1e2) / c.plant.T.maxCoeff();
  return c;
}

TEST(CertificateSearch, NeverCertifiesAnUnstableLoop) {
  // Lyapunov's theorem: Q(P) ≻ 0 with block-diagonal P ⇒ A_s Hurwitz. Over 1000 random
  // cases no certificate may be reported where the exact spectral abscissa is ≥ 0, and a
  // certified decay margin never exceeds the spectral bound μ ≤ −2α/ω.
  std::mt19937 rng(1000);
  int unstable = 0, certified = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = 1 + trial % 2;
    const Case c = RandomCase(rng, n);
    const double alpha = SpectralAbscissa(ScaledErrorDynamicsMatrix(c.plant, c.gains));
    CertificateSearcher searcher(c.plant, c.gains);
    const bool exists = searcher.Exists(c.gains.omega) == Verdict::kProved;
    unstable += alpha >= 0.0;
    certified += exists;
    if (alpha >= 0.0) {
      EXPECT_FALSE(exists) << "trial " << trial;
    }
    if (trial % 5 == 0) {  // the full search on a fifth of the cases
      const OptimizedCertificate oc = searcher.Optimize(c.gains.omega);
      ASSERT_NE(oc.status, OptimizedCertificate::Status::kVerificationFailed) << trial;
      if (alpha >= 0.0) {
        EXPECT_FALSE(oc.certified()) << "trial " << trial;
      }
      if (oc.certified()) {
        EXPECT_LE(oc.margin, -2.0 * alpha / c.gains.omega * (1 + 1e-9)) << "trial " << trial;
        EXPECT_NEAR(IndependentMargin(c.plant, c.gains, oc.Pc, oc.Po), oc.margin,
                    1e-8 * std::abs(oc.margin));
        EXPECT_TRUE(
            CheckPositiveDefinite(QY1Matrix(c.plant, c.gains, oc.Pc, oc.Po)).positive_definite);
        EXPECT_TRUE(exists) << "Optimize certified where Exists did not, trial " << trial;
      }
    }
  }
  // Both branches are exercised.
  EXPECT_GT(unstable, 100);
  EXPECT_GT(certified, 100);
}

TEST(CertificateSearch, NeverBelowThePaperIdentityMargin) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 2;
    const Case c = RandomCase(rng, n);
    const PaperCertificate paper = EvaluatePaperCertificate(c.plant, c.gains, IdentityWeights(n));
    const OptimizedCertificate oc = SearchCertificate(c.plant, c.gains);
    EXPECT_GE(oc.margin, paper.decay_margin - 1e-9 * std::abs(paper.decay_margin)) << trial;
    if (paper.certified()) {
      EXPECT_TRUE(oc.certified()) << trial;
    }
  }
}

TEST(CertificateSearch, OptimumIsStationary) {
  // No random block-diagonal direction improves the margin beyond the solver tolerance.
  std::mt19937 rng(77);
  int checked = 0;
  for (int trial = 0; trial < 40 && checked < 12; ++trial) {
    const int n = 1 + trial % 2;
    const Case c = RandomCase(rng, n);
    const OptimizedCertificate oc = SearchCertificate(c.plant, c.gains);
    if (!oc.certified()) continue;
    ++checked;
    const double mu = IndependentMargin(c.plant, c.gains, oc.Pc, oc.Po);
    for (int d = 0; d < 50; ++d) {
      for (double eps : {1e-2, 1e-4}) {
        MatrixXd Dc = testing::RandomSpd(rng, 2 * n) - testing::RandomSpd(rng, 2 * n);
        MatrixXd Do = testing::RandomSpd(rng, 3 * n) - testing::RandomSpd(rng, 3 * n);
        // Relative perturbation of each block (the blocks live on different scales).
        const MatrixXd Pc = oc.Pc + eps * oc.Pc.norm() / Dc.norm() * Dc;
        const MatrixXd Po = oc.Po + eps * oc.Po.norm() / Do.norm() * Do;
        if (Eigen::LLT<MatrixXd>(Pc).info() != Eigen::Success ||
            Eigen::LLT<MatrixXd>(Po).info() != Eigen::Success)
          continue;
        EXPECT_LE(IndependentMargin(c.plant, c.gains, Pc, Po), mu + 1e-3 * std::abs(mu))
            << "trial " << trial << " eps " << eps;
      }
    }
  }
  EXPECT_GE(checked, 12);
}

TEST(CertificateSearch, PaperPlantHierarchy) {
  // docs/theory.md §7: for the paper's simulation plant at κ = 0.01 the identity certificate is
  // empty while the optimized one is not: {paper} ⊆ {optimized} ⊆ {exact}.
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const ScaledGains g = BandwidthGains(1, 1.0, 0.01);
  const LogScanOptions scan;
  const IntervalSet exact =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
  const IntervalSet paper = PaperCertificateOmegaIntervals(plant, g, IdentityWeights(1), scan);
  LogScanOptions coarse = scan;
  coarse.points_per_decade = 10;
  const IntervalSet opt = OptimizedCertificateOmegaIntervals(plant, g, exact, coarse);
  EXPECT_TRUE(paper.empty());
  ASSERT_EQ(opt.intervals.size(), 1u);
  EXPECT_EQ(opt.intervals[0].lo, 0.0);
  ASSERT_TRUE(opt.sup().has_value());
  EXPECT_LT(*opt.sup(), *exact.sup());
  EXPECT_GT(*opt.sup(), 0.01 * *exact.sup());
  // The boundary is a genuine one: certified just inside, not just outside.
  ScaledGains in = g, out = g;
  in.omega = *opt.sup() * (1 - 1e-3);
  out.omega = *opt.sup() * (1 + 1e-3);
  EXPECT_TRUE(SearchCertificate(plant, in).certified());
  EXPECT_FALSE(SearchCertificate(plant, out).certified());
}

TEST(CertificateSearch, SmallOmegaTLimitReachesTheControllerDecayRate) {
  // As ωT → 0 the loop's slowest poles are the controller's −κω (double), so V' ≤ −ωμV
  // allows at most μ = 2κ; the block-diagonal certificate attains it in the limit.
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const double kappa = 0.01;
  const OptimizedCertificate oc = SearchCertificate(plant, BandwidthGains(1, 1e-3, kappa));
  ASSERT_TRUE(oc.certified());
  EXPECT_LE(oc.margin, 2 * kappa * (1 + 1e-6));
  EXPECT_GE(oc.margin, 0.95 * 2 * kappa);
}

TEST(CertificateSearch, PhysicalGainsIndependentOfScalingChoice) {
  // docs/theory.md §4: the certificate's existence does not depend on the ω used to scale
  // physical gains, and the decay rate ωμ (1/s) is the same: the scalings differ by a
  // block-diagonal congruence. Paper Table 2 gains with an assumed T = 0.5 ms.
  Eigen::MatrixXd B(2, 2);
  B << 0.2, 0.0, 0.0, 1.0 / 30.0;
  const Plant plant = MakePlant(B, VectorXd::Constant(2, 5e-4));
  PhysicalGains pg;
  pg.Kp = Eigen::Vector2d(225, 225);
  pg.Kd = Eigen::Vector2d(24, 24);
  pg.K1 = Eigen::Vector2d(1.2e3, 2.4e2);
  pg.K2 = Eigen::Vector2d(5.7e5, 2.28e4);
  pg.K3 = Eigen::Vector2d(1e8, 0.8e6);
  const OptimizedCertificate a = SearchCertificate(plant, ToScaled(pg, 400.0, 0.03));
  const OptimizedCertificate b = SearchCertificate(plant, ToScaled(pg, 80.0, 0.15));
  const OptimizedCertificate c = SearchCertificate(plant, ToScaled(pg, 1000.0, 0.012));
  ASSERT_TRUE(a.certified());
  EXPECT_TRUE(b.certified());
  EXPECT_TRUE(c.certified());
  EXPECT_NEAR(80.0 * b.margin / (400.0 * a.margin), 1.0, 2e-3);
  EXPECT_NEAR(1000.0 * c.margin / (400.0 * a.margin), 1.0, 2e-3);
  // The T bound of each certificate, in seconds, is sound and tight for that certificate:
  // its P̄c, P̄o still certify at 0.9999·T_cert and no longer at 1.001·T_cert. It is not
  // the same across the scalings (1.69, 1.45, 1.72 here): the margin optimum is flat in
  // directions that move T_cert, and the search returns one of the maximizers.
  const std::pair<const OptimizedCertificate*, ScaledGains> found[] = {
      {&a, ToScaled(pg, 400.0, 0.03)},
      {&b, ToScaled(pg, 80.0, 0.15)},
      {&c, ToScaled(pg, 1000.0, 0.012)}};
  for (const auto& [oc, g] : found) {
    ASSERT_TRUE(oc->T_scale);
    EXPECT_GT(*oc->T_scale, 1.0);  // Table 2 gains tolerate more lag than the assumed 0.5 ms
    Plant p = plant;
    p.T = plant.T * (*oc->T_scale * (1 - 1e-4));
    EXPECT_TRUE(VerifyCertificate(p, g, oc->Pc, oc->Po).certified()) << g.omega;
    p.T = plant.T * (*oc->T_scale * (1 + 1e-3));
    EXPECT_FALSE(VerifyCertificate(p, g, oc->Pc, oc->Po).certified()) << g.omega;
  }
}

TEST(CertificateSearch, NotApplicableWithModelMismatch) {
  Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  plant.B_model(0, 0) = 1.2;
  const OptimizedCertificate oc = SearchCertificate(plant, BandwidthGains(1, 1.0, 0.01));
  EXPECT_EQ(oc.status, OptimizedCertificate::Status::kNotApplicable);
  EXPECT_FALSE(oc.certified());
}

// The method of centers' gradient and Hessian from the structure of the basis
// (BlockLmi::CenterDerivatives, O(N³ + m²)) against the dense products over the basis
// matrices Q_k, P_k themselves: g_k = tr(W L_k) + tr(V P_k),
// H_kl = tr(W L_k W L_l) + tr(V P_k V P_l), L_k = Q_k − cP_k (Boyd et al. 1994 §2.4).
TEST(CertificateSearch, StructuredCenterDerivativesEqualTheDenseProducts) {
  std::mt19937 rng(20261225);
  int checked = 0;
  for (int n = 1; n <= 3; ++n) {
    for (int trial = 0; trial < 4; ++trial) {
      const Case k = RandomCase(rng, n);
      internal::BlockLmi lmi(n);
      lmi.SetDynamics(ScaledErrorDynamicsMatrix(k.plant, k.gains), k.gains.omega);
      // A reference P ≻ 0 in the block class, and W, V ≻ 0 as the search has them.
      const int N = 6 * n;
      std::normal_distribution<double> z;
      const auto spd = [&](int d) {
        MatrixXd X(d, d);
        for (int i = 0; i < d; ++i)
          for (int j = 0; j < d; ++j) X(i, j) = z(rng);
        return MatrixXd(X * X.transpose() + MatrixXd::Identity(d, d));
      };
      MatrixXd P = MatrixXd::Zero(N, N);
      P.block(0, 0, 2 * n, 2 * n) = spd(2 * n);
      P.block(2 * n, 2 * n, 3 * n, 3 * n) = spd(3 * n);
      P.block(5 * n, 5 * n, n, n) = MatrixXd::Identity(n, n);
      lmi.Recenter(P);
      const MatrixXd W = spd(N), V = spd(N);
      const double c = z(rng);
      VectorXd g;
      MatrixXd H;
      lmi.CenterDerivatives(W, V, c, g, H);
      const int m = lmi.variables();
      ASSERT_EQ(g.size(), m);
      ASSERT_EQ(H.rows(), m);
      std::vector<MatrixXd> WL(m), VP(m);
      double scale = 0.0;
      for (int a = 0; a < m; ++a) {
        WL[a] = W * (lmi.Qk()[a] - c * lmi.Pk()[a]);
        VP[a] = V * lmi.Pk()[a];
      }
      for (int a = 0; a < m; ++a) {
        EXPECT_NEAR(g[a], WL[a].trace() + VP[a].trace(), 1e-11 * (WL[a].norm() + VP[a].norm()))
            << "n " << n << " k " << a;
        for (int b = 0; b < m; ++b) {
          const double dense = (WL[a] * WL[b]).trace() + (VP[a] * VP[b]).trace();
          const double bound = 1e-11 * (WL[a].norm() * WL[b].norm() + VP[a].norm() * VP[b].norm());
          scale = std::max(scale, std::abs(dense));
          EXPECT_NEAR(H(a, b), dense, bound) << "n " << n << " k " << a << " l " << b;
        }
      }
      EXPECT_GT(scale, 0.0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);
}

// Phase one's SDP beyond 2 axes carries its blocks in low-rank form as well (the SDP layer's
// Newton derivatives then come from the Gram matrix of L⁻¹Z): each variable's terms
// Σ coef·(z_x z_yᵀ + z_y z_xᵀ) must be its dense matrix F_k, the reference R's column too.
TEST(CertificateSearch, PhaseOneLowRankTermsAreItsMatrices) {
  std::mt19937 rng(20261226);
  int checked = 0;
  for (int n = 3; n <= 4; ++n) {
    const Case k = RandomCase(rng, n);
    internal::BlockLmi lmi(n);
    lmi.SetDynamics(ScaledErrorDynamicsMatrix(k.plant, k.gains), k.gains.omega);
    const ScaledLyapunovPair lp = SolveScaledLyapunov(k.gains, IdentityWeights(n));
    const MatrixXd P = CompositeP(lp.Pc, lp.Po, 1.0);
    lmi.Recenter(P);
    const internal::SdpProblem p = lmi.PhaseOneProblem(lmi.PHat(lmi.ToY(P)));
    ASSERT_EQ(p.blocks.size(), 2u);
    for (const internal::AffineLmiBlock& b : p.blocks) {
      ASSERT_EQ(b.terms.size(), b.Fk.size());
      for (std::size_t v = 0; v < b.Fk.size(); ++v) {
        MatrixXd F = MatrixXd::Zero(b.F0.rows(), b.F0.cols());
        for (const internal::LowRankTerm& t : b.terms[v])
          F += t.coef *
               (b.Z.col(t.x) * b.Z.col(t.y).transpose() + b.Z.col(t.y) * b.Z.col(t.x).transpose());
        EXPECT_LE((F - b.Fk[v]).norm(), 1e-12 * std::max(1.0, b.Fk[v].norm()))
            << "n " << n << " variable " << v;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 2 * (66 + 1) + 2 * (114 + 1));  // m = (13n² + 5n)/2, and s
}

TEST(CertificateSearch, OptionsValidation) {
  CertificateSearchOptions o;
  EXPECT_TRUE(o.Validate().empty());
  o.max_newton_steps = 1;
  EXPECT_NE(o.Validate().find("max_newton_steps = 1"), std::string::npos);
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  EXPECT_THROW(CertificateSearcher(plant, BandwidthGains(1, 1.0, 0.01), o), std::invalid_argument);
  o = CertificateSearchOptions{};
  o.max_center_iterations = 0;
  EXPECT_NE(o.Validate().find("max_center_iterations = 0"), std::string::npos);
  o = CertificateSearchOptions{};
  o.margin_tolerance = 0.0;
  EXPECT_FALSE(o.Validate().empty());
  CertificateSearcher s(plant, BandwidthGains(1, 1.0, 0.01));
  EXPECT_THROW(s.Exists(-1.0), std::invalid_argument);
  EXPECT_THROW(SearchCertificate(plant, BandwidthGains(2, 1.0, 0.01)), std::invalid_argument);
}

}  // namespace
}  // namespace adrcert
