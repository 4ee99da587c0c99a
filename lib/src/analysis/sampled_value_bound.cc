#include "adrcert/analysis/sampled_value_bound.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <optional>
#include <vector>

#include "adrcert/numerics/enclosed_exp.h"
#include "adrcert/numerics/enclosure.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"

namespace adrcert {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// 6-point Gauss–Legendre nodes and weights on [0, 1].
constexpr std::array<double, 6> kNodes = {0.033765242898423986, 0.16939530676686776,
                                          0.38069040695840156,  0.61930959304159844,
                                          0.83060469323313224,  0.96623475710157601};
constexpr std::array<double, 6> kWeights = {0.085662246189585173, 0.18038078652406930,
                                            0.23395696728634552,  0.23395696728634552,
                                            0.18038078652406930,  0.085662246189585173};
constexpr long kMaxSamples = 4000000;
// Work cap of the ℓ1 sums (multiply-adds, ~0.5 s): beyond, no bound (not converged).
constexpr double kMaxWork = 1e9;

// A bound S ≥ Σ_k ‖A^k‖ for every one-step map A of the box, in the balanced norm
// ‖x‖ = ‖D⁻¹x‖∞ (D the balancing of the midpoint A_c, powers of 2):
// - the midpoint's powers in double, P̂_{k+1} = fl(P̂_k A_b) (A_b = D⁻¹A_cD), with
//   A_b^k − P̂_k = Σ_{j<k} A_b^{k−1−j} r_j, ‖r_j‖ ≤ γ_{N+2}‖P̂_j‖‖|A_b|‖, so
//   u_k = ‖P̂_k‖ + max_{i<k} u_i · Σ_{j<k} ‖r_j‖ ≥ ‖A_b^k‖;
// - at the first L with u_L < 1/2, S_c = Σ_{k<L} u_k / (1 − u_L) ≥ Σ_k ‖A_b^k‖;
// - every A = A_c + Δ of the box (‖D⁻¹ΔD‖ ≤ δ): A^k − A_c^k = Σ_j A^j Δ A_c^{k−1−j}, so
//   S ≤ S_c / (1 − δ S_c) (small gain), when δ S_c < 1.
struct PowerSumBound {
  double S = 0.0;    // ≥ Σ_k ‖A^k‖ for every A of the box
  double G = 0.0;    // ≥ ‖D⁻¹(R + γ_N|A_c|)D‖∞: a step's deviation per unit ‖X̂‖
  VectorXd d, dinv;  // D
  // ‖D⁻¹x‖∞ for a vector (an upper bound).
  [[nodiscard]] double Norm(const VectorXd& x) const {
    return dinv.cwiseProduct(x).cwiseAbs().maxCoeff() * (1.0 + RoundingGamma(1.0));
  }
  // (|C|D)1: the outputs' gain from ‖·‖.
  [[nodiscard]] VectorXd Gain(const MatrixXd& C) const {
    return (C.cwiseAbs() * d.asDiagonal()).rowwise().sum() *
           (1.0 + RoundingGamma(static_cast<double>(d.size()) + 2.0));
  }
};

std::optional<PowerSumBound> PowerSumBoundOf(const MatrixXd& A, const MatrixXd& rad,
                                             double max_work) {
  const Eigen::Index N = A.rows();
  const double Nd = static_cast<double>(N);
  PowerSumBound out;
  const MatrixXd Ab = Balance(A, &out.d);
  out.dinv = out.d.cwiseInverse();
  const auto inf_norm = [Nd](const MatrixXd& m) {
    return m.cwiseAbs().rowwise().sum().maxCoeff() * (1.0 + RoundingGamma(Nd + 2.0));
  };
  const double a_norm = inf_norm(Ab), g = RoundingGamma(Nd + 2.0);
  const long max_powers = std::max(16L, static_cast<long>(max_work / (Nd * Nd * Nd)));
  MatrixXd P = MatrixXd::Identity(N, N);
  double sum_u = 0.0, max_u = 0.0, sum_r = 0.0, Sc = 0.0;
  for (long k = 0;; ++k) {
    const double pk = inf_norm(P);
    const double uk = (pk + max_u * sum_r) * kRadiusInflation;
    if (!std::isfinite(uk) || k > max_powers) return std::nullopt;
    if (k > 0 && uk < 0.5) {
      Sc = sum_u / (1.0 - uk) * (1.0 + RoundingGamma(4.0));
      break;
    }
    sum_u += uk;
    max_u = std::max(max_u, uk);
    sum_r += g * pk * a_norm;
    P = (P * Ab).eval();
  }
  const double delta =
      inf_norm(out.dinv.asDiagonal() * rad * out.d.asDiagonal());
  if (!(delta * Sc < 0.5)) return std::nullopt;
  out.S = Sc / (1.0 - delta * Sc) * (1.0 + RoundingGamma(4.0));
  const MatrixXd Gm = rad + g * A.cwiseAbs();
  out.G = inf_norm(out.dinv.asDiagonal() * Gm * out.d.asDiagonal());
  return out;
}

}  // namespace

