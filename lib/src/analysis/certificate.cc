#include "adrcert/analysis/certificate.h"

#include <Eigen/Cholesky>
#include <array>

#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/common/fields.h"
#include "common/check.h"

namespace adrcert {

using Eigen::MatrixXd;

MatrixXd CompositeP(const Eigen::Ref<const MatrixXd>& Pc, const Eigen::Ref<const MatrixXd>& Po,
                    double gamma) {
  const Eigen::Index n = Pc.rows() / 2;
  MatrixXd P = MatrixXd::Zero(6 * n, 6 * n);
  P.block(0, 0, 2 * n, 2 * n) = Pc;
  P.block(2 * n, 2 * n, 3 * n, 3 * n) = Po;
  P.block(5 * n, 5 * n, n, n) = gamma * MatrixXd::Identity(n, n);
  return P;
}

// (eq:general:stability:Y1) through the identity of docs/theory.md §6.
MatrixXd LyapunovDecreaseMatrix(const Eigen::Ref<const MatrixXd>& P,
                                const Eigen::Ref<const MatrixXd>& As, double omega) {
  return -(P * As + As.transpose() * P) / omega;
}

std::string_view ToString(CertificateVerification::Status s) {
  // In declaration order: kCertified, kNotPositiveDefinite, kConstructionsDisagree,
  // kBlocksNotPositiveDefinite.
  return NameByIndex(s, {"certified", "not_positive_definite", "constructions_disagree",
                         "blocks_not_positive_definite"});
}

CertificateVerification VerifyCertificate(const Plant& plant, const ScaledGains& gains,
                                          const MatrixXd& Pc, const MatrixXd& Po,
                                          bool scaled_lambda_min) {
  CertificateVerification v;
  v.QY1 = QY1Matrix(plant, gains, Pc, Po);
  const MatrixXd independent = QY1FromScaledDynamics(plant, gains, Pc, Po);
  v.identity_mismatch = (v.QY1 - independent).norm() / v.QY1.norm();
  v.check = CheckPositiveDefinite(v.QY1, kDefaultPositiveDefiniteMargin, scaled_lambda_min);
  v.independent_positive_definite = CheckPositiveDefinite(independent).positive_definite;
  using S = CertificateVerification::Status;
  if (v.check.positive_definite != v.independent_positive_definite)
    v.status = S::kConstructionsDisagree;
  else if (!v.check.positive_definite)
    v.status = S::kNotPositiveDefinite;
  else if (Eigen::LLT<MatrixXd>(Pc).info() != Eigen::Success ||
           Eigen::LLT<MatrixXd>(Po).info() != Eigen::Success)
    v.status = S::kBlocksNotPositiveDefinite;
  else
    v.status = S::kCertified;
  return v;
}

}  // namespace adrcert
