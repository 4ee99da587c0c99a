#include "adrcert/analysis/robust_loop.h"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/modal_axes.h"
#include "common/check.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

bool IsDiagonal(const MatrixXd& M) {
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (i != j && M(i, j) != 0.0) return false;
  return true;
}

void CheckRangePair(const VectorXd& lo, const VectorXd& hi, int n, const std::string& field,
                    double min_lo) {
  internal::CheckVectorSize(lo, n, field + ".lo");
  internal::CheckVectorSize(hi, n, field + ".hi");
  for (int i = 0; i < n; ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    const std::string v = internal::PairText(lo[i], hi[i]);
    if (!std::isfinite(lo[i]) || !std::isfinite(hi[i]) || !(lo[i] <= hi[i]) || lo[i] < min_lo)
      internal::Fail(
          f, v,
          "a finite range [lo, hi] with lo <= hi" +
              (std::isfinite(min_lo) ? " and lo >= " + internal::Num(min_lo) : std::string()));
  }
}
}  // namespace

bool RobustBox::lag_reaches_zero() const { return (T_lo.array() == 0.0).any(); }

bool RobustBox::decoupled() const { return IsDiagonal(B_ref) && IsDiagonal(B_model); }

bool RobustBox::nested_in_omega() const {
  return (T_lo.array() == 0.0).all() && friction_lo.isZero(0.0) && friction_hi.isZero(0.0) &&
         compensation_lo.isZero(0.0) && compensation_hi.isZero(0.0);
}

RobustBox RobustBox::Axis(int i) const {
  RobustBox a;
  a.B_ref = MatrixXd::Constant(1, 1, B_ref(i, i));
  a.B_model = MatrixXd::Constant(1, 1, B_model(i, i));
  // An empty range (no slopes) stays empty.
  auto one = [i](const VectorXd& v) {
    return v.size() == 0 ? VectorXd() : VectorXd::Constant(1, v[i]);
  };
  a.s_lo = one(s_lo);
  a.s_hi = one(s_hi);
  a.s_common = true;
  a.T_lo = one(T_lo);
  a.T_hi = one(T_hi);
  a.friction_lo = one(friction_lo);
  a.friction_hi = one(friction_hi);
  a.compensation_lo = one(compensation_lo);
  a.compensation_hi = one(compensation_hi);
  a.w_c = w_c;
  return a;
}

namespace {
bool Alike(const VectorXd& v) { return v.size() == 0 || (v.array() == v[0]).all(); }

std::optional<RobustBox> ModalBoxIf(const RobustBox& box, bool gains_alike) {
  const int n = box.n();
  if (n < 2 || box.decoupled() || !gains_alike || box.B_model != box.B_ref) return std::nullopt;
  if (!Alike(box.s_lo) || !Alike(box.s_hi)) return std::nullopt;
  if (!box.s_common && box.s_lo != box.s_hi) return std::nullopt;  // independent s_i
  for (const VectorXd* v :
       {&box.friction_lo, &box.friction_hi, &box.compensation_lo, &box.compensation_hi})
    if (!v->isZero(0.0)) return std::nullopt;
  RobustBox m = box;
  m.B_ref = m.B_model = MatrixXd::Identity(n, n);
  m.s_common = true;
  return m;
}
}  // namespace

std::optional<RobustBox> ModalBox(const RobustBox& box, const PhysicalGains& g) {
  return ModalBoxIf(box, g.n() == box.n() && Alike(g.Kp) && Alike(g.Kd) && Alike(g.K1) &&
                             Alike(g.K2) && Alike(g.K3));
}

std::optional<RobustBox> ModalBox(const RobustBox& box, const ScaledGains& g) {
  return ModalBoxIf(box, g.n() == box.n() && internal::AllAxesAlike(g));
}

MatrixXd FromModalCoordinates(const RobustBox& box, const MatrixXd& P_modal) {
  const int n = box.n();
  internal::CheckSizeOf(P_modal, 6 * n, "P_modal", "6n");
  return internal::FromModal(box.B_model, P_modal, 5);
}

