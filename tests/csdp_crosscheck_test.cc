// Cross-check of the certificate search against an independent SDP solver (CSDP, Borchers
// 1999, Debian's libsdp-dev): the certified ω_max must be within 5 % of the convex
// problem's own boundary (the target is 5 %; checked at 2 %).
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cstdio>
#include <cstdlib>
#include <random>

extern "C" {
#include <csdp/declarations.h>
}

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/exact_stability.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;

// max s subject to −(P A + Aᵀ P) − s I ⪰ 0, P = diag(Pc, Po, γI) ⪰ 0, tr P = 1, written in
// CSDP's dual form min aᵀy s.t. Σ y_i A_i − C ⪰ 0 with y = (entries of Pc, Po; γ; s).
// Returns s*, or NaN when CSDP reports failure. CSDP's iteration log is silenced.
double CsdpMaxS(const MatrixXd& A, int n) {
  const int N = 6 * n;
  std::vector<std::pair<int, int>> vars;
  for (int i = 0; i < 2 * n; ++i)
    for (int j = i; j < 2 * n; ++j) vars.emplace_back(i, j);
  for (int i = 2 * n; i < 5 * n; ++i)
    for (int j = i; j < 5 * n; ++j) vars.emplace_back(i, j);
  const int mp = static_cast<int>(vars.size());
  const int k = mp + 2;  // + γ, s
  // Blocks: 1 = Q (N), 2 = Pc (2n), 3 = Po (3n), 4 = diag(γ, tr − 1, 1 − tr).
  const int sizes[5] = {0, N, 2 * n, 3 * n, 3};
  struct blockmatrix C;
  C.nblocks = 4;
  C.blocks = static_cast<struct blockrec*>(malloc(5 * sizeof(struct blockrec)));
  for (int b = 1; b <= 3; ++b) {
    C.blocks[b].blockcategory = MATRIX;
    C.blocks[b].blocksize = sizes[b];
    C.blocks[b].data.mat = static_cast<double*>(calloc(sizes[b] * sizes[b], sizeof(double)));
  }
  C.blocks[4].blockcategory = DIAG;
  C.blocks[4].blocksize = 3;
  C.blocks[4].data.vec = static_cast<double*>(calloc(4, sizeof(double)));
  C.blocks[4].data.vec[2] = 1.0;   // tr P − 1 ≥ 0
  C.blocks[4].data.vec[3] = -1.0;  // 1 − tr P ≥ 0
  double* a = static_cast<double*>(calloc(k + 1, sizeof(double)));
  a[k] = -1.0;  // minimize −s
  auto* constraints =
      static_cast<struct constraintmatrix*>(malloc((k + 1) * sizeof(struct constraintmatrix)));
  auto add_block = [&](int con, int blk, const std::vector<std::tuple<int, int, double>>& e) {
    auto* sb = static_cast<struct sparseblock*>(malloc(sizeof(struct sparseblock)));
    sb->blocknum = blk;
    sb->blocksize = sizes[blk];
    sb->constraintnum = con;
    sb->next = constraints[con].blocks;
    sb->nextbyblock = nullptr;
    sb->numentries = static_cast<int>(e.size());
    sb->entries = static_cast<double*>(malloc((e.size() + 1) * sizeof(double)));
    sb->iindices = static_cast<int*>(malloc((e.size() + 1) * sizeof(int)));
    sb->jindices = static_cast<int*>(malloc((e.size() + 1) * sizeof(int)));
    for (std::size_t t = 0; t < e.size(); ++t) {
      sb->iindices[t + 1] = std::get<0>(e[t]);
      sb->jindices[t + 1] = std::get<1>(e[t]);
      sb->entries[t + 1] = std::get<2>(e[t]);
    }
    constraints[con].blocks = sb;
  };
  auto upper = [&](const MatrixXd& M) {
    std::vector<std::tuple<int, int, double>> e;
    for (int i = 0; i < M.rows(); ++i)
      for (int j = i; j < M.cols(); ++j)
        if (M(i, j) != 0.0) e.emplace_back(i + 1, j + 1, M(i, j));
    return e;
  };
  for (int c = 1; c <= k; ++c) constraints[c].blocks = nullptr;
  for (int v = 0; v < mp; ++v) {
    const auto [i, j] = vars[v];
    MatrixXd E = MatrixXd::Zero(N, N);
    E(i, j) = E(j, i) = 1.0;
    const int blk = i < 2 * n ? 2 : 3;
    const int off = i < 2 * n ? 0 : 2 * n;
    const double tr = i == j ? 1.0 : 0.0;
    if (tr != 0.0) add_block(v + 1, 4, {{2, 2, tr}, {3, 3, -tr}});  // trace rows: diagonal only
    MatrixXd Eb = MatrixXd::Zero(sizes[blk], sizes[blk]);
    Eb(i - off, j - off) = Eb(j - off, i - off) = 1.0;
    add_block(v + 1, blk, upper(Eb));
    add_block(v + 1, 1, upper(-(E * A + A.transpose() * E)));
  }
  {  // γ
    MatrixXd E = MatrixXd::Zero(N, N);
    E.block(5 * n, 5 * n, n, n).setIdentity();
    add_block(mp + 1, 4, {{1, 1, 1.0}, {2, 2, double(n)}, {3, 3, -double(n)}});
    add_block(mp + 1, 1, upper(-(E * A + A.transpose() * E)));
  }
  add_block(k, 1, upper(-MatrixXd::Identity(N, N)));  // − s I
  struct blockmatrix X, Z;
  double* y = nullptr;
  double pobj = 0, dobj = 0;
  std::fflush(stdout);
  const int saved = dup(STDOUT_FILENO);
  FILE* devnull = std::fopen("/dev/null", "w");
  dup2(fileno(devnull), STDOUT_FILENO);
  initsoln(N + 2 * n + 3 * n + 3, k, C, a, constraints, &X, &y, &Z);
  const int ret = easy_sdp(N + 5 * n + 3, k, C, a, constraints, 0.0, &X, &y, &Z, &pobj, &dobj);
  std::fflush(stdout);
  dup2(saved, STDOUT_FILENO);
  close(saved);
  std::fclose(devnull);
  const double s = y[k];
  free_prob(N + 5 * n + 3, k, C, a, constraints, X, y, Z);
  return ret == 0 || ret == 3 ? s : std::nan("");
}

