#include "lmi_barrier.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>

#include "adrcert/numerics/damped_newton.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

MatrixXd Assemble(const AffineLmiBlock& b, const VectorXd& y) {
  MatrixXd F = b.F0;
  for (std::size_t k = 0; k < b.Fk.size(); ++k)
    if (y[static_cast<Eigen::Index>(k)] != 0.0)
      F.noalias() += y[static_cast<Eigen::Index>(k)] * b.Fk[k];
  return 0.5 * (F + F.transpose());
}

// −Σ log det F_b(y), empty outside the domain.
std::optional<double> Barrier(const LmiProblem& p, const VectorXd& y) {
  double sum = 0.0;
  for (const AffineLmiBlock& b : p.blocks) {
    Eigen::LLT<MatrixXd> llt(Assemble(b, y));
    if (llt.info() != Eigen::Success) return std::nullopt;
    const auto d = llt.matrixLLT().diagonal();
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      if (!(d[i] > 0.0) || !std::isfinite(d[i])) return std::nullopt;
      sum -= 2.0 * std::log(d[i]);
    }
  }
  return sum;
}

// Gradient and Hessian of −Σ log det F_b at y (W_bk = L⁻¹ F_bk L⁻ᵀ: g_k = −Σ tr W_bk,
// H_kl = Σ ⟨W_bk, W_bl⟩).
bool Derivatives(const LmiProblem& p, const VectorXd& y, VectorXd& g, MatrixXd& H) {
  const Eigen::Index K = y.size();
  g = VectorXd::Zero(K);
  H = MatrixXd::Zero(K, K);
  std::vector<MatrixXd> W(static_cast<std::size_t>(K));
  for (const AffineLmiBlock& b : p.blocks) {
    Eigen::LLT<MatrixXd> llt(Assemble(b, y));
    if (llt.info() != Eigen::Success) return false;
    const auto L = llt.matrixL();
    if (static_cast<Eigen::Index>(b.terms.size()) == K) {
      const MatrixXd Zh = L.solve(b.Z);
      const MatrixXd G = Zh.transpose() * Zh;
      for (Eigen::Index k = 0; k < K; ++k) {
        const auto& tk = b.terms[static_cast<std::size_t>(k)];
        double tr = 0.0;
        for (const LowRankTerm& a : tk) tr += 2.0 * a.coef * G(a.x, a.y);
        g[k] -= tr;
        for (Eigen::Index l = k; l < K; ++l) {
          double v = 0.0;
          for (const LowRankTerm& a : tk)
            for (const LowRankTerm& c : b.terms[static_cast<std::size_t>(l)])
              v += 2.0 * a.coef * c.coef * (G(a.x, c.x) * G(a.y, c.y) + G(a.x, c.y) * G(a.y, c.x));
          H(k, l) += v;
          if (l != k) H(l, k) += v;
        }
      }
      continue;
    }
    for (Eigen::Index k = 0; k < K; ++k) {
      MatrixXd X = L.solve(b.Fk[static_cast<std::size_t>(k)]);
      W[static_cast<std::size_t>(k)] = L.solve(X.transpose());
      g[k] -= W[static_cast<std::size_t>(k)].trace();
    }
    for (Eigen::Index k = 0; k < K; ++k)
      for (Eigen::Index l = k; l < K; ++l) {
        const double v =
            W[static_cast<std::size_t>(k)].cwiseProduct(W[static_cast<std::size_t>(l)]).sum();
        H(k, l) += v;
        if (l != k) H(l, k) += v;
      }
  }
  return true;
}

int TotalSize(const LmiProblem& p) {
  int m = 0;
  for (const AffineLmiBlock& b : p.blocks) m += static_cast<int>(b.F0.rows());
  return m;
}

// Path following from a strictly feasible y. `stop` ends it early (phase one: s < 0).
template <class Gap, class Stop>
double PathFollow(const LmiProblem& p, VectorXd& y, double t, Gap gap_target, int max_steps,
                  int& steps, bool& converged, Stop stop, double centering_decrement = 1e-9) {
  const double total = TotalSize(p);
  converged = false;
  VectorXd g;
  MatrixXd H;
  while (steps < max_steps) {
    // Centering: maximize φ(y) = −(t cᵀy + barrier(y)). `centered`: the last Newton
    // decrement was below 1e-3 (the gap bound m/t holds up to a factor 1 + O(λ)).
    bool centered = false;
    for (int it = 0; it < 60 && steps < max_steps; ++it) {
      if (!Derivatives(p, y, g, H)) return t;
      const VectorXd grad = t * p.c + g;
      const auto phi = [&](const VectorXd& x) -> std::optional<double> {
        const auto b = Barrier(p, x);
        if (!b) return std::nullopt;
        return -(t * p.c.dot(x) + *b);
      };
      const double phi_y = *phi(y);
      ++steps;
      const NewtonStep s = DampedNewtonStep(y, phi_y, -grad, H, phi);
      if (stop(y)) return t;
      centered = s.status == NewtonStep::Status::kStationary ||
                 (s.status == NewtonStep::Status::kMoved && s.decrement < 1e-3);
      if (s.status != NewtonStep::Status::kMoved || s.decrement < centering_decrement) break;
    }
    if (centered && total / t < gap_target(y)) {
      converged = true;
      return t;
    }
    t *= 50.0;
  }
  return t;
}

}  // namespace

