#include "adrcert/numerics/damped_newton.h"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <limits>

#include "adrcert/model/fields.h"

namespace adrcert {

std::string_view ToString(NewtonStep::Status s) {
  // In declaration order: kMoved, kStationary, kSingularHessian, kNoAscent.
  return NameByIndex(s, {"moved", "stationary", "singular_hessian", "no_ascent"});
}

NewtonStep DampedNewtonStep(Eigen::VectorXd& x, double phi_x, const Eigen::VectorXd& g,
                            const Eigen::MatrixXd& H,
                            const std::function<std::optional<double>(const Eigen::VectorXd&)>& phi,
                            double scale) {
  NewtonStep out;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  Eigen::VectorXd step = ldlt.solve(g);
  if (ldlt.info() != Eigen::Success || !step.allFinite()) {
    // Jacobi-scaled: D H D (D = Diag(H)^-½) has a unit diagonal; barrier Hessians near the
    // end of a path have diagonals over many decades (1e14 … 1e22), and unscaled LDLᵀ can
    // meet a pivot that cancels to zero. The same step, Δ = D (DHD)⁻¹ D g.
    const Eigen::VectorXd hd = H.diagonal();
    if ((hd.array() > 0.0).all() && hd.allFinite()) {
      const Eigen::VectorXd d = hd.cwiseSqrt().cwiseInverse();
      ldlt.compute(d.asDiagonal() * H * d.asDiagonal());
      step = d.cwiseProduct(ldlt.solve(d.cwiseProduct(g)));
    }
  }
  if (ldlt.info() != Eigen::Success || !step.allFinite()) {
    out.status = NewtonStep::Status::kSingularHessian;
    out.decrement = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  out.decrement = g.dot(step) / scale;
  if (!(out.decrement > 1e-14)) {
    out.status = NewtonStep::Status::kStationary;
    return out;
  }
  double t = out.decrement > 0.25 ? 1.0 / (1.0 + std::sqrt(out.decrement)) : 1.0;  // damped
  for (int ls = 0; ls < 60; ++ls, t *= 0.5) {
    Eigen::VectorXd x1 = x + t * step;
    const auto phi1 = phi(x1);
    if (phi1 && *phi1 >= phi_x + 0.25 * t * scale * out.decrement) {
      x = std::move(x1);
      out.status = NewtonStep::Status::kMoved;
      return out;
    }
  }
  out.status = NewtonStep::Status::kNoAscent;
  return out;
}

}  // namespace adrcert