// A_s/ω after a diagonal similarity D⁻¹ A_s D with D from Osborne/Parlett–Reinsch
// balancing (written out here, independent of the library's search), the ũ entries of D
// forced equal so that block-diagonal P stay block-diagonal: the certificate set is
// unchanged and CSDP sees a well-scaled problem.
MatrixXd ScaledForSdp(const Plant& plant, const ScaledGains& g) {
  const int n = plant.n(), N = 6 * n;
  MatrixXd A = ScaledErrorDynamicsMatrix(plant, g) / g.omega;
  Eigen::VectorXd d = Eigen::VectorXd::Ones(N);
  for (int sweep = 0; sweep < 200; ++sweep) {
    bool done = true;
    for (int i = 0; i < N; ++i) {
      const double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i));
      const double r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i));
      if (c == 0.0 || r == 0.0) continue;
      const double f = std::sqrt(r / c);
      if (std::abs(std::log(f)) > 0.01) {
        done = false;
        A.row(i) /= f;
        A.col(i) *= f;
        d[i] *= f;
      }
    }
    if (done) break;
  }
  // Undo, then apply the structure-preserving version (common ũ factor).
  d.tail(n).setConstant(std::exp(d.tail(n).array().log().mean()));
  return d.cwiseInverse().asDiagonal() * ScaledErrorDynamicsMatrix(plant, g) * d.asDiagonal() /
         g.omega;
}

double CertifiedOmegaMax(const Plant& plant, const ScaledGains& g) {
  LogScanOptions scan;
  const IntervalSet exact =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
  scan.points_per_decade = 10;
  scan.relative_tolerance = 1e-6;
  const IntervalSet opt = OptimizedCertificateOmegaIntervals(plant, g, exact, scan);
  return opt.sup().value_or(0.0);
}

TEST(CsdpCrossCheck, CertifiedOmegaMaxWithinTwoPercentOfTheSdpBoundary) {
  std::mt19937 rng(31);
  std::vector<std::pair<Plant, ScaledGains>> cases;
  cases.emplace_back(MakePlant(MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, 0.1)),
                     BandwidthGains(1, 1.0, 0.01));  // the paper's plant
  for (int i = 0; i < 4; ++i)
    cases.emplace_back(testing::RandomPlant(rng, 1 + i % 2),
                       testing::RandomScaledGains(rng, 1 + i % 2));
  int checked = 0;
  for (auto& [plant, g] : cases) {
    const double wc = CertifiedOmegaMax(plant, g);
    if (!(wc > 0.0)) continue;
    ++checked;
    ScaledGains above = g, below = g;
    above.omega = 1.02 * wc;
    below.omega = 0.98 * wc;
    const double s_above = CsdpMaxS(ScaledForSdp(plant, above), plant.n());
    const double s_below = CsdpMaxS(ScaledForSdp(plant, below), plant.n());
    ASSERT_TRUE(std::isfinite(s_above) && std::isfinite(s_below));
    EXPECT_LT(s_above, 0.0) << "CSDP certifies 5 % above our omega_max = " << wc;
    EXPECT_GT(s_below, 0.0) << "CSDP finds no certificate 5 % below our omega_max = " << wc;
  }
  EXPECT_GE(checked, 3);
}

}  // namespace
}  // namespace adrcert
