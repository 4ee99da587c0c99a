#include "sampled_cover.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/unit_circle_guardian.h"
#include "adrcert/numerics/verified.h"

namespace adrcert::internal {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
constexpr double kTiny = 16.0 * std::numeric_limits<double>::min();

// D⁻¹ M D for a box (D powers of 2): the midpoint exactly, the radius kept an upper bound
// where the scaling underflows.
EnclosedMatrix Scaled(const EnclosedMatrix& m, const VectorXd& d) {
  const VectorXd di = d.cwiseInverse();
  return {di.asDiagonal() * m.mid * d.asDiagonal(),
          ((di.asDiagonal() * m.rad * d.asDiagonal()) * kRadiusInflation).array() + kTiny};
}

}  // namespace

MatrixXd RealEigenBasis(const MatrixXd& A, std::vector<int>& blocks) {
  blocks.clear();
  Eigen::EigenSolver<MatrixXd> es(A);
  if (es.info() != Eigen::Success) return {};
  const Index n = A.rows();
  MatrixXd V(n, n);
  for (Index k = 0; k < n; ++k) {
    const std::complex<double> lam = es.eigenvalues()(k);
    if (lam.imag() > 0.0 && k + 1 < n) {
      V.col(k) = es.eigenvectors().col(k).real();
      V.col(k + 1) = es.eigenvectors().col(k).imag();
      blocks.push_back(2);
      ++k;
    } else {
      V.col(k) = es.eigenvectors().col(k).real();
      blocks.push_back(1);
    }
  }
  for (Index k = 0; k < n; ++k) {
    const double norm = V.col(k).norm();
    if (!(norm > 0.0)) return {};
    V.col(k) /= norm;
  }
  return V.allFinite() ? V : MatrixXd();
}

namespace {

// The similarity of ModalRange for the balanced midpoint Ab: V (the real eigenvector basis,
// or the orthogonal Schur basis when that one cannot be inverted) and its enclosed inverse;
// false when neither can be inverted. `b` receives the blocks.
bool ModalBasis(const MatrixXd& Ab, std::vector<int>& b, MatrixXd& V, EnclosedMatrix& Vi) {
  V = RealEigenBasis(Ab, b);
  Vi = V.size() ? EnclosedInverse(V) : EnclosedMatrix{};
  if (Vi.mid.size() != 0) return true;
  b = {static_cast<int>(Ab.rows())};
  V = Eigen::RealSchur<MatrixXd>(Ab).matrixU();
  Vi = EnclosedInverse(V);
  return Vi.mid.size() != 0;
}

}  // namespace

EnclosedMatrix ModalRange(const TaylorBox& F, std::vector<int>* blocks) {
  VectorXd d;
  const MatrixXd Ab = Balance(F.c0.mid, &d);
  const EnclosedMatrix c[3] = {Scaled(F.c0, d), Scaled(F.c1, d), Scaled(F.c2, d)};
  std::vector<int> b;
  MatrixXd V;
  EnclosedMatrix Vi;
  const bool similar = ModalBasis(Ab, b, V, Vi);
  if (blocks) *blocks = b;
  if (!similar) return TaylorBox{c[0], c[1], c[2]}.Range();
  const EnclosedMatrix Ve = EnclosedMatrix::Exact(V);
  TaylorBox modal;
  modal.c0 = Multiply(Multiply(Vi, c[0]), Ve);
  modal.c1 = Multiply(Multiply(Vi, c[1]), Ve);
  modal.c2 = Multiply(Multiply(Vi, c[2]), Ve);
  return modal.Range();
}

EnclosedMatrix ModalRange(const MultiTaylor& F, std::vector<int>* blocks) {
  VectorXd d;
  const MatrixXd Ab = Balance(F.c0.mid, &d);
  MultiTaylor scaled{Scaled(F.c0, d), {}, Scaled(F.R, d)};
  for (const EnclosedMatrix& c : F.c1) scaled.c1.push_back(Scaled(c, d));
  scaled.R.mid.setZero();
  std::vector<int> b;
  MatrixXd V;
  EnclosedMatrix Vi;
  const bool similar = ModalBasis(Ab, b, V, Vi);
  if (blocks) *blocks = b;
  if (!similar) return scaled.Range();
  return Transform(Vi, scaled, EnclosedMatrix::Exact(V)).Range();
}

