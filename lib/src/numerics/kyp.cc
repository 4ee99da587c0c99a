#include "kyp.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

namespace adrcert::internal {

namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;

// x(ν) = (jνI − A)⁻¹b for many ν: A = QHQᵀ (H upper Hessenberg) once, then each ν solves
// (jνI − H)z = Qᵀb by Gaussian elimination with partial pivoting between adjacent rows
// (O(N²); jν is no eigenvalue of a Hurwitz A) and x = Qz.
class Resolvents {
 public:
  Resolvents(const MatrixXd& A, const VectorXd& b) {
    const Eigen::HessenbergDecomposition<MatrixXd> hd(A);
    H_ = hd.matrixH();
    Q_ = hd.matrixQ();
    qb_ = Q_.transpose() * b;
  }
  VectorXcd At(double nu) const {
    using C = std::complex<double>;
    const Eigen::Index n = H_.rows();
    M_ = -H_.cast<C>();
    M_.diagonal().array() += C(0.0, nu);
    z_ = qb_.cast<C>();
    // 1/d as conj(d)/|d|²: the C library's complex division (__divdc3, with its inf/NaN cases)
    // cost as much as the rest of the solve; d ≠ 0 here (jν is no eigenvalue).
    auto inverse = [](C d) { return std::conj(d) / std::norm(d); };
    for (Eigen::Index k = 0; k + 1 < n; ++k) {
      if (std::abs(M_(k + 1, k)) > std::abs(M_(k, k))) {
        M_.row(k).tail(n - k).swap(M_.row(k + 1).tail(n - k));
        std::swap(z_[k], z_[k + 1]);
      }
      const C l = M_(k + 1, k) * inverse(M_(k, k));
      M_.row(k + 1).tail(n - k - 1) -= l * M_.row(k).tail(n - k - 1);
      z_[k + 1] -= l * z_[k];
    }
    for (Eigen::Index k = n - 1; k >= 0; --k) {  // back substitution
      C v = z_[k];
      for (Eigen::Index j = k + 1; j < n; ++j) v -= M_(k, j) * z_[j];
      z_[k] = v * inverse(M_(k, k));
    }
    return Q_ * z_;
  }

 private:
  MatrixXd H_, Q_;
  VectorXd qb_;
  mutable MatrixXcd M_;  // workspace
  mutable VectorXcd z_;
};

// The frequencies the grid visits: 0, the imaginary parts of A's eigenvalues and 10 points
// a decade from 1e-2 of the smallest to 1e2 of the largest eigenvalue modulus.
// Empty when A is not Hurwitz (or has a non-finite eigenvalue).
std::vector<double> FrequencyGrid(const MatrixXd& A) {
  const VectorXcd ev = Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues();
  std::vector<double> nu{0.0};
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const std::complex<double>& z : ev) {
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag()) || !(z.real() < 0.0)) return {};
    lo = std::min(lo, std::abs(z));
    hi = std::max(hi, std::abs(z));
    if (z.imag() > 0.0) nu.push_back(z.imag());
  }
  const double a = std::log10(1e-2 * lo), e = std::log10(1e2 * hi);
  for (double x = a; x <= e + 1e-12; x += 0.1) nu.push_back(std::pow(10.0, x));
  return nu;
}

}  // namespace

double RealPartAt(const MatrixXd& A, const VectorXd& b, const VectorXd& c, double nu) {
  return (c.cast<std::complex<double>>().transpose() * Resolvents(A, b).At(nu))(0).real();
}

double PeakGainSquared(const MatrixXd& A, const VectorXd& b) {
  double peak = 0.0;
  const Resolvents x(A, b);
  for (double nu : FrequencyGrid(A)) peak = std::max(peak, x.At(nu).squaredNorm());
  return peak;
}

RealPartPeak SupRealPart(const MatrixXd& A, const VectorXd& b, const VectorXd& c) {
  RealPartPeak out;
  const std::vector<double> grid = FrequencyGrid(A);
  if (grid.empty()) return out;
  out.value = -std::numeric_limits<double>::infinity();
  const VectorXcd cc = c.cast<std::complex<double>>();
  const Resolvents resolvents(A, b);
  auto real_part = [&](double nu) { return (cc.transpose() * resolvents.At(nu))(0).real(); };
  for (double nu : grid) {
    const VectorXcd x = resolvents.At(nu);
    out.peak_gain_squared = std::max(out.peak_gain_squared, x.squaredNorm());
    if (const double v = (cc.transpose() * x)(0).real(); v > out.value) out.value = v, out.nu = nu;
  }
  if (!(out.value > 0.0)) {
    // The level-set matrix needs a level ≠ 0; a non-positive peak on the grid is reported as
    // it is (H(j∞) = 0 bounds the caller's supremum from below anyway).
    out.ok = std::isfinite(out.value);
    return out;
  }
  // Level γ: the eigenvalues of Z(γ) = blkdiag(A, −A) + [b; b][cᵀ, −cᵀ]/(2γ) on the imaginary
  // axis are the jν with H(jν) + H(−jν) = 2γ, i.e. Re H(jν) = γ (the zeros of the realization
  // [cᵀ, −cᵀ](sI − blkdiag(A, −A))⁻¹[b; b] − 2γ of H(s) + H(−s) − 2γ; A Hurwitz, so no
  // uncontrollable or unobservable mode sits on the axis). Between consecutive crossings
  // Re H is above or below γ; its values at their midpoints raise γ (quadratic convergence).
  const int n = static_cast<int>(A.rows());
  MatrixXd Z0 = MatrixXd::Zero(2 * n, 2 * n);
  Z0.topLeftCorner(n, n) = A;
  Z0.bottomRightCorner(n, n) = -A;
  VectorXd bb(2 * n), c2(2 * n);
  bb << b, b;
  c2 << c, -c;
  const MatrixXd bc = bb * c2.transpose();
  for (out.iterations = 1; out.iterations <= 40; ++out.iterations) {
    const MatrixXd Z = Z0 + bc / (2.0 * out.value);
    const VectorXcd ev = Eigen::EigenSolver<MatrixXd>(Z, false).eigenvalues();
    const double tol = 1e-8 * Z.norm();
    std::vector<double> nus{0.0};
    for (const std::complex<double>& z : ev)
      if (std::abs(z.real()) <= tol) nus.push_back(std::abs(z.imag()));
    std::sort(nus.begin(), nus.end());
    double best = out.value, best_nu = out.nu;
    for (std::size_t k = 1; k < nus.size(); ++k) {
      if (nus[k] - nus[k - 1] <= 1e-12 * nus[k]) continue;
      const double m = 0.5 * (nus[k] + nus[k - 1]);
      if (const double v = real_part(m); v > best) best = v, best_nu = m;
    }
    if (!(best > out.value * (1.0 + 1e-12))) {
      out.ok = true;
      return out;
    }
    out.value = best;
    out.nu = best_nu;
  }
  return out;  // did not settle
}

