#include "adrcert/analysis/peak_bound.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/common/fields.h"
#include "adrcert/model/scaling.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "common/check.h"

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

namespace {
// The integration of X' = AX, s' = |X| of ComputeImpulseL1 with any Odeint dense-output
// stepper (explicit Dormand–Prince, or Rosenbrock for stiff loops): records the e1 sign
// changes and stops once ‖X‖ has decayed below 1e-12 of its peak, at 200/|α|, or after
// MaxL1Steps steps (then `converged` is false).
//
// The step cap: 4e6 steps for the error dynamics of up to 4 axes (A 24×24, G 24×8), and
// beyond that a cap on the work, steps × rows(A)² × cols(G) ≤ 4e6 · 24² · 8 (each step
// multiplies X, rows(A) × cols(G), by a rows(A)² matrix a few times): about 10 s here.
int MaxL1Steps(int rows, int cols) {
  const double per_step = double(rows) * double(rows) * double(std::max(cols, 1));
  return static_cast<int>(std::min(4e6, 4e6 * 24.0 * 24.0 * 8.0 / per_step));
}

template <class Stepper, class System, class StateT>
void IntegrateL1(Stepper& stepper, const System& sys, StateT x, int n, int N, int m, double alpha,
                 double dt0, double peak, ImpulseL1& out) {
  stepper.initialize(x, 0.0, dt0);
  const double t_max = 200.0 / std::abs(alpha);
  std::vector<double> prev(n * m, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) prev[i * m + j] = out.initial_sign[i][j];
  StateT tmp = x;
  out.converged = false;
  const int max_steps = MaxL1Steps(N, m);
  while (stepper.current_time() < t_max) {
    if (out.steps >= max_steps) return;
    const auto [t0, t1] = stepper.do_step(sys);
    ++out.steps;
    const StateT& cur = stepper.current_state();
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
  out.converged = true;
  out.horizon = stepper.current_time();
  const StateT& fin = stepper.current_state();
  out.norms.resize(N, m);
  for (int j = 0; j < m; ++j)
    for (int k = 0; k < N; ++k) out.norms(k, j) = fin[N * m + j * N + k];
}
}  // namespace

// Stiff A (a lag pole 1/T far faster than the slowest mode): an explicit stepper would need
// ~fastest/|α| steps. X is propagated exactly, X(t + h) = e^{Ah}X(t) (Padé exponential), on
// a grid that starts at h = 0.005/max|λ| and doubles every 64 steps (e^{2Ah} = (e^{Ah})²)
// up to 0.05/ρ_s, ρ_s the largest |λ| among the modes at least 100× slower than the
// fastest: the fast modes have decayed by e^{−64} before the step outgrows them. |X| is
// integrated by Simpson's rule with the midpoint e^{Ah/2}X; sign changes of the e1
// responses are located by linear interpolation.
void ExponentialL1(const MatrixXd& A, const MatrixXd& G, int n, double alpha, double fastest,
                   double peak, ImpulseL1& out) {
  const int N = static_cast<int>(A.rows()), m = static_cast<int>(G.cols());
  const Eigen::VectorXcd ev = Eigenvalues(A);
  double rho_max = 0.0, rho_s = std::abs(alpha);
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    rho_max = std::max(rho_max, std::abs(ev[k]));
    if (-ev[k].real() <= 1e-2 * fastest) rho_s = std::max(rho_s, std::abs(ev[k]));
  }
  double h = 0.005 / rho_max;
  const double h_max = std::max(h, 0.05 / rho_s);
  MatrixXd E_half = (A * (0.5 * h)).exp(), E = E_half * E_half;
  MatrixXd X = G, S = MatrixXd::Zero(N, m);
  std::vector<double> prev(n * m, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) prev[i * m + j] = out.initial_sign[i][j];
  const double t_max = 200.0 / std::abs(alpha);
  double t = 0.0;
  out.converged = false;
  const int max_steps = MaxL1Steps(N, m);
  for (int level_steps = 0; t < t_max; ++level_steps) {
    if (out.steps >= max_steps) return;
    const MatrixXd Xm = E_half * X, X1 = E * X;
    S += (h / 6.0) * (X.cwiseAbs() + 4.0 * Xm.cwiseAbs() + X1.cwiseAbs());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) {
        const double v = X1(i, j);
        const double sgn = v > 0 ? 1.0 : (v < 0 ? -1.0 : prev[i * m + j]);
        if (sgn != prev[i * m + j] && prev[i * m + j] != 0.0) {
          const double v0 = X(i, j);
          const double frac = v0 != v ? v0 / (v0 - v) : 0.5;
          out.crossings[i * m + j].push_back(t + std::clamp(frac, 0.0, 1.0) * h);
        }
        if (sgn != 0.0) prev[i * m + j] = sgn;
      }
    X = X1;
    t += h;
    ++out.steps;
    const double norm = X.norm();
    peak = std::max(peak, norm);
    if (norm < 1e-12 * peak && t > 5.0 / std::abs(alpha)) break;
    if (level_steps >= 64 && 2.0 * h <= h_max) {  // next level: double the step
      E_half = E;
      E = E * E;
      h *= 2.0;
      level_steps = 0;
    }
  }
  out.converged = true;
  out.horizon = t;
  out.norms = S;
}