bool CellExcludesUnitCircle(const SampledCellModel& model, double lo, double hi,
                            ExpPrecision precision) {
  // [center ± half] ⊇ [lo, hi]: hi − center and center − lo are exact within a factor 3
  // (Sterbenz), and the inflation covers their rounding beyond.
  const double center = 0.5 * (lo + hi);
  const double half = std::max(hi - center, center - lo) * (1.0 + 4.0 * kUnitRoundoff) + kTiny;
  try {
    std::vector<int> blocks;
    const EnclosedMatrix box = ModalRange(model(SampledCell{center, half, precision}), &blocks);
    return ExcludesUnitCircle(box, blocks);
  } catch (const std::overflow_error&) {
    return false;  // a cell too wide for the exponential's bound
  }
}

namespace {
// The lowest x ≥ a such that [x, b] is covered by cells proved free of unit-circle
// eigenvalues, going down from b. A cell's admissible width is about the distance of the
// slow eigenvalues from the circle over their speed: the first cell's log-width is that
// estimate at b (an underestimate where b lies within the scan's tolerance of the edge);
// it grows by 4 on a success until the first failure, then by 1.3, and shrinks by 0.6 on a
// failure (ratio ≤ 4).
double CoverDown(const SampledCellModel& model, double a, double b, double first_log_ratio,
                 int max_cells, int& cells) {
  const double kMaxLogRatio = std::log(4.0), kMinLogRatio = 1e-13, kQuadBelow = 1e-4;
  double x = b, log_ratio = std::clamp(first_log_ratio, 1e-12, kMaxLogRatio), growth = 4.0;
  for (int tried = 0; x > a && tried < max_cells; ++tried) {
    ++cells;
    const double y = std::max(a, x * std::exp(-log_ratio));
    if (!(y < x)) break;
    // Double-precision exponentials first; 113-bit ones where the cell is narrow enough
    // that its value's own radius matters.
    if (CellExcludesUnitCircle(model, y, x, ExpPrecision::kDouble) ||
        (log_ratio < kQuadBelow && CellExcludesUnitCircle(model, y, x, ExpPrecision::kQuad))) {
      x = y;
      log_ratio = std::min(growth * log_ratio, kMaxLogRatio);
    } else {
      growth = 1.3;
      log_ratio *= 0.6;
      if (log_ratio < kMinLogRatio) break;
    }
  }
  return x;
}

// The spectral radius of the model's midpoint at x (double precision, an estimate).
double RadiusAt(const SampledCellModel& model, double x) {
  return Eigenvalues(model(SampledCell{x, 0.0, ExpPrecision::kDouble}).c0.mid)
      .cwiseAbs()
      .maxCoeff();
}

// The first cell's log-width below b: half the distance 1 − ρ(b) over |dρ/d log x| (a
// difference over 1e-3), or the widest cell where ρ does not move.
double FirstLogRatio(const SampledCellModel& model, double a, double b) {
  const double step = std::min(1e-3, 0.5 * std::log(b / a));
  const double rb = RadiusAt(model, b), ra = RadiusAt(model, b * std::exp(-step));
  const double slope = std::abs(rb - ra) / step;
  if (!(slope > 0.0) || !std::isfinite(slope)) return std::log(2.0);
  return 0.5 * (1.0 - rb) / slope;
}
}  // namespace

namespace {
// Whether the loop at x is proved Schur on the enclosed model of that point.
bool ProvedSchurAt(const SampledCellModel& model, double x) {
  try {
    return VerifySchur(model(SampledCell{x, 0.0}).c0).decision == HurwitzVerdict::Decision::kStable;
  } catch (const std::overflow_error&) {
    return false;
  }
}
}  // namespace

int CoverSampledSet(IntervalSet& set, const SampledCellModel& model,
                    const SampledCoverOptions& options) {
  int cells = 0;
  for (Interval& iv : set.intervals) {
    if (!iv.verified || !(iv.lo > 0.0)) continue;
    const double top = iv.hi.value_or(set.range_hi);
    if (!(top > iv.lo)) continue;
    double first;
    try {
      first = FirstLogRatio(model, iv.lo, top);
    } catch (const std::overflow_error&) {
      continue;
    }
    const double reached = CoverDown(model, iv.lo, top, first, options.max_cells, cells);
    if (!(reached < top)) continue;
    // The anchor: one point of the covered [reached, top] proved Schur on the enclosed loop
    // at that point (the top lies within the scan's tolerance of the edge, where the
    // model's own rounding may hide its margin; the middle of the covered part is the next
    // try, then a point near its bottom).
    bool anchored = false;
    for (const double x : {top, std::sqrt(reached * top), reached * (1.0 + 1e-3)})
      if (x >= reached && x <= top && (anchored = ProvedSchurAt(model, x))) break;
    if (!anchored) continue;
    iv.interior = kInteriorByGuardian;
    iv.interior_from = reached;
  }
  return cells;
}

}  // namespace adrcert::internal