void ValidateRobustBox(const RobustBox& box) {
  internal::CheckSquare(box.B_ref, "robust.B_ref");
  const int n = box.n();
  internal::CheckSizeOf(box.B_model, n, "robust.B_model", "robust.B_ref");
  CheckRangePair(box.s_lo, box.s_hi, n, "robust.B_scale", 0.0);
  for (int i = 0; i < n; ++i)
    if (!(box.s_lo[i] > 0.0))
      internal::Fail("robust.B_scale[" + std::to_string(i) + "]", internal::Num(box.s_lo[i]),
                     "a positive lower end");
  CheckRangePair(box.T_lo, box.T_hi, n, "robust.T", 0.0);
  for (int i = 0; i < n; ++i)
    if (!(box.T_hi[i] > 0.0))
      internal::Fail("robust.T[" + std::to_string(i) + "]", internal::Num(box.T_hi[i]),
                     "a positive upper end");
  CheckRangePair(box.friction_lo, box.friction_hi, n, "robust.friction_slope",
                 -std::numeric_limits<double>::infinity());
  CheckRangePair(box.compensation_lo, box.compensation_hi, n, "robust.compensation_slope",
                 -std::numeric_limits<double>::infinity());
  if (box.s_common &&
      ((box.s_lo.array() != box.s_lo[0]).any() || (box.s_hi.array() != box.s_hi[0]).any()))
    internal::Fail("robust.B_scale", "different ranges per axis", "one range when s_common");
}

MatrixXd RobustLoopMatrix(const RobustBox& box, const PhysicalGains& g, const RobustPoint& th) {
  const int n = box.n();
  internal::CheckGainsMatchPlant(g.n(), n);
  for (const VectorXd* v : {&th.s, &th.tau, &th.friction, &th.secant, &th.slope})
    internal::CheckVectorSize(*v, n, "robust point");
  const double c = box.w_c == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd B0inv = box.B_model.inverse();
  const MatrixXd Kp = g.Kp.asDiagonal(), Kd = g.Kd.asDiagonal();
  const MatrixXd K1 = g.K1.asDiagonal(), K2 = g.K2.asDiagonal(), K3 = g.K3.asDiagonal();
  MatrixXd A = MatrixXd::Zero(6 * n, 6 * n);
  // Column blocks: 0 x1, 1 x2, 2 ẑ1, 3 ẑ2, 4 ẑ3, 5 ũ.
  auto blk = [&](int r, int col) { return A.block(r * n, col * n, n, n); };
  blk(0, 1) = I;
  // v = Fv ẑ with Fv = B0⁻¹[−Kp, −Kd + Δ_h, −cI].
  MatrixXd Fv(n, 3 * n);
  Fv << -B0inv * Kp, B0inv * (-Kd + MatrixXd(th.secant.asDiagonal())), -c * B0inv;
  const MatrixXd B = th.s.asDiagonal() * box.B_ref;
  A.block(n, 2 * n, n, 3 * n) = B * Fv;
  blk(1, 5) = -B;
  blk(1, 1) = -MatrixXd(th.friction.asDiagonal());
  // Observer (h_u cancels in ẑ2': B0 v + h_u = −Kp ẑ1 − Kd ẑ2 − c ẑ3).
  blk(2, 0) = K1;
  blk(2, 2) = -K1;
  blk(2, 3) = I;
  blk(3, 0) = K2;
  blk(3, 2) = -K2 - Kp;
  blk(3, 3) = -Kd;
  blk(3, 4) = (1.0 - c) * I;
  blk(4, 0) = K3;
  blk(4, 2) = -K3;
  // ũ' = v' − T⁻¹ũ, v' = B0⁻¹[−Kp, −Kd + Δ_h', −cI] ẑ'.
  MatrixXd Fd(n, 3 * n);
  Fd << -B0inv * Kp, B0inv * (-Kd + MatrixXd(th.slope.asDiagonal())), -c * B0inv;
  A.block(5 * n, 0, n, 6 * n) = Fd * A.block(2 * n, 0, 3 * n, 6 * n);
  blk(5, 5) = -MatrixXd(th.tau.asDiagonal());
  return A;
}

