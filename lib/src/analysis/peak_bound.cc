#include "adrcert/analysis/peak_bound.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <stdexcept>

#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/model/fields.h"
#include "adrcert/model/scaling.h"
#include "adrcert/numerics/spectral.h"
#include "check.h"

namespace adrcert {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd PeakInputMatrix(const Plant& plant) {
  const int n = plant.n();
  MatrixXd G = MatrixXd::Zero(6 * n, 2 * n);
  G.block(5 * n, 0, n, n) = plant.B.inverse();         // ũ' ∋ B⁻¹ xd'''
  G.block(4 * n, n, n, n) = MatrixXd::Identity(n, n);  // z̃3' ∋ z3'
  return G;
}

ImpulseL1 ComputeImpulseL1(const Plant& plant, const PhysicalGains& gains) {
  const int n = plant.n(), N = 6 * n, m = 2 * n;
  ImpulseL1 out;
  const MatrixXd A = ErrorDynamicsMatrix(plant, gains);
  const double alpha = SpectralAbscissa(A);
  out.stable = alpha < 0.0;
  out.crossings.assign(n * m, {});
  out.initial_sign.assign(n, std::vector<double>(m, 0.0));
  if (!out.stable) return out;
  const MatrixXd G = PeakInputMatrix(plant);
  // State: X (N×m, column-major) then s (N×m).
  State x(2 * N * m, 0.0);
  for (int j = 0; j < m; ++j)
    for (int k = 0; k < N; ++k) x[j * N + k] = G(k, j);
  auto sys = [&](const State& s, State& ds, double) {
    for (int j = 0; j < m; ++j) {
      const Eigen::Map<const VectorXd> col(&s[j * N], N);
      Eigen::Map<VectorXd> dcol(&ds[j * N], N);
      dcol.noalias() = A * col;
      for (int k = 0; k < N; ++k) ds[N * m + j * N + k] = std::abs(s[j * N + k]);
    }
  };
  // Initial signs of the e1 responses: g_ij(0+) ≈ (A G)_ij t + … ; take the first nonzero
  // Taylor term.
  {
    MatrixXd M = G;
    for (int order = 0; order < 8; ++order) {
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j)
          if (out.initial_sign[i][j] == 0.0 && M(i, j) != 0.0)
            out.initial_sign[i][j] = M(i, j) > 0 ? 1 : -1;
      M = A * M;
    }
  }
  auto stepper = odeint::make_dense_output(1e-14, 1e-10, odeint::runge_kutta_dopri5<State>());
  stepper.initialize(x, 0.0, 1e-3 / (SpectralAbscissa(-A) + 1e-300));
  double peak = 0.0;
  for (int j = 0; j < m; ++j) peak = std::max(peak, G.col(j).norm());
  const double t_max = 200.0 / std::abs(alpha);
  std::vector<double> prev(n * m, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) prev[i * m + j] = out.initial_sign[i][j];
  State tmp(x.size());
  while (stepper.current_time() < t_max) {
    const auto [t0, t1] = stepper.do_step(sys);
    ++out.steps;
    const State& cur = stepper.current_state();
    double norm2 = 0.0;
    for (int k = 0; k < N * m; ++k) norm2 += cur[k] * cur[k];
    peak = std::max(peak, std::sqrt(norm2));
    // Sign changes of the e1 responses in (t0, t1], located by bisection on the dense output.
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) {
        const double v1 = cur[j * N + i];
        const double sgn = v1 > 0 ? 1.0 : (v1 < 0 ? -1.0 : prev[i * m + j]);
        if (sgn != prev[i * m + j] && prev[i * m + j] != 0.0) {
          double a = t0, b = t1;
          for (int it = 0; it < 60; ++it) {
            const double c = 0.5 * (a + b);
            stepper.calc_state(c, tmp);
            const double vc = tmp[j * N + i];
            if ((vc > 0 ? 1.0 : -1.0) == prev[i * m + j])
              a = c;
            else
              b = c;
          }
          out.crossings[i * m + j].push_back(0.5 * (a + b));
        }
        if (sgn != 0.0) prev[i * m + j] = sgn;
      }
    if (std::sqrt(norm2) < 1e-12 * peak && stepper.current_time() > 5.0 / std::abs(alpha)) break;
  }
  out.horizon = stepper.current_time();
  const State& fin = stepper.current_state();
  out.norms.resize(N, m);
  for (int j = 0; j < m; ++j)
    for (int k = 0; k < N; ++k) out.norms(k, j) = fin[N * m + j * N + k];
  return out;
}

std::string_view ToString(PeakBound::Status s) {
  // In declaration order: kExact, kSmallGain, kNotApplicable.
  return NameByIndex(s, {"exact", "small_gain", "not_applicable"});
}

