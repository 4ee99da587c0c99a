#include "adrcert/analysis/sampled_robust_certificate.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "adrcert/analysis/sampled_robust.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "analysis/lmi/robust_margin.h"
#include "numerics/sdp/barrier.h"
#include "numerics/sdp/dsdp.h"
#include "sampled_box.h"

namespace adrcert {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string SampledRobustCertificateOptions::Validate() const { return internal::CellBudgetError(max_cells); }

namespace {

using Problem = internal::SampledBoxProblem;
using Cell = internal::ParameterCell;
using internal::CellMatrix;
using internal::CellModel;
using internal::Share;
using internal::Split;
using internal::WholeCell;

// The corner boxes of CellSteinDecrease: at most 2^kMaxCornerParameters.
constexpr int kMaxCornerParameters = 6;

// σ·A for every A of the box, the product's rounding enclosed.
EnclosedMatrix Scaled(const EnclosedMatrix& A, double sigma) {
  if (sigma == 1.0) return A;
  const MatrixXd mid = sigma * A.mid;
  return {mid, (sigma * A.rad + RoundingGamma(1.0) * mid.cwiseAbs()) * kRadiusInflation};
}
MultiTaylor Scaled(const MultiTaylor& F, double sigma) {
  if (sigma == 1.0) return F;
  MultiTaylor G = F;
  G.c0 = Scaled(F.c0, sigma);
  for (EnclosedMatrix& c : G.c1)
    if (c.mid.size() != 0) c = Scaled(c, sigma);
  G.R.rad = sigma * F.R.rad * kRadiusInflation;
  return G;
}
// The SDP candidates of the certificate, each with the last failing point added.
constexpr int kCuttingPlaneRounds = 3;
// A candidate's covering that has proved no cell after this many checks (at least; a quarter
// of the cell budget when that is more) is given up.
constexpr int kBarrenCells = 256;
// Cell models kept between the candidates' coverings.
constexpr std::size_t kKeptModels = 1 << 14;

// A cell as a map key.
using CellKey = std::pair<std::vector<double>, std::vector<double>>;
CellKey Key(const Cell& c) {
  return {std::vector<double>(c.lo.begin(), c.lo.end()),
          std::vector<double>(c.hi.begin(), c.hi.end())};
}

// A proved lower bound on λ_min(Pb − ÃᵀPbÃ) over every Ã of the balanced model F (F(t) for
// t in the cell's cube): first on F's one box; where that fails, on the box around the
// linear part c0 + Σ t_j c1_j at each corner t ∈ {−1, 1}^p of the parameters that move,
// widened by the remainder and the rounding of the sum — every Ã of the cell lies in the
// convex hull of those boxes, and P − AᵀPA is concave in A (AᵀPA is matrix-convex). Empty
// when not proved.
std::optional<double> CellSteinDecrease(const MatrixXd& Pb, const MultiTaylor& F) {
  if (std::optional<double> c = VerifiedSteinDecreaseLambdaMin(Pb, F.Range())) return c;
  std::vector<int> moving;
  for (int j = 0; j < static_cast<int>(F.c1.size()); ++j)
    if (F.c1[j].mid.size() != 0 && (F.c1[j].mid.array() != 0.0 || F.c1[j].rad.array() != 0.0).any())
      moving.push_back(j);
  const int p = static_cast<int>(moving.size());
  if (p == 0 || p > kMaxCornerParameters) return std::nullopt;
  MatrixXd size = F.c0.mid.cwiseAbs(), rad = F.c0.rad + F.R.rad;
  for (int j : moving) {
    size += F.c1[j].mid.cwiseAbs();
    rad += F.c1[j].rad;
  }
  rad = (rad + RoundingGamma(p + 1.0) * size) * kRadiusInflation;
  double c_min = std::numeric_limits<double>::infinity();
  for (int mask = 0; mask < (1 << p); ++mask) {
    MatrixXd mid = F.c0.mid;
    for (int b = 0; b < p; ++b)
      mid += ((mask & (1 << b)) ? 1.0 : -1.0) * F.c1[moving[b]].mid;
    const std::optional<double> c = VerifiedSteinDecreaseLambdaMin(Pb, EnclosedMatrix{mid, rad});
    if (!c) return std::nullopt;
    c_min = std::min(c_min, *c);
  }
  return c_min;
}

}  // namespace

namespace {

// The certificate of one box, its axes taken together.
SampledRobustCertificate CertifyOne(const RobustBox& box, const PhysicalGains& gains,
                                    const SampledLoop& loop,
                                    const SampledRobustCertificateOptions& options) {
  const int n = box.n();
  const Problem P{box, gains, loop, n, {}};
  const Cell whole = WholeCell(P);
  SampledRobustCertificate out;
  const auto finish = [&](Verdict v, Termination t, std::string status, std::string note) {
    out.outcome = {v, t, v == Verdict::kProved ? std::string(kSampledCommonSteinMethod) : "",
                   note};
    out.status = std::move(status);
    out.note = std::move(note);
    return out;
  };
  if (SampledRobustHasSlopes(box))
    return finish(Verdict::kNotApplicable, Termination::kComplete, "not_applicable",
                  std::string(kSampledRobustSlopesCertificateNote));
  const VectorXd width = whole.hi - whole.lo;
  const Deadline deadline(options.control);

  // The coordinates that balance the centre's A_d (D powers of 2, exact); V's decay is the
  // same in both. Sample points: the centre and the corners (at most 64), enclosed.
  const VectorXd centre = 0.5 * (whole.lo + whole.hi);
  const EnclosedMatrix Ac = CellMatrix(P, Cell{centre, centre});
  VectorXd d;
  const MatrixXd Ab = Balance(Ac.mid, &d);
  const VectorXd dinv = d.cwiseInverse();
  const auto balanced = [&](const EnclosedMatrix& A) {
    return EnclosedMatrix{dinv.asDiagonal() * A.mid * d.asDiagonal(),
                          dinv.asDiagonal() * A.rad * d.asDiagonal()};
  };
  std::vector<VectorXd> points{centre};
  std::vector<EnclosedMatrix> samples{balanced(Ac)};
  {
    std::vector<int> idx;
    for (int j = 0; j < width.size(); ++j)
      if (width[j] > 0.0) idx.push_back(j);
    const int free = static_cast<int>(idx.size());
    for (int mask = 0; free <= kMaxCornerParameters && mask < (1 << free); ++mask) {
      VectorXd q = whole.lo;
      for (int bit = 0; bit < free; ++bit)
        if (mask & (1 << bit)) q[idx[bit]] = whole.hi[idx[bit]];
      points.push_back(q);
      samples.push_back(balanced(CellMatrix(P, Cell{q, q})));
    }
  }
  out.evaluations += static_cast<int>(points.size());

  const EnclosedMatrix Dinv = EnclosedMatrix::Exact(MatrixXd(dinv.asDiagonal()));
  const EnclosedMatrix Dm = EnclosedMatrix::Exact(MatrixXd(d.asDiagonal()));

  // A candidate P (balanced) at a decay m ∈ [0, 1) is first checked at the samples, then by
  // the covering: on every cell's model, taken to the balanced coordinates and scaled by
  // σ = 1/√(1 − m), P − σ²ÃᵀPÃ ⪰ cI is proved, i.e. ÃᵀPÃ ⪯ (P − cI)/σ². A cell that fails
  // is split, unless P already fails at its midpoint (then no split helps: P is not common
  // to the box). Returns the point where P fails (empty when none: covered, or stopped).
  // The cells' balanced models, kept for the next candidate (the split rule does not depend
  // on P, so every covering meets the same cells).
  std::map<CellKey, MultiTaylor> models;
  const auto balanced_model = [&](const Cell& c) -> const MultiTaylor& {
    CellKey key = Key(c);
    if (auto it = models.find(key); it != models.end()) return it->second;
    MultiTaylor F = Transform(Dinv, CellModel(P, c), Dm);
    if (models.size() >= kKeptModels) models.clear();
    return models.emplace(std::move(key), std::move(F)).first->second;
  };
  const int barren = std::max(kBarrenCells, options.max_cells / 4);
  double c_min = std::numeric_limits<double>::infinity(), covered = 0.0;
  bool stopped = false, budget = false;
  const auto try_candidate = [&](const MatrixXd& Pb, double sigma) -> std::optional<VectorXd> {
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (!VerifiedSteinDecreaseLambdaMin(Pb, Scaled(samples[i], sigma))) return points[i];
    std::deque<Cell> todo{whole};
    covered = 0.0;
    c_min = std::numeric_limits<double>::infinity();
    out.cells = 0;
    const int start = out.evaluations;
    while (!todo.empty()) {
      if (deadline.Passed()) {
        stopped = true;
        return std::nullopt;
      }
      // The budget, and a covering that has proved no cell in its first kBarrenCells checks
      // (its cells are then far narrower than the box, and P's margin does not cover them).
      if (out.evaluations >= options.max_cells ||
          (out.cells == 0 && out.evaluations - start >= barren)) {
        budget = true;
        return std::nullopt;
      }
      const Cell c = todo.front();
      todo.pop_front();
      std::optional<double> dec;
      std::optional<MultiTaylor> F;
      ++out.evaluations;
      try {
        F = Scaled(balanced_model(c), sigma);
        dec = CellSteinDecrease(Pb, *F);
      } catch (const std::overflow_error&) {
        dec.reset();  // a cell too wide for the exponential's bound
      }
      if (dec) {
        ++out.cells;
        covered += Share(c, width);
        c_min = std::min(c_min, *dec);
        continue;
      }
      // Split along the largest first-order term of the balanced model. Then P at a point of
      // the cell: the model's centre (A_d there lies in c0 + R), else the midpoint's own
      // enclosure (the costlier one); where P fails there, no split helps.
      const VectorXd m = 0.5 * (c.lo + c.hi);
      const std::optional<std::pair<Cell, Cell>> halves = Split(P, c, width, F ? &*F : nullptr);
      if (!halves) return m;
      if (!F || !VerifiedSteinDecreaseLambdaMin(Pb, Add(F->c0, F->R))) {
        ++out.evaluations;
        if (!VerifiedSteinDecreaseLambdaMin(Pb, Scaled(balanced(CellMatrix(P, Cell{m, m})), sigma)))
          return m;
      }
      todo.push_back(halves->first);
      todo.push_back(halves->second);
    }
    return std::nullopt;
  };
  // The proved margin of a covered candidate: ÃᵀPÃ ⪯ σ⁻²(1 − c/λ_max(P))P, each factor
  // rounded against the claim.
  const auto margin_of = [&](const MatrixXd& Pb, double sigma) {
    const double keep = (1.0 / (sigma * sigma)) * (1.0 + 4.0 * kUnitRoundoff);
    const double ratio = (c_min / VerifiedLambdaMaxUpperBound(Pb)) * (1.0 - 4.0 * kUnitRoundoff);
    return std::clamp(1.0 - keep * (1.0 - std::min(ratio, 1.0)) * (1.0 + 4.0 * kUnitRoundoff),
                      0.0, 1.0);
  };
  const auto certified = [&](const MatrixXd& Pb, double margin) {
    out.P = dinv.asDiagonal() * Pb * dinv.asDiagonal();
    out.margin = margin;
    out.decay_per_sample = std::sqrt(1.0 - out.margin);
    out.uncovered_share = 0.0;
    return finish(Verdict::kProved, Termination::kComplete, "certified", "");
  };
  const auto unfinished = [&]() {
    out.uncovered_share = std::max(0.0, 1.0 - covered);
    if (stopped)
      return finish(Verdict::kUndecided, Termination::kTimeLimit, "time_limit",
                    "the time limit stopped the covering");
    return finish(
        Verdict::kUndecided, Termination::kIterationLimit, "cell_budget",
        out.cells == 0 && out.evaluations < options.max_cells
            ? "the covering proved no cell in its first " + std::to_string(barren) + " checks"
            : "the covering reached its cell budget (" + std::to_string(options.max_cells) +
                  " cells)");
  };

  // The SDP of the largest margin t over the samples at decay m, (1 − m)P − A_iᵀPA_i ⪰ tI
  // with I ⪯ P ⪯ 10⁶ I (lmi/robust_margin.h): its P when t > 0 and P ≻ 0 is proved.
  const Eigen::Index N = Ab.rows();
  const internal::RobustBasis basis(static_cast<int>(N), false, 0);
  internal::BarrierSdpSolver solver;
  std::vector<MatrixXd> mids;
  for (const EnclosedMatrix& e : samples) mids.push_back(e.mid);
  const auto solve = [&](double m) -> std::optional<MatrixXd> {
    internal::SdpProblem prob = internal::SteinMarginProblem(mids, basis, m);
    prob.c = -prob.c;  // maximize t
    VectorXd y0(basis.size() + 1);
    y0.head(basis.size()) = basis.Y(2.0 * MatrixXd::Identity(N, N));
    double lmin = std::numeric_limits<double>::infinity();
    for (const MatrixXd& A : mids)
      lmin = std::min(lmin, Eigen::SelfAdjointEigenSolver<MatrixXd>(
                                2.0 * ((1.0 - m) * MatrixXd::Identity(N, N) - A.transpose() * A),
                                Eigen::EigenvaluesOnly)
                                .eigenvalues()
                                .minCoeff());
    y0[basis.size()] = lmin - 1e-2 * std::abs(lmin) - 1e-6;
    internal::SdpOptions so;
    so.relative_gap = 1e-3;
    so.objective_floor = 1e-9;
    so.max_iterations = 200;  // beyond, DSDP's answer is cheaper
    // The barrier first; where it ends without a positive margin, DSDP (when built in), whose
    // last iterate is a candidate too (the covering decides).
    const auto take = [&](const internal::SdpSummary& r) -> std::optional<MatrixXd> {
      if (r.y.size() != basis.size() + 1 || !(r.y[basis.size()] > 0.0)) return std::nullopt;
      MatrixXd Ps = basis.P(r.y.head(basis.size()));
      Ps = 0.5 * (Ps + Ps.transpose());
      if (!Ps.allFinite() || !VerifiedPositiveDefinite(Ps)) return std::nullopt;
      return Ps;
    };
    if (std::optional<MatrixXd> Ps = take(solver.Solve(prob, y0, so))) return Ps;
    if (!internal::DsdpAvailable()) return std::nullopt;
    internal::SdpOptions ds;
    ds.relative_gap = 1e-6;
    return take(internal::DsdpSdpSolver().Solve(prob, VectorXd(), ds));
  };

  // First candidate: the Stein equation AᵀPA − P = −I at the centre (the nominal
  // certificate's P, SolveSteinCertificate); then the SDP's P at m = 0, each failing point
  // added to the samples (cutting planes), a few rounds.
  MatrixXd Pb;
  try {
    const LyapunovSolution sol = SolveDiscreteLyapunov(Ab, MatrixXd::Identity(N, N));
    Pb = 0.5 * (sol.P + sol.P.transpose());
  } catch (const std::invalid_argument&) {
    Pb.resize(0, 0);
  }
  if (Pb.size() == 0 || !Pb.allFinite() || !VerifiedPositiveDefinite(Pb) ||
      !VerifiedSteinDecreaseLambdaMin(Pb, samples.front()))
    return finish(Verdict::kUndecided, Termination::kComplete, "centre_not_certified",
                  "no Stein certificate at the box's centre (its A_d is not proved Schur)");
  std::optional<VectorXd> fail = try_candidate(Pb, 1.0);
  if (stopped || budget) return unfinished();

  // The SDP's candidates at decay m = f·(1 − ρ²) for each f (ρ the largest over the samples;
  // a lower decay leaves the cells more of the margin t), each tried by the covering.
  // Returns the first proved (P, its margin) above better_than, else the point where the last
  // one failed (in `fail`).
  const auto ladder = [&](std::initializer_list<double> fractions,
                          double better_than) -> std::optional<std::pair<MatrixXd, double>> {
    double rho_max = 0.0;
    for (const MatrixXd& A : mids)
      rho_max = std::max(rho_max, Eigenvalues(A).cwiseAbs().maxCoeff());
    const double lo = std::max(0.0, 1.0 - rho_max * rho_max);
    for (const double f : fractions) {
      if (deadline.Passed()) stopped = true;
      if (stopped || budget) return std::nullopt;
      const double m = f * lo;
      if (f > 0.0 && !(m > better_than)) continue;
      const std::optional<MatrixXd> Pf = solve(m);
      if (!Pf) continue;
      const double sigma = 1.0 / std::sqrt(1.0 - m);
      const std::optional<VectorXd> at = try_candidate(*Pf, sigma);
      if (stopped || budget) return std::nullopt;
      if (!at) {
        const double got = margin_of(*Pf, sigma);
        if (got > better_than) return std::make_pair(*Pf, got);
        continue;
      }
      fail = at;
    }
    return std::nullopt;
  };

  if (!fail && !options.maximize_decay) return certified(Pb, margin_of(Pb, 1.0));
  if (!fail) {
    // The Stein P is proved. A faster decay replaces it where the covering proves one (a failed
    // attempt's cells are not the answer's: the Stein P's cell count and margin stand).
    const double first = margin_of(Pb, 1.0), first_c = c_min;
    const int first_cells = out.cells;
    if (auto faster = ladder({0.75, 0.5, 0.25}, first))
      return certified(faster->first, faster->second);
    out.cells = first_cells;
    stopped = budget = false;
    c_min = first_c;
    return certified(Pb, first);
  }
  // The Stein P fails at a point: the SDP's candidates, each failing point added to the
  // samples (cutting planes), a few rounds.
  for (int round = 0; round < kCuttingPlaneRounds && fail; ++round) {
    points.push_back(*fail);
    samples.push_back(balanced(CellMatrix(P, Cell{*fail, *fail})));
    mids.push_back(samples.back().mid);
    const VectorXd before = *fail;
    if (auto got = ladder({0.5, 0.25, 0.1, 0.0}, 0.0)) return certified(got->first, got->second);
    if (stopped || budget) return unfinished();
    if (fail && *fail == before) break;  // no candidate at all: nothing new to add
  }
  out.fail_s = P.S(*fail);
  out.fail_T = P.T(*fail);
  out.uncovered_share = 1.0;
  return finish(Verdict::kUndecided, Termination::kComplete, "not_common",
                "no P found decreases at every point of the box (the centre's Stein P and the "
                "SDP's over the samples): the last fails at failing_point");
}

}  // namespace

SampledRobustCertificate CertifySampledRobust(const RobustBox& box, const PhysicalGains& gains,
                                              const SampledLoop& loop,
                                              const SampledRobustCertificateOptions& options) {
  if (std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
  const int n = box.n();
  if (n == 1 || !box.decoupled() || SampledRobustHasSlopes(box))
    return CertifyOne(box, gains, loop, options);
  // Independent axes (B_ref and B_model diagonal): A_d(θ) is, in the interleaved coordinates
  // r·n + i, the direct sum of the axes' maps, axis i's depending on its own s_i (or the common
  // s) and T_i only. So V = Σ ξ_iᵀP_iξ_i decreases at the slowest axis's margin for every
  // sequence θ_k of the box exactly when each axis's does: each axis is certified alone
  // (docs/theory.md §10), its budget and deadline its share of the run's.
  (void)WholeCell(Problem{box, gains, loop, n, {}});  // the box's sizes and ranges
  const Deadline deadline(options.control);
  SampledRobustCertificate out;
  out.outcome = {Verdict::kProved, Termination::kComplete, std::string(kSampledCommonSteinMethod),
                 ""};
  out.status = "certified";
  out.margin = 1.0;
  double covered = 1.0;  // the product of the axes' covered shares
  const int m = loop.delay ? 7 : 6;
  MatrixXd Pfull = MatrixXd::Zero(m * n, m * n);
  bool failed = false;
  for (int i = 0; i < n; ++i) {
    SampledRobustCertificateOptions o = options;
    o.control.max_seconds = deadline.Remaining();
    if (deadline.Passed()) {
      out.outcome = {Verdict::kUndecided, Termination::kTimeLimit, "",
                     "the time limit stopped the covering"};
      out.status = "time_limit";
      out.note = out.outcome.message;
      covered = 0.0;
      failed = true;
      break;
    }
    const SampledRobustCertificate a = CertifyOne(box.Axis(i), AxisGains(gains, i), loop, o);
    out.cells += a.cells;
    out.evaluations += a.evaluations;
    covered *= 1.0 - a.uncovered_share;
    if (!a.certified()) {
      if (!failed) {  // the first axis that fails decides the status
        out.outcome = a.outcome;
        out.status = a.status;
        out.note = "axis " + std::to_string(i) + ": " + a.note;
        out.outcome.message = out.note;
        if (a.fail_s.size() == 1) {
          out.fail_s = 0.5 * (box.s_lo + box.s_hi);
          out.fail_T = 0.5 * (box.T_lo + box.T_hi);
          if (box.s_common)
            out.fail_s.setConstant(a.fail_s[0]);
          else
            out.fail_s[i] = a.fail_s[0];
          out.fail_T[i] = a.fail_T[0];
        }
      }
      failed = true;
      if (a.outcome.termination == Termination::kTimeLimit) break;
      continue;
    }
    out.margin = std::min(out.margin, a.margin);
    for (int r = 0; r < m; ++r)
      for (int q = 0; q < m; ++q) Pfull(r * n + i, q * n + i) = a.P(r, q);
  }
  out.uncovered_share = failed ? std::max(0.0, 1.0 - covered) : 0.0;
  if (failed) {
    out.margin = 0.0;
    return out;
  }
  out.P = std::move(Pfull);
  out.decay_per_sample = std::sqrt(1.0 - out.margin);
  out.note = "per axis (decoupled B): V is the sum of the axes' certificates";
  out.outcome.message = out.note;
  return out;
}

IntervalSet SampledRobustCertifiedOmegaIntervals(const RobustBox& box, const ScaledGains& gains,
                                                 const SampledLoop& loop, const IntervalSet& within,
                                                 const LogScanOptions& scan,
                                                 const SampledRobustCertificateOptions& options) {
  if (std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
  if (SampledRobustHasSlopes(box)) {
    IntervalSet none;
    none.range_lo = std::max(scan.lo, within.range_lo);
    none.range_hi = scan.hi;
    return none;
  }
  SampledRobustCertificateOptions o = options;
  o.maximize_decay = false;
  ScaledGains g = gains;
  // A point without a V is undecided, never refuted: the ends are not bracketed.
  return internal::OmegaSetWithin(within, scan, false, [&](double w) {
    g.omega = w;
    return CertifySampledRobust(box, ToPhysical(g), loop, o).certified() ? Verdict::kProved
                                                                         : Verdict::kUndecided;
  });
}

}  // namespace adrcert