EnclosedMatrix EnclosedRobustLoopMatrix(const RobustBox& box, const PhysicalGains& g,
                                        const RobustPoint& th) {
  const int n = box.n();
  internal::CheckGainsMatchPlant(g.n(), n);
  for (const VectorXd* v : {&th.s, &th.tau, &th.friction, &th.secant, &th.slope})
    internal::CheckVectorSize(*v, n, "robust point");
  const EnclosedMatrix B0inv = EnclosedInverse(box.B_model);
  if (B0inv.mid.size() == 0) return {};
  const double c = box.w_c == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  const auto exact = [](const MatrixXd& m) { return EnclosedMatrix::Exact(m); };
  const auto negated = [](EnclosedMatrix m) {
    m.mid = -m.mid;  // exact
    return m;
  };
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd Kp = g.Kp.asDiagonal(), Kd = g.Kd.asDiagonal();
  const MatrixXd K1 = g.K1.asDiagonal(), K2 = g.K2.asDiagonal(), K3 = g.K3.asDiagonal();
  // F = B0⁻¹[−Kp, −Kd + Δ, −cI] for Δ = diag(δ) (δ: the secant or the slope).
  const auto law = [&](const VectorXd& delta) {
    EnclosedMatrix F = exact(MatrixXd::Zero(n, 3 * n));
    SetBlock(F, 0, 0, Multiply(B0inv, exact(-Kp)));
    SetBlock(F, 0, n, Multiply(B0inv, Add(exact(-Kd), exact(MatrixXd(delta.asDiagonal())))));
    SetBlock(F, 0, 2 * n, EnclosedMatrix{-c * B0inv.mid, c * B0inv.rad});
    return F;
  };
  EnclosedMatrix A = exact(MatrixXd::Zero(6 * n, 6 * n));
  const auto put = [&](int r, int col, const EnclosedMatrix& b) { SetBlock(A, r * n, col * n, b); };
  put(0, 1, exact(I));
  const EnclosedMatrix B = Multiply(exact(MatrixXd(th.s.asDiagonal())), exact(box.B_ref));
  SetBlock(A, n, 2 * n, Multiply(B, law(th.secant)));
  put(1, 5, negated(B));
  put(1, 1, exact(-MatrixXd(th.friction.asDiagonal())));
  put(2, 0, exact(K1));
  put(2, 2, exact(-K1));
  put(2, 3, exact(I));
  put(3, 0, exact(K2));
  put(3, 2, negated(Add(exact(K2), exact(Kp))));
  put(3, 3, exact(-Kd));
  put(3, 4, exact((1.0 - c) * I));
  put(4, 0, exact(K3));
  put(4, 2, exact(-K3));
  const EnclosedMatrix rows{A.mid.block(2 * n, 0, 3 * n, 6 * n), A.rad.block(2 * n, 0, 3 * n, 6 * n)};
  SetBlock(A, 5 * n, 0, Multiply(law(th.slope), rows));
  // ũ's own −τ on the diagonal, added to the product's block there (zero in ũ's column).
  EnclosedMatrix last{A.mid.block(5 * n, 5 * n, n, n), A.rad.block(5 * n, 5 * n, n, n)};
  put(5, 5, Add(last, exact(-MatrixXd(th.tau.asDiagonal()))));
  return A;
}

MatrixXd RobustReducedLoopMatrix(const RobustBox& box, const PhysicalGains& g,
                                 const RobustPoint& th) {
  const int n = box.n();
  return RobustLoopMatrix(box, g, th).topLeftCorner(5 * n, 5 * n);
}

std::string Describe(const RobustPoint& th, const RobustBox& box) {
  std::ostringstream o;
  o.precision(6);
  auto list = [&](const VectorXd& v, auto f) {
    o << "[";
    for (Eigen::Index i = 0; i < v.size(); ++i) o << (i ? ", " : "") << f(v[i]);
    o << "]";
  };
  o << "s = ";
  list(th.s, [](double x) { return x; });
  o << ", T = ";
  list(th.tau, [](double t) { return 1.0 / t; });
  if ((box.friction_lo.array() != 0.0).any() || (box.friction_hi.array() != 0.0).any()) {
    o << ", friction slope = ";
    list(th.friction, [](double x) { return x; });
  }
  if ((box.compensation_lo.array() != 0.0).any() || (box.compensation_hi.array() != 0.0).any()) {
    o << ", compensation secant = ";
    list(th.secant, [](double x) { return x; });
    o << ", slope = ";
    list(th.slope, [](double x) { return x; });
  }
  return o.str();
}

}  // namespace adrcert