PeakBound ComputePeakBound(const Plant& plant, const ScaledGains& g, const BoundInputs& in) {
  const int n = plant.n(), N = 6 * n;
  PeakBound out;
  const PhysicalGains p = ToPhysical(g);
  out.l1 = ComputeImpulseL1(plant, p);
  if (!out.l1.stable) {
    out.note = "the loop is unstable: no finite peak bound";
    return out;
  }
  const VectorXd wexo = (VectorXd(2 * n) << in.xd3, in.z3rate).finished();
  if (in.exogenous) {
    out.status = PeakBound::Status::kExact;
    out.peak_e1 = out.l1.norms.topRows(n) * wexo;
    out.note = "exogenous xd''' and z3' = q'(t): tight for inputs with these per-axis bounds";
    return out;
  }
  // Small gain: |w_j| ≤ w̄_j + λ_j ‖ζ‖∞ with λ from the state-dependent parts of MATH.md §8
  // in unscaled coordinates (‖L ζ‖₂ ≤ ‖L‖₂ √N ‖ζ‖∞).
  const SignalDerivativeMaps L = DerivativeMaps(plant, p);
  auto nrm = [](const MatrixXd& M) { return Eigen::JacobiSVD<MatrixXd>(M).singularValues()(0); };
  const DerivativeBounds& d = in.d;
  const double ha = d.h1a + d.h2a, hb = d.h1b + d.h2b;
  const double lin_hu = d.h1a * nrm(L.z1) + d.h1b * nrm(L.z2);
  const double lin_z3 = d.qz1 * nrm(L.x1) + d.qz2 * nrm(L.x2) + d.qu * nrm(L.u) + ha * nrm(L.x1) +
                        hb * nrm(L.x2) + lin_hu;
  const double const_hu = ha * in.xb1 + hb * in.xb2;
  const double const_z3 = d.qz1 * in.xb1 + d.qz2 * in.xb2 + d.qt + 2 * const_hu;
  const double sq = std::sqrt(static_cast<double>(N));
  VectorXd lam(2 * n), w0(2 * n);
  for (int i = 0; i < n; ++i) {
    lam[i] = sq * lin_hu;      // ũ channel: xd''' − h_u'
    lam[n + i] = sq * lin_z3;  // z̃3 channel: q' + h' − h_u'
    w0[i] = in.xd3[i] + const_hu;
    w0[n + i] = std::max(in.z3rate[i], const_z3);
  }
  // ‖ζ‖∞ ≤ Γ(w0 + λ‖ζ‖∞) with Γ = the L1 matrix: loop gain max_k Σ_j Γ_kj λ_j.
  const VectorXd gain_rows = out.l1.norms * lam;
  out.loop_gain = gain_rows.maxCoeff();
  if (!(out.loop_gain < 1.0)) {
    out.note = "state-dependent terms: small-gain loop gain " + internal::Num(out.loop_gain) +
               " >= 1, no bound";
    return out;
  }
  const double zeta_inf = (out.l1.norms * w0).maxCoeff() / (1.0 - out.loop_gain);
  out.peak_e1 = out.l1.norms.topRows(n) * (w0 + lam * zeta_inf);
  out.status = PeakBound::Status::kSmallGain;
  out.note =
      "state-dependent terms closed by small gain (loop gain " + internal::Num(out.loop_gain) + ")";
  return out;
}

double WorstCasePeak(const Plant& plant, const PhysicalGains& gains, const ImpulseL1& l1,
                     const VectorXd& wbar, int axis) {
  const int n = plant.n(), N = 6 * n, m = 2 * n;
  if (!l1.stable) throw std::invalid_argument("WorstCasePeak: the loop is unstable");
  const MatrixXd A = ErrorDynamicsMatrix(plant, gains);
  const MatrixXd G = PeakInputMatrix(plant);
  const double T = l1.horizon;
  // w_j(t) = w̄_j sign(g_ij(T − t)): switching times T − crossings, in increasing order.
  std::vector<double> switches{0.0, T};
  for (int j = 0; j < m; ++j)
    for (double c : l1.crossings[axis * m + j])
      if (c < T) switches.push_back(T - c);
  std::sort(switches.begin(), switches.end());
  State z(N, 0.0);
  VectorXd w(m);
  for (std::size_t k = 0; k + 1 < switches.size(); ++k) {
    const double a = switches[k], b = switches[k + 1];
    if (!(b > a)) continue;
    const double mid = T - 0.5 * (a + b);  // the impulse-response time this segment sees
    for (int j = 0; j < m; ++j) {
      // sign of g_ij at `mid`: initial sign flipped once per crossing before it.
      double sg = l1.initial_sign[axis][j];
      for (double c : l1.crossings[axis * m + j])
        if (c < mid) sg = -sg;
      w[j] = wbar[j] * sg;
    }
    const VectorXd f = G * w;
    auto sys = [&](const State& s, State& ds, double) {
      const Eigen::Map<const VectorXd> sv(s.data(), N);
      Eigen::Map<VectorXd> dv(ds.data(), N);
      dv.noalias() = A * sv + f;
    };
    odeint::integrate_adaptive(
        odeint::make_controlled(1e-14, 1e-10, odeint::runge_kutta_dopri5<State>()), sys, z, a, b,
        (b - a) / 10.0);
  }
  return z[axis];
}

}  // namespace adrcert
