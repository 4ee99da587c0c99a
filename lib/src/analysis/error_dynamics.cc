#include "adrcert/analysis/error_dynamics.h"

#include <Eigen/LU>

#include "adrcert/model/scaling.h"
#include "common/check.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd Diag(const VectorXd& v) { return v.asDiagonal(); }

}  // namespace

// (eq:general:Hc_def)
MatrixXd Hc(const VectorXd& kp, const VectorXd& kd) {
  const Eigen::Index n = kp.size();
  MatrixXd H = MatrixXd::Zero(2 * n, 2 * n);
  H.block(0, n, n, n).setIdentity();
  H.block(n, 0, n, n) = -Diag(kp);
  H.block(n, n, n, n) = -Diag(kd);
  return H;
}

// (eq:general:Ho_def)
MatrixXd Ho(const VectorXd& k1, const VectorXd& k2, const VectorXd& k3) {
  const Eigen::Index n = k1.size();
  MatrixXd H = MatrixXd::Zero(3 * n, 3 * n);
  H.block(0, 0, n, n) = -Diag(k1);
  H.block(n, 0, n, n) = -Diag(k2);
  H.block(2 * n, 0, n, n) = -Diag(k3);
  H.block(0, n, n, n).setIdentity();
  H.block(n, 2 * n, n, n).setIdentity();
  return H;
}

MatrixXd Kc(const VectorXd& kp, const VectorXd& kd) {
  const Eigen::Index n = kp.size();
  MatrixXd K(n, 2 * n);
  K << Diag(kp), Diag(kd);
  return K;
}

MatrixXd W1(const VectorXd& kp, const VectorXd& kd) {
  const Eigen::Index n = kp.size();
  MatrixXd W = MatrixXd::Zero(2 * n, 3 * n);
  W.block(n, 0, n, n) = -Diag(kp);
  W.block(n, n, n, n) = -Diag(kd);
  W.block(n, 2 * n, n, n) = -MatrixXd::Identity(n, n);
  return W;
}

MatrixXd W2(const VectorXd& kp, const VectorXd& kd) {
  const Eigen::Index n = kp.size();
  MatrixXd W(n, 3 * n);
  W << Diag(kp), Diag(kd), MatrixXd::Identity(n, n);
  return W;
}

MatrixXd C0(int n) {
  MatrixXd C = MatrixXd::Zero(3 * n, n);
  C.block(n, 0, n, n) = -MatrixXd::Identity(n, n);
  return C;
}
MatrixXd C1(int n) {
  MatrixXd C = MatrixXd::Zero(3 * n, n);
  C.block(2 * n, 0, n, n).setIdentity();
  return C;
}
MatrixXd C2(int n) {
  MatrixXd C = MatrixXd::Zero(2 * n, n);
  C.block(n, 0, n, n).setIdentity();
  return C;
}

// docs/theory.md §2: (eq:general:regulator error dynamics), (eq:general:observator error
// dynamics) and the ũ' row from the Appendix "Computation of v'".
MatrixXd ErrorDynamicsMatrix(const Plant& plant, const PhysicalGains& g) {
  internal::CheckGainsMatchPlant(g.n(), plant.n());
  const int n = plant.n();
  const MatrixXd& B = plant.B;
  const MatrixXd Binv = B.inverse();
  const MatrixXd hc = Hc(g.Kp, g.Kd), ho = Ho(g.K1, g.K2, g.K3);
  const MatrixXd w1 = W1(g.Kp, g.Kd), kc = Kc(g.Kp, g.Kd), w2 = W2(g.Kp, g.Kd);
  MatrixXd A = MatrixXd::Zero(6 * n, 6 * n);
  A.block(0, 0, 2 * n, 2 * n) = hc;
  A.block(0, 2 * n, 2 * n, 3 * n) = w1;
  A.block(0, 5 * n, 2 * n, n) = C2(n) * B;
  A.block(2 * n, 2 * n, 3 * n, 3 * n) = ho;
  A.block(2 * n, 5 * n, 3 * n, n) = C0(n) * B;
  A.block(5 * n, 0, n, 2 * n) = Binv * kc * hc;
  A.block(5 * n, 2 * n, n, 3 * n) = Binv * (kc * w1 + w2 * ho);
  A.block(5 * n, 5 * n, n, n) = -Diag(plant.T.cwiseInverse());
  return A;
}

// docs/theory.md §4: (eq:general:regulator auxiliary error dynamics),
// (eq:general:observator auxiliary error dynamics), (eq:general:stability:control law
// derivative).
MatrixXd ScaledErrorDynamicsMatrix(const Plant& plant, const ScaledGains& g) {
  internal::CheckGainsMatchPlant(g.n(), plant.n());
  const int n = plant.n();
  const double w = g.omega, k = g.kappa;
  const MatrixXd& B = plant.B;
  const MatrixXd Binv = B.inverse();
  const MatrixXd hc = Hc(g.kp, g.kd), ho = Ho(g.k1, g.k2, g.k3);
  const MatrixXd w1 = W1(g.kp, g.kd), kc = Kc(g.kp, g.kd), w2 = W2(g.kp, g.kd);
  const MatrixXd d3 = Delta(3, k, n);
  MatrixXd A = MatrixXd::Zero(6 * n, 6 * n);
  A.block(0, 0, 2 * n, 2 * n) = (k * w) * hc;
  A.block(0, 2 * n, 2 * n, 3 * n) = (w / k) * w1 * d3;
  A.block(0, 5 * n, 2 * n, n) = (1.0 / (k * w)) * C2(n) * B;
  A.block(2 * n, 2 * n, 3 * n, 3 * n) = w * ho;
  A.block(2 * n, 5 * n, 3 * n, n) = (1.0 / w) * C0(n) * B;
  const double w3 = w * w * w;
  A.block(5 * n, 0, n, 2 * n) = (w3 * k * k * k) * Binv * kc * hc;
  A.block(5 * n, 2 * n, n, 3 * n) = w3 * Binv * (k * kc * w1 * d3 + w2 * d3 * ho);
  A.block(5 * n, 5 * n, n, n) = -Diag(plant.T.cwiseInverse());
  return A;
}

}  // namespace adrcert
