#include "adrcert/model/trajectory.h"

#include <gtest/gtest.h>

#include "adrcert/model/loop_model.h"

namespace adrcert {
namespace {

Trajectory Mixed() {
  AxisTrajectory sine;  // sin(10 t) by default
  sine.amplitude = 0.7;
  sine.omega = 3.0;
  AxisTrajectory move;
  move.type = AxisTrajectory::Type::kRestToRest;
  move.from = -0.2;
  move.to = 1.3;
  move.start = 0.5;
  move.duration = 2.0;
  AxisTrajectory c;
  c.type = AxisTrajectory::Type::kConstant;
  c.amplitude = 0.4;
  return Trajectory({sine, move, c});
}

TEST(Trajectory, DerivativesMatchCentralDifferences) {
  const Trajectory tr = Mixed();
  for (double t : {0.1, 0.9, 1.5, 2.3, 3.0}) {
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-5;
      const Eigen::VectorXd fd = (tr.Derivative(t + h, k) - tr.Derivative(t - h, k)) / (2 * h);
      const Eigen::VectorXd an = tr.Derivative(t, k + 1);
      EXPECT_LE((fd - an).norm(), 1e-6 * (1 + an.norm())) << "t " << t << " k " << k;
    }
  }
}

TEST(Trajectory, PositionMatchesEvaluate) {
  const Trajectory tr = Mixed();
  double xd[3];
  for (double t : {0.0, 0.7, 1.9, 5.0}) {
    tr.Position(t, xd);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(xd[i], tr.Derivative(t, 0)[i]);
  }
}

TEST(Trajectory, RestToRestBoundaryConditions) {
  // C³: position from/to and zero velocity, acceleration and jerk at both ends.
  const Trajectory tr = Mixed();
  for (double t : {0.5, 2.5}) {
    EXPECT_NEAR(tr.Derivative(t, 0)[1], t < 1 ? -0.2 : 1.3, 1e-14);
    for (int k = 1; k <= 3; ++k) EXPECT_NEAR(tr.Derivative(t, k)[1], 0.0, 1e-9) << t << " " << k;
  }
  EXPECT_NEAR(tr.Derivative(1.5, 0)[1], 0.55, 1e-14);  // midpoint by symmetry
  EXPECT_DOUBLE_EQ(tr.Derivative(10.0, 0)[1], 1.3);
}

TEST(Trajectory, BoundsAreSupremaOfSampledNorms) {
  const Trajectory tr = Mixed();
  const auto b = tr.Bounds();
  double sup[4] = {0, 0, 0, 0};
  double axis_sup[4][3] = {};
  for (int s = 0; s <= 40000; ++s) {
    const double t = s * 4.0 / 40000;
    for (int k = 0; k < 4; ++k) {
      const Eigen::VectorXd d = tr.Derivative(t, k);
      sup[k] = std::max(sup[k], d.norm());
      for (int i = 0; i < 3; ++i) axis_sup[k][i] = std::max(axis_sup[k][i], std::abs(d[i]));
    }
  }
  for (int k = 0; k < 4; ++k) {
    EXPECT_GE(b[k], sup[k] * (1 - 1e-9)) << k;  // a bound
    // Exactly the 2-norm of the per-axis suprema (closed forms: a ω^k for the sine;
    // 1.875, 5.7735, 52.5 / D^k for the 7th-order move).
    double ref = 0.0;
    for (int i = 0; i < 3; ++i) ref += axis_sup[k][i] * axis_sup[k][i];
    EXPECT_NEAR(b[k], std::sqrt(ref), 1e-4 * b[k] + 1e-12) << k;
  }
  // s'(1/2) = 35/16 is the peak velocity of the normalized move (closed form).
  EXPECT_NEAR(axis_sup[1][1], 1.5 * 35.0 / 16.0 / 2.0, 1e-6);
}

TEST(Trajectory, Validation) {
  AxisTrajectory bad;
  bad.type = AxisTrajectory::Type::kRestToRest;
  bad.duration = 0.0;
  EXPECT_THROW(ValidateTrajectory(Trajectory({bad}), 1), std::invalid_argument);
  EXPECT_THROW(ValidateTrajectory(Trajectory({AxisTrajectory{}}), 2), std::invalid_argument);
  AxisTrajectory neg;
  neg.omega = -1.0;
  EXPECT_THROW(ValidateTrajectory(Trajectory({neg}), 1), std::invalid_argument);
}

TEST(LoopModel, JacobiansMatchFiniteDifferences) {
  const Eigen::Vector2d fc(0.5, 0.15);
  const StateFunction f = FrictionFunction(fc, 1e3);
  const double a[2] = {0.1, -0.3}, b[2] = {2e-4, -7e-4};
  Eigen::MatrixXd da, db;
  f.jacobian(a, b, da, db);
  EXPECT_EQ(da.norm(), 0.0);
  for (int j = 0; j < 2; ++j) {
    double bp[2] = {b[0], b[1]}, bm[2] = {b[0], b[1]}, fp[2], fm[2];
    bp[j] += 1e-8;
    bm[j] -= 1e-8;
    f.value(a, bp, fp);
    f.value(a, bm, fm);
    for (int i = 0; i < 2; ++i)
      EXPECT_NEAR((fp[i] - fm[i]) / 2e-8, db(i, j), 1e-4 * (1 + std::abs(db(i, j))));
  }
  // Sum of sines: ∂q/∂t against a central difference, and the constant case.
  SineComponent s1{Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(2.0, 5.0), Eigen::Vector2d(0.0, 1.0)};
  SineComponent s2{Eigen::Vector2d(0.3, 0.0), Eigen::Vector2d(0.0, 0.0),
                   Eigen::Vector2d(M_PI / 2, 0.0)};
  const DisturbanceFunction q = SumOfSines({s1, s2});
  double qp[2], qm[2], q0[2];
  q.value(nullptr, nullptr, nullptr, 0.7 + 1e-6, qp);
  q.value(nullptr, nullptr, nullptr, 0.7 - 1e-6, qm);
  q.value(nullptr, nullptr, nullptr, 0.0, q0);
  EXPECT_NEAR(q0[0], 0.3, 1e-15);  // the constant component
  Eigen::MatrixXd d1, d2, du;
  Eigen::VectorXd dt;
  q.jacobian(nullptr, nullptr, nullptr, 0.7, d1, d2, du, dt);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR((qp[i] - qm[i]) / 2e-6, dt[i], 1e-7);
}

}  // namespace
}  // namespace adrcert