bool LmiStrictlyFeasible(const LmiProblem& p, const VectorXd& y) {
  return Barrier(p, y).has_value();
}

LmiSolution SolveLmi(const LmiProblem& p, const VectorXd& y0, double relative_gap,
                     double objective_floor, int max_newton_steps,
                     const std::function<bool(const VectorXd&)>& stop, double centering_decrement) {
  LmiSolution out;
  const Eigen::Index K = p.c.size();
  VectorXd y = y0;
  if (!LmiStrictlyFeasible(p, y)) {
    // Phase one: variables (y, s), blocks F_b(y) + sI ≻ 0 and s + 1 > 0, minimize s.
    LmiProblem p1;
    double s0 = 1.0;
    for (const AffineLmiBlock& b : p.blocks) {
      AffineLmiBlock b1;
      b1.F0 = b.F0;
      b1.Fk = b.Fk;
      const Eigen::Index nb = b.F0.rows();
      b1.Fk.push_back(MatrixXd::Identity(nb, nb));
      if (static_cast<Eigen::Index>(b.terms.size()) == K) {  // + sI = Σ ½(e_i e_iᵀ + e_i e_iᵀ)
        b1.Z.resize(nb, b.Z.cols() + nb);
        b1.Z << b.Z, MatrixXd::Identity(nb, nb);
        b1.terms = b.terms;
        std::vector<LowRankTerm> s_terms;
        for (Eigen::Index i = 0; i < nb; ++i) {
          const int c = static_cast<int>(b.Z.cols() + i);
          s_terms.push_back({c, c, 0.5});
        }
        b1.terms.push_back(std::move(s_terms));
      }
      const MatrixXd F = Assemble(b, y);
      const double lmin = F.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff();
      s0 = std::max(s0, 1.0 - lmin + 1e-3 * std::abs(lmin));
      p1.blocks.push_back(std::move(b1));
    }
    AffineLmiBlock bound;
    bound.F0 = MatrixXd::Constant(1, 1, 1.0);
    bound.Fk.assign(static_cast<std::size_t>(K), MatrixXd::Zero(1, 1));
    bound.Fk.push_back(MatrixXd::Constant(1, 1, 1.0));
    p1.blocks.push_back(std::move(bound));
    p1.c = VectorXd::Zero(K + 1);
    p1.c[K] = 1.0;
    VectorXd ys(K + 1);
    ys << y, s0;
    bool conv = false;
    PathFollow(
        p1, ys, TotalSize(p1) / s0, [](const VectorXd&) { return 1e-9; }, max_newton_steps,
        out.newton_steps, conv, [&](const VectorXd& x) { return x[K] < 0.0; });
    if (!(ys[K] < 0.0)) return out;  // no strictly feasible point found
    y = ys.head(K);
    if (!LmiStrictlyFeasible(p, y)) return out;
  }
  out.feasible = true;
  if (p.c.isZero(0.0)) {  // a feasibility problem: done at the first strictly feasible y
    out.y = y;
    return out;
  }
  const double floor = objective_floor;
  const double t0 = TotalSize(p) / std::max({std::abs(p.c.dot(y)), floor, 1e-300});
  bool stopped = false;
  const double t_end = PathFollow(
      p, y, t0,
      [&](const VectorXd& x) { return relative_gap * std::max(std::abs(p.c.dot(x)), floor); },
      max_newton_steps, out.newton_steps, out.converged,
      [&](const VectorXd& x) {
        stopped = stop && stop(x);
        return stopped;
      },
      centering_decrement);
  out.stopped = stopped;
  if (out.converged) out.gap_bound = 2.0 * TotalSize(p) / t_end;
  out.y = y;
  out.objective = p.c.dot(y);
  out.feasible = LmiStrictlyFeasible(p, y);
  return out;
}

}  // namespace adrcert::internal