std::optional<MatrixXd> ShapedKypWeight(const MatrixXd& A, const VectorXd& b, const VectorXd& c,
                                        double r, double nu_star, double q_small, double fraction) {
  const std::vector<double> grid = FrequencyGrid(A);
  if (grid.empty()) return std::nullopt;
  const int n = static_cast<int>(A.rows());
  const Resolvents resolvents(A, b);
  const VectorXcd xs = resolvents.At(nu_star);
  MatrixXd V(n, 2);
  V.col(0) = xs.real();
  V.col(1) = xs.imag();
  const int rank = xs.imag().norm() > 1e-12 * xs.real().norm() ? 2 : 1;
  const Eigen::HouseholderQR<MatrixXd> qr(V.leftCols(rank));
  const MatrixXd basis = qr.householderQ() * MatrixXd::Identity(n, rank);
  const MatrixXd Pi = basis * basis.transpose();
  const VectorXcd cc = c.cast<std::complex<double>>();
  const MatrixXcd Pic = Pi.cast<std::complex<double>>();
  double q_big = std::numeric_limits<double>::infinity();
  for (double nu : grid) {
    const VectorXcd x = resolvents.At(nu);
    const VectorXcd along = Pic * x;
    const double room = r / 2.0 - (cc.transpose() * x)(0).real() - q_small * along.squaredNorm();
    const double across = (x - along).squaredNorm();
    if (across > 0.0) q_big = std::min(q_big, room / across);
  }
  if (!std::isfinite(q_big)) q_big = q_small;
  q_big = std::max(q_small, fraction * q_big);
  return MatrixXd(q_small * Pi + q_big * (MatrixXd::Identity(n, n) - Pi));
}

std::optional<MatrixXd> KypRiccati(const MatrixXd& A, const VectorXd& b, const VectorXd& c,
                                   double r, const MatrixXd& Q, bool stable) {
  // AᵀP + PA + (Pb + c)(Pb + c)ᵀ/r + Q = ÃᵀP + PÃ + P R P + Q̃ with Ã = A + bcᵀ/r,
  // R = bbᵀ/r, Q̃ = ccᵀ/r + Q; its Hamiltonian [Ã R; −Q̃ −Ãᵀ] maps [I; P] onto itself
  // (times Ã + RP) for every solution; the stable subspace [X; Y] gives P = Y X⁻¹.
  const int n = static_cast<int>(A.rows());
  const MatrixXd At = A + b * c.transpose() / r;
  MatrixXd H(2 * n, 2 * n);
  H.topLeftCorner(n, n) = At;
  H.topRightCorner(n, n) = b * b.transpose() / r;
  H.bottomLeftCorner(n, n) = -(c * c.transpose() / r + Q);
  H.bottomRightCorner(n, n) = -At.transpose();
  const Eigen::EigenSolver<MatrixXd> es(H);
  if (es.info() != Eigen::Success) return std::nullopt;
  const double tol = 1e-10 * H.norm();
  MatrixXcd X(n, n), Y(n, n);
  int k = 0;
  for (int i = 0; i < 2 * n; ++i) {
    if (std::abs(es.eigenvalues()[i].real()) <= tol) return std::nullopt;  // on the axis
    if ((es.eigenvalues()[i].real() < 0.0) == stable) {
      if (k == n) return std::nullopt;
      X.col(k) = es.eigenvectors().col(i).head(n);
      Y.col(k) = es.eigenvectors().col(i).tail(n);
      ++k;
    }
  }
  if (k != n) return std::nullopt;
  const Eigen::PartialPivLU<MatrixXcd> lu(X.transpose());
  const MatrixXcd Pt = lu.solve(Y.transpose());  // Xᵀ Pᵀ = Yᵀ
  MatrixXd P = Pt.transpose().real();
  P = 0.5 * (P + P.transpose()).eval();
  if (!P.allFinite()) return std::nullopt;
  return P;
}

}  // namespace adrcert::internal