SampledValueBound ComputeSampledValueBound(const Plant& plant, const PhysicalGains& g,
                                           DisturbanceCompensation wc, const SampledLoop& loop,
                                           const SampledValueInputs& in) {
  const int n = plant.n();
  for (const VectorXd* v :
       {&in.xd1, &in.xd2, &in.xd3, &in.plant, &in.compensation, &in.compensation_rate})
    if (v->size() != n || !v->allFinite() || (v->array() < 0.0).any())
      throw std::invalid_argument(
          "ComputeSampledValueBound: every input bound needs n non-negative finite entries");
  if (!(in.encoder_step >= 0.0) || !std::isfinite(in.encoder_step))
    throw std::invalid_argument("ComputeSampledValueBound: encoder_step must be >= 0");
  SampledValueBound out;
  const SampledStability st = AnalyzeSampledStability(plant, g, wc, loop);
  out.stable = st.stable();
  if (!out.stable) {
    out.note = "the sampled loop is not proved stable: no finite bound";
    return out;
  }
  const double h = loop.period;
  const int N = loop.delay ? 7 * n : 6 * n;
  // Homogeneous map in shifted coordinates: z = S ξ.
  VectorXd S = VectorXd::Constant(N, -1.0);
  S.segment(2 * n, n).setOnes();
  if (loop.delay) S.tail(n).setOnes();
  // The enclosed one-step map (the same box the stability proof covers): the sums below run
  // on its midpoint, and the deviation of every matrix of the box is bounded after them.
  const EnclosedMatrix Abox = EnclosedSampledLoopMatrix(plant, g, wc, loop);
  const MatrixXd A = S.asDiagonal() * Abox.mid * S.asDiagonal();  // S = ±1: exact
  const std::optional<PowerSumBound> powers = PowerSumBoundOf(A, Abox.rad, kMaxWork);
  if (!powers) {
    out.note = "the powers of the sampled loop's one-step map are not proved to decay within "
               "the work limit (the loop's slowest mode is too slow for its sample rate): "
               "no bound";
    return out;
  }
  // Plant [e1 e2 u]: A_p, with the held a and the e2' input b (Van Loan).
  MatrixXd Mp = MatrixXd::Zero(5 * n, 5 * n);
  Mp.block(0, n, n, n).setIdentity();
  Mp.block(n, 2 * n, n, n) = -plant.B;
  for (int i = 0; i < n; ++i) {
    Mp(2 * n + i, 2 * n + i) = -1.0 / plant.T[i];
    Mp(2 * n + i, 3 * n + i) = 1.0 / plant.T[i];  // held a
    Mp(n + i, 4 * n + i) = 1.0;                   // e2' input (held)
  }
  const MatrixXd Ep = BalancedExp(Mp * h);
  const MatrixXd Ap = Mp.topLeftCorner(3 * n, 3 * n);
  const MatrixXd Ga = Ep.block(0, 3 * n, 3 * n, n), Ge2 = Ep.block(0, 4 * n, 3 * n, n);
  // Observer discretization per axis (ε rows 3n + r·n + i).
  const MatrixXd B0i = plant.B_model.inverse();
  std::vector<DiscreteObserver> obs;
  for (int i = 0; i < n; ++i)
    obs.push_back(DiscretizeObserver(g.K1[i], g.K2[i], g.K3[i], h, loop.observer));
  // Held channels: columns of W with bounds wbar; feedthrough of a_k (no delay) in Dfeed.
  std::vector<VectorXd> cols;
  std::vector<double> wbar;
  std::vector<VectorXd> feed;  // a_k's direct dependence (n entries) per held column
  std::vector<double> rate;    // bound on |w_{k+1} − w_k| (0: none known)
  auto add = [&](VectorXd col, double bound, VectorXd f, double dw = 0.0) {
    if (!(bound > 0.0)) return;
    cols.push_back(std::move(col));
    wbar.push_back(bound);
    feed.push_back(std::move(f));
    rate.push_back(dw);
  };
  for (int j = 0; j < n; ++j) {
    for (double sign : {1.0, -1.0}) {  // +xd''_k (feedforward) and −h_u,k share the law's path
      const double bound = sign > 0 ? in.xd2[j] : in.compensation[j];
      const double dw = sign > 0 ? h * in.xd3[j] : h * in.compensation_rate[j];
      VectorXd col = VectorXd::Zero(N), f = VectorXd::Zero(n);
      if (sign > 0) col.head(3 * n) += Ge2.col(j);  // xd''_k into e2' (held part)
      if (!loop.delay) {
        col.head(3 * n) += sign * Ga * B0i.col(j);  // a_k = v_k ∋ ±B0⁻¹ e_j
        f = sign * B0i.col(j);
      } else {
        for (int r = 0; r < 3; ++r) col[3 * n + r * n + j] += sign * obs[j].Gw[r];
        col.tail(n) += sign * B0i.col(j);  // a_prev⁺ = v_k
      }
      add(std::move(col), bound, std::move(f), dw);
    }
    // Encoder rounding η (y = x1 + η): ε⁺ ∋ Γy(xd − y) = Γy(e1 − η).
    {
      VectorXd col = VectorXd::Zero(N);
      for (int r = 0; r < 3; ++r) col[3 * n + r * n + j] = -obs[j].Gy[r];
      add(std::move(col), 0.5 * in.encoder_step, VectorXd::Zero(n));
    }
    // Observer reference residual. ZOH: rho = psi xd'_k + rest, psi = int_0^h e^{A_o(h-s)} L s ds
    // (a held channel with rate h |xd''|), |rest_r| <= int |[E L]_r| s^2/2 ds |xd''| +
    // int |[E e2]_r| s ds |xd(3)|. Euler: rho = int_0^h (r'(t_k + s) - r'(t_k)) ds per component.
    Eigen::Vector3d rbar = Eigen::Vector3d::Zero();
    if (loop.observer == ObserverDiscretization::kForwardEuler) {
      rbar << 0.5 * h * h * in.xd2[j], 0.5 * h * h * in.xd3[j], 0.0;
    } else {
      Eigen::Matrix3d Ao;
      Ao << -g.K1[j], 1, 0, -g.K2[j], 0, 1, -g.K3[j], 0, 0;
      const Eigen::Vector3d L(g.K1[j], g.K2[j], g.K3[j]), e2(0, 1, 0);
      Eigen::Vector3d psi = Eigen::Vector3d::Zero();
      constexpr int kPanels = 32;  // composite Gauss on [0, h]
      for (int p = 0; p < kPanels; ++p)
        for (std::size_t q = 0; q < kNodes.size(); ++q) {
          const double s = h * (p + kNodes[q]) / kPanels, w = h * kWeights[q] / kPanels;
          const Eigen::Matrix3d E = (Ao * (h - s)).exp();
          psi += w * s * (E * L);
          rbar += w * (0.5 * s * s * (E * L).cwiseAbs() * in.xd2[j] +
                       s * (E * e2).cwiseAbs() * in.xd3[j]);
        }
      VectorXd col = VectorXd::Zero(N);
      for (int r = 0; r < 3; ++r) col[3 * n + r * n + j] = psi[r];
      add(std::move(col), in.xd1[j], VectorXd::Zero(n), h * in.xd2[j]);
    }
    for (int r = 0; r < 3; ++r) {
      VectorXd col = VectorXd::Zero(N);
      col[3 * n + r * n + j] = 1.0;
      add(std::move(col), rbar[r], VectorXd::Zero(n));
    }
    // Continuous channels into e2': −d(t) and xd''(t) − xd''_k, at the quadrature nodes.
    for (double sign : {-1.0, 1.0}) {
      const double bound = sign < 0 ? in.plant[j] : h * in.xd3[j];
      for (std::size_t q = 0; q < kNodes.size(); ++q) {
        const double s = h * kNodes[q];
        VectorXd b = VectorXd::Zero(3 * n);
        b[n + j] = sign;
        VectorXd col = VectorXd::Zero(N);
        col.head(3 * n) = (Ap * (h - s)).exp() * b;
        add(std::move(col), bound * h * kWeights[q], VectorXd::Zero(n));
      }
    }
  }
  // Output rows: e1, e2, u and a (a = v_k from the law, or a_prev).
  const int R = 4 * n;
  MatrixXd C = MatrixXd::Zero(R, N);
  C.topLeftCorner(3 * n, 3 * n).setIdentity();
  if (loop.delay) {
    C.block(3 * n, 6 * n, n, n).setIdentity();
  } else {
    const double c = wc == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
    MatrixXd K(n, 3 * n);  // v = B0⁻¹(Kp ε1 + Kd ε2 + c ε3) + inputs
    K << MatrixXd(g.Kp.asDiagonal()), MatrixXd(g.Kd.asDiagonal()), c * MatrixXd::Identity(n, n);
    C.block(3 * n, 3 * n, n, 3 * n) = B0i * K;
  }
  // Each held channel with a rate bound also gets the step route: with
  // x0 = (I - A)^{-1} b, limsup |y| <= |C x0 + D| wbar + sum_i |C A^i x0| dw (summation by
  // parts of the convolution; the first increment's share decays). Its column is appended.
  const int m = static_cast<int>(cols.size());
  const Eigen::PartialPivLU<MatrixXd> IminusA(MatrixXd::Identity(N, N) - A);
  std::vector<int> step_of(static_cast<std::size_t>(m), -1);
  int m_all = m;
  for (int k = 0; k < m; ++k)
    if (rate[static_cast<std::size_t>(k)] > 0.0) step_of[static_cast<std::size_t>(k)] = m_all++;
  VectorXd total = VectorXd::Zero(R);
  if (m > 0) {
    MatrixXd X(N, m_all);
    VectorXd wv(m);
    for (int k = 0; k < m; ++k) {
      X.col(k) = cols[static_cast<std::size_t>(k)];
      wv[k] = wbar[static_cast<std::size_t>(k)];
      if (step_of[static_cast<std::size_t>(k)] >= 0)
        X.col(step_of[static_cast<std::size_t>(k)]) = IminusA.solve(X.col(k));
    }
    const MatrixXd X0 = X;
    // The step route's x0 = (I − A)⁻¹b for every A of the box: (I − A)(x0 − x̂0) is the
    // computed residual (its rounding bounded) plus (A − A_mid)x̂0, and
    // ‖(I − A)⁻¹‖ ≤ Σ_k ‖A^k‖ ≤ S.
    VectorXd dev0 = VectorXd::Zero(m_all);
    const MatrixXd IA = MatrixXd::Identity(N, N) - A;
    for (int k = 0; k < m; ++k)
      if (step_of[static_cast<std::size_t>(k)] >= 0) {
        const int c = step_of[static_cast<std::size_t>(k)];
        const VectorXd res = X.col(k) - IA * X.col(c);
        const VectorXd r = res.cwiseAbs() * (1.0 + RoundingGamma(1.0)) +
                           RoundingGamma(N + 2.0) * (IA.cwiseAbs() * X.col(c).cwiseAbs() +
                                                     X.col(k).cwiseAbs()) +
                           Abox.rad * X.col(c).cwiseAbs();
        dev0[c] = powers->S * powers->Norm(r) * kRadiusInflation;
      }
    MatrixXd acc = MatrixXd::Zero(R, m_all), absX = MatrixXd::Zero(N, m_all);
    // Σ_j ‖X̂_j‖ per column: each step's deviation, (A − A_mid)X̂_j and the product's rounding,
    // is at most G‖X̂_j‖; carried by A's powers, Σ_k ‖X_k − X̂_k‖ ≤ S(dev0 + G Σ_j ‖X̂_j‖).
    VectorXd norm_sum = VectorXd::Zero(m_all);
    double peak = X.cwiseAbs().maxCoeff();
    out.converged = false;
    const long max_samples = std::min<long>(
        kMaxSamples, static_cast<long>(kMaxWork / (static_cast<double>(N + R) * N * m_all)));
    for (long k = 0; k < max_samples; ++k) {
      acc += (C * X).cwiseAbs();
      absX += X.cwiseAbs();
      for (int c = 0; c < m_all; ++c) norm_sum[c] += powers->Norm(X.col(c));
      X = A * X;
      const double now = X.cwiseAbs().maxCoeff();
      peak = std::max(peak, now);
      out.samples = k + 1;
      if (now < 1e-13 * peak && k > 10) {
        out.converged = true;
        break;
      }
    }
    if (out.converged) {
      // The rounding of the sums (K terms, and |C X̂| itself), every deviation seen by the
      // outputs ((|C|D)1 times the deviations), and the tail beyond the last sample:
      // Σ_{k≥K} ‖X_k‖ ≤ S(‖X̂_K‖ + ‖X_K − X̂_K‖).
      const double K = static_cast<double>(out.samples);
      const MatrixXd Ca = C.cwiseAbs();
      const VectorXd gain = powers->Gain(C);
      for (int c = 0; c < m_all; ++c) {
        const double deviation = powers->S * (dev0[c] + powers->G * norm_sum[c]);
        const double tail = powers->S * (powers->Norm(X.col(c)) + deviation);
        acc.col(c) = (acc.col(c) * (1.0 + RoundingGamma(K + 1.0)) +
                      RoundingGamma(N + 2.0) * (Ca * absX.col(c)) +
                      gain * ((deviation + tail) * (1.0 + RoundingGamma(4.0)))) *
                     kRadiusInflation;
      }
    }
    if (!out.converged) {
      out.note = "the l1 sums did not decay within " + std::to_string(max_samples) +
                 " samples (the loop's slowest mode is too slow for its sample rate): no bound";
      return out;
    }
    for (int k = 0; k < m; ++k) {
      const std::size_t ks = static_cast<std::size_t>(k);
      VectorXd fr = VectorXd::Zero(R);
      fr.tail(n) = feed[ks];
      VectorXd value = acc.col(k) * wv[k] + fr.cwiseAbs() * wv[k];
      if (step_of[ks] >= 0) {
        const int c = step_of[ks];
        const VectorXd s_inf = C * X0.col(c) + fr;
        const VectorXd s_abs = (s_inf.cwiseAbs() +
                                RoundingGamma(N + 2.0) * (C.cwiseAbs() * X0.col(c).cwiseAbs() +
                                                          fr.cwiseAbs()) +
                                powers->Gain(C) * dev0[c]) *
                               kRadiusInflation;
        const VectorXd step = s_abs * wv[k] + acc.col(c) * rate[ks];
        value = value.cwiseMin(step);
      }
      total += value;
    }
  } else {
    out.converged = true;
  }
  const VectorXd E1 = total.head(n), E2 = total.segment(n, n), U = total.segment(2 * n, n),
                 Aa = total.tail(n);
  out.at_samples_e1 = E1;
  out.peak_e1.resize(n);
  for (int i = 0; i < n; ++i) {
    double ub = 0.0;
    for (int j = 0; j < n; ++j) ub += std::abs(plant.B(i, j)) * std::max(U[j], Aa[j]);
    const double e2_sup = E2[i] + h * (in.xd2[i] + in.plant[i] + ub);
    out.peak_e1[i] = E1[i] + h * e2_sup;
  }
  out.note = "sampled loop (docs/theory.md §10): l1 sums over " + std::to_string(out.samples) +
             " samples plus the inter-sample excursion";
  return out;
}

}  // namespace adrcert