ImpulseL1 ComputeImpulseL1(const Plant& plant, const PhysicalGains& gains, L1Method method) {
  return ComputeImpulseL1(ErrorDynamicsMatrix(plant, gains), PeakInputMatrix(plant), plant.n(),
                          method);
}

ImpulseL1 ComputeImpulseL1(const MatrixXd& A, const MatrixXd& G, int n, L1Method method) {
  const int N = static_cast<int>(A.rows()), m = static_cast<int>(G.cols());
  if (A.cols() != N || G.rows() != N || n < 1 || n > N)
    throw std::invalid_argument("ComputeImpulseL1: A must be square, G have A's rows, n <= rows");
  ImpulseL1 out;
  const double alpha = SpectralAbscissa(A);
  // The L1 norms are finite only for a Hurwitz A: proved, not read off the sign of α.
  out.stable = alpha < 0.0 && VerifyHurwitz(A).stable();
  out.crossings.assign(n * m, {});
  out.initial_sign.assign(n, std::vector<double>(m, 0.0));
  if (!out.stable) return out;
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
  double peak = 0.0;
  for (int j = 0; j < m; ++j) peak = std::max(peak, G.col(j).norm());
  const double fastest = SpectralAbscissa(-A);  // −min Re λ: the fastest decay rate
  const double dt0 = 1e-3 / (fastest + 1e-300);
  // State: X (N×m, column-major) then s (N×m).
  const int dim = 2 * N * m;
  // Stiff loops (a lag pole 1/T far faster than the slowest mode) take an explicit
  // stepper ~ (fastest/|α|) steps; the linearly implicit Rosenbrock 4 method does not.
  const bool stiff = fastest > 1e4 * std::abs(alpha);
  if (method == L1Method::kExponential || (method == L1Method::kAuto && stiff)) {
    ExponentialL1(A, G, n, alpha, fastest, peak, out);
    out.method = "exponential";
    return out;
  }
  State x(dim, 0.0);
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
  auto stepper = odeint::make_dense_output(1e-14, 1e-10, odeint::runge_kutta_dopri5<State>());
  IntegrateL1(stepper, sys, x, n, N, m, alpha, dt0, peak, out);
  out.method = "dopri5";
  if (!out.converged && method == L1Method::kAuto) {  // too many explicit steps: go exact
    out.steps = 0;
    out.crossings.assign(n * m, {});
    ExponentialL1(A, G, n, alpha, fastest, peak, out);
    out.method = "exponential";
  }
  return out;
}

std::string_view ToString(PeakBound::Status s) {
  // In declaration order: kExact, kSmallGain, kNotApplicable, kValueBounded.
  return NameByIndex(s, {"exact", "small_gain", "not_applicable", "value_bounded"});
}

PeakBound ComputePeakBound(const Plant& plant, const ScaledGains& g, const BoundInputs& in) {
  const int n = plant.n(), N = 6 * n;
  PeakBound out;
  const PhysicalGains p = ToPhysical(g);
  if (!plant.model_matches()) {
    out.note = "not applicable: the error dynamics of docs/theory.md §2 assume B_model = B";
    return out;
  }
  out.l1 = ComputeImpulseL1(plant, p);
  if (!out.l1.stable) {
    out.note = "the error dynamics are not proved stable: no finite peak bound";
    return out;
  }
  if (!out.l1.converged) {
    out.note = "the L1 integration did not reach its horizon within " +
               std::to_string(out.l1.steps) + " steps: no bound";
    return out;
  }
  const VectorXd wexo = (VectorXd(2 * n) << in.xd3, in.z3rate).finished();
  if (in.exogenous) {
    out.status = PeakBound::Status::kExact;
    out.peak_e1 = out.l1.norms.topRows(n) * wexo;
    out.note = "exogenous xd''' and z3' = q'(t): tight for inputs with these per-axis bounds";
    return out;
  }
  // Small gain: |w_j| ≤ w̄_j + λ_j ‖ζ‖∞ with λ from the state-dependent parts of docs/theory.md §8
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
  return WorstCasePeak(ErrorDynamicsMatrix(plant, gains), PeakInputMatrix(plant), l1, wbar, axis);
}

double WorstCasePeak(const MatrixXd& A, const MatrixXd& G, const ImpulseL1& l1,
                     const VectorXd& wbar, int axis) {
  const int N = static_cast<int>(A.rows()), m = static_cast<int>(G.cols());
  if (!l1.stable) throw std::invalid_argument("WorstCasePeak: the loop is unstable");
  if (wbar.size() != m || axis < 0 || axis >= static_cast<int>(l1.initial_sign.size()))
    throw std::invalid_argument("WorstCasePeak: input bounds or axis out of range");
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
