#pragma once
/// @file sampled_value_bound.h
/// The value-bounded tight bound of docs/theory.md §12 for the sampled loop of §10. In
/// reference-shifted coordinates z = [e1; e2; u; ε1; ε2; ε3; (a_prev)] at t_k (e = xd − x,
/// ε = [xd; xd'; 0] − ẑ) the one-step map is z⁺ = S A_d S z + inputs, S = diag(−I, −I, I,
/// −I, −I, −I, I), A_d of sampled_loop.h. The inputs, each with a sup bound:
///   - held over the sample: xd''_k (feedforward), h_u,k, the encoder's rounding
///     (|y − x1| ≤ step/2), and the observer's reference residual
///     ρ_k = r_{k+1} − Φ r_k − Γy xd_k − Γw xd''_k per component (r = [xd; xd'; 0] obeys the
///     continuous observer model exactly, so ρ_k comes only from holding y and w:
///     |ρ| ≤ ∫₀ʰ |e^{A_o(h−s)}L| s ds·|xd'|∞ + ∫₀ʰ |e^{A_o(h−s)}e2| s ds·|xd'''|∞ for the ZOH
///     observer, (h²/2·|xd''|∞, h²/2·|xd'''|∞, 0) for Euler);
///   - continuous within the sample: d = h + q and xd''(t) − xd''_k (≤ h·|xd'''|∞), both
///     entering e2' = xd'' − B u − d.
/// At the samples |y_k| ≤ Σ_j ‖g_j‖ℓ1 w̄_j for y ∈ {e1, e2, u, a}, or for a held channel with
/// a rate bound |w_{k+1} − w_k| ≤ Δ̄ the step route |s_∞| w̄ + Σ_i |s_i − s_∞| Δ̄ (s the step
/// response) where smaller (the reference's slowly varying terms); continuous channels by
/// 6-point Gauss–Legendre quadrature over each sample. Between samples (the plant's
/// excursion): |e2(t)| ≤ |e2_k| + h(|xd''| + |d| + Σ_j |B_ij| max(|u_j,k|, |a_j,k|)) (u_j
/// moves monotonically toward the held a_j) and |e1(t)| ≤ |e1_k| + h·sup|e2|.
/// The ℓ1 sums run on the midpoint of the enclosed A_d (EnclosedSampledLoopMatrix) and hold
/// for every matrix of its box: with S ≥ Σ_k ‖A^k‖ over the box (balanced ∞-norm), each
/// sample's deviation (the box's radius and the product's rounding), the sums' rounding and
/// the tail after the last sample are added to them.

#include <Eigen/Core>
#include <string>

#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/model/compensation.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert {

/// Sup bounds per axis (zero: the channel is absent).
struct SampledValueInputs {
  Eigen::VectorXd xd1, xd2, xd3;  ///< |xd'|, |xd''|, |xd'''|.
  Eigen::VectorXd plant;          ///< |h + q| (fc + q̄).
  Eigen::VectorXd compensation;   ///< |h_u|.
  /// |dh_u/dt| where known (reference-based h_u: fc·ft·|xd''|), else 0: the held h_u
  /// channel then also takes the step route.
  Eigen::VectorXd compensation_rate;
  double encoder_step = 0.0;  ///< 2π/2^bits (rounding error ≤ step/2); 0: exact.
};

struct SampledValueBound {
  bool stable = false;            ///< ρ(A_d) < 1 proved (VerifySchur); else nothing is set.
  bool converged = false;         ///< the ℓ1 sums reached 1e-13 of their peak within 4e6 samples.
  Eigen::VectorXd peak_e1;        ///< per axis, with the inter-sample excursion.
  Eigen::VectorXd at_samples_e1;  ///< per axis, at the sample instants only.
  long samples = 0;               ///< length of the ℓ1 sums.
  std::string note;
};

/// @throws std::invalid_argument on inconsistent sizes or negative bounds.
SampledValueBound ComputeSampledValueBound(const Plant& plant, const PhysicalGains& gains,
                                           DisturbanceCompensation wc, const SampledLoop& loop,
                                           const SampledValueInputs& in);

}  // namespace adrcert
