#include "adrcert/analysis/interconnection.h"

#include <Eigen/LU>
#include <optional>

#include "adrcert/numerics/verified.h"

#include "common/check.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;

// v = F ẑ with F = B0⁻¹[−Kp, −Kd, −c I] (eq:general:control law with xd = 0, h_u = 0).
MatrixXd ControlGain(const Plant& plant, const PhysicalGains& g, DisturbanceCompensation wc) {
  const int n = plant.n();
  const double c = wc == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  MatrixXd K(n, 3 * n);
  K << -MatrixXd(g.Kp.asDiagonal()), -MatrixXd(g.Kd.asDiagonal()), -c * MatrixXd::Identity(n, n);
  return plant.B_model.inverse() * K;
}

// Observer rows (eq:general:observer) for ẑ' given x1 in column block x1_col and ẑ in
// columns z_col; the B0 v term is added by the caller.
void FillObserver(const PhysicalGains& g, int n, int row, int x1_col, int z_col, MatrixXd& M) {
  const MatrixXd K1 = g.K1.asDiagonal(), K2 = g.K2.asDiagonal(), K3 = g.K3.asDiagonal();
  M.block(row, x1_col, n, n) = K1;
  M.block(row + n, x1_col, n, n) = K2;
  M.block(row + 2 * n, x1_col, n, n) = K3;
  M.block(row, z_col, n, n) = -K1;
  M.block(row + n, z_col, n, n) = -K2;
  M.block(row + 2 * n, z_col, n, n) = -K3;
  M.block(row, z_col + n, n, n) += MatrixXd::Identity(n, n);
  M.block(row + n, z_col + 2 * n, n, n) += MatrixXd::Identity(n, n);
}
}  // namespace

// docs/theory.md §3, s = [x1; x2; u; ẑ1; ẑ2; ẑ3].
MatrixXd InterconnectionMatrix(const Plant& plant, const PhysicalGains& g,
                               DisturbanceCompensation wc) {
  internal::CheckGainsMatchPlant(g.n(), plant.n());
  const int n = plant.n();
  const MatrixXd F = ControlGain(plant, g, wc);
  const MatrixXd Tinv = plant.T.cwiseInverse().asDiagonal();
  MatrixXd M = MatrixXd::Zero(6 * n, 6 * n);
  M.block(0, n, n, n).setIdentity();    // x1' = x2
  M.block(n, 2 * n, n, n) = plant.B;    // x2' = B u
  M.block(2 * n, 2 * n, n, n) = -Tinv;  // u' = T⁻¹(v − u)
  M.block(2 * n, 3 * n, n, 3 * n) = Tinv * F;
  FillObserver(g, n, 3 * n, 0, 3 * n, M);                // ẑ' (eq:general:observer)
  M.block(4 * n, 3 * n, n, 3 * n) += plant.B_model * F;  // + B0 v in ẑ2'
  return M;
}

// The same loop with u ≡ v (T → 0), on [x1; x2; ẑ1; ẑ2; ẑ3].
MatrixXd ReducedInterconnectionMatrix(const Plant& plant, const PhysicalGains& g,
                                      DisturbanceCompensation wc) {
  internal::CheckGainsMatchPlant(g.n(), plant.n());
  const int n = plant.n();
  const MatrixXd F = ControlGain(plant, g, wc);
  MatrixXd M = MatrixXd::Zero(5 * n, 5 * n);
  M.block(0, n, n, n).setIdentity();
  M.block(n, 2 * n, n, 3 * n) = plant.B * F;
  FillObserver(g, n, 2 * n, 0, 2 * n, M);
  M.block(3 * n, 2 * n, n, 3 * n) += plant.B_model * F;
  return M;
}

namespace {
// K = [−Kp, −Kd, −c I] (exact) and F = B0⁻¹K in a box; std::nullopt where B0⁻¹ cannot be
// enclosed.
struct EnclosedLaw {
  EnclosedMatrix K, F;
};
std::optional<EnclosedLaw> EnclosedControlGain(const Plant& plant, const PhysicalGains& g,
                                               DisturbanceCompensation wc) {
  const int n = plant.n();
  const double c = wc == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  MatrixXd K(n, 3 * n);
  K << -MatrixXd(g.Kp.asDiagonal()), -MatrixXd(g.Kd.asDiagonal()), -c * MatrixXd::Identity(n, n);
  const EnclosedMatrix B0inv = EnclosedInverse(plant.B_model);
  if (B0inv.mid.size() == 0) return std::nullopt;
  EnclosedLaw law{EnclosedMatrix::Exact(K), {}};
  law.F = Multiply(B0inv, law.K);
  return law;
}
// The observer rows of `mid` (FillObserver, exact doubles) plus K in the ẑ2 rows, with the
// sums' rounding: rows [row, row + 3n), the ẑ columns from z_col.
void AddLawToObserver(const EnclosedLaw& law, int n, int row, int z_col, EnclosedMatrix& M) {
  const EnclosedMatrix obs{M.mid.block(row + n, z_col, n, 3 * n),
                           M.rad.block(row + n, z_col, n, 3 * n)};
  SetBlock(M, row + n, z_col, Add(obs, law.K));
}
// The enclosed law of both matrices, after the gains' size check.
std::optional<EnclosedLaw> CheckedEnclosedLaw(const Plant& plant, const PhysicalGains& g,
                                              DisturbanceCompensation wc) {
  internal::CheckGainsMatchPlant(g.n(), plant.n());
  return EnclosedControlGain(plant, g, wc);
}
}  // namespace

EnclosedMatrix EnclosedInterconnectionMatrix(const Plant& plant, const PhysicalGains& g,
                                             DisturbanceCompensation wc) {
  const std::optional<EnclosedLaw> law = CheckedEnclosedLaw(plant, g, wc);
  if (!law) return {};
  const int n = plant.n();
  const Eigen::VectorXd tinv = plant.T.cwiseInverse();  // one rounding each
  const EnclosedMatrix Tinv{MatrixXd(tinv.asDiagonal()),
                            MatrixXd((RoundingGamma(1.0) * tinv.cwiseAbs()).asDiagonal())};
  EnclosedMatrix M = EnclosedMatrix::Exact(MatrixXd::Zero(6 * n, 6 * n));
  M.mid.block(0, n, n, n).setIdentity();
  M.mid.block(n, 2 * n, n, n) = plant.B;
  SetBlock(M, 2 * n, 2 * n, EnclosedMatrix{-Tinv.mid, Tinv.rad});
  SetBlock(M, 2 * n, 3 * n, Multiply(Tinv, law->F));
  FillObserver(g, n, 3 * n, 0, 3 * n, M.mid);  // exact: gains and ±1 in distinct places
  AddLawToObserver(*law, n, 3 * n, 3 * n, M);
  return M;
}

EnclosedMatrix EnclosedReducedInterconnectionMatrix(const Plant& plant, const PhysicalGains& g,
                                                    DisturbanceCompensation wc) {
  const std::optional<EnclosedLaw> law = CheckedEnclosedLaw(plant, g, wc);
  if (!law) return {};
  const int n = plant.n();
  EnclosedMatrix M = EnclosedMatrix::Exact(MatrixXd::Zero(5 * n, 5 * n));
  M.mid.block(0, n, n, n).setIdentity();
  SetBlock(M, n, 2 * n, Multiply(EnclosedMatrix::Exact(plant.B), law->F));
  FillObserver(g, n, 2 * n, 0, 2 * n, M.mid);
  AddLawToObserver(*law, n, 2 * n, 2 * n, M);
  return M;
}

}  // namespace adrcert
