#pragma once
/// @file sampled_loop.h
/// The linear sampled-data loop of MATH.md §10 — what firmware runs, and what the
/// simulator's sampled mode runs (simulation.h): at t_k = k h the law uses the observer
/// state before its update, v_k = B0⁻¹(−Kp ẑ1 − Kd ẑ2 − w_c ẑ3) (h = h_u = q = 0, xd = 0);
/// the applied input a_k = v_k, or v_{k−1} with a one-sample delay, is held on [t_k, t_k+h);
/// the observer steps ẑ⁺ = Φ ẑ + Γy x1 + Γw B0 a (zero-order hold or forward Euler of
/// ẑ' = A_o ẑ + L y + e2 w per axis); the plant with its lag is discretized exactly with the
/// held input (Van Loan). The one-step map ξ⁺ = A_d ξ, ξ = [x1; x2; u; ẑ1; ẑ2; ẑ3] (6n) or
/// [… ; v_prev] (7n with the delay): the sampled loop is exactly stable iff ρ(A_d) < 1.

#include <Eigen/Core>

#include "adrcert/model/compensation.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/verified.h"

namespace adrcert {

/// How the observer is discretized.
enum class ObserverDiscretization {
  kZeroOrderHold,  ///< exact: exp([A_o L e2; 0 0 0]·h) (Van Loan's block form).
  kForwardEuler,   ///< Φ = I + h A_o, Γy = h L, Γw = h e2.
};

/// The sampling of the loop.
struct SampledLoop {
  double period = 1e-4;  ///< h [s], > 0.
  ObserverDiscretization observer = ObserverDiscretization::kZeroOrderHold;
  bool delay = false;  ///< one-sample computation delay of v.
};

/// One axis's discrete observer ẑ⁺ = Φ ẑ + Γy y + Γw w (w = (B0 a)_i + h_u,i).
struct DiscreteObserver {
  Eigen::Matrix3d Phi;
  Eigen::Vector3d Gy, Gw;
};

/// The discretization of ẑ' = A_o ẑ + L y + e2 w, A_o = [−K1 1 0; −K2 0 1; −K3 0 0],
/// L = (K1, K2, K3), e2 = (0, 1, 0), with y and w held over h.
DiscreteObserver DiscretizeObserver(double K1, double K2, double K3, double h,
                                    ObserverDiscretization method);

/// A_d for the plant, physical gains and compensation (6n×6n, or 7n×7n with the delay).
/// @throws std::invalid_argument on inconsistent sizes or a period that is not > 0.
Eigen::MatrixXd SampledLoopMatrix(const Plant& plant, const PhysicalGains& gains,
                                  DisturbanceCompensation wc, const SampledLoop& loop);

/// Exact stability of the sampled loop.
struct SampledStability {
  HurwitzVerdict::Decision verdict = HurwitzVerdict::Decision::kUndecided;  ///< VerifySchur
  double spectral_radius = 0.0;  ///< ρ(A_d), double-precision estimate.
  [[nodiscard]] bool stable() const { return verdict == HurwitzVerdict::Decision::kStable; }
};
SampledStability AnalyzeSampledStability(const Plant& plant, const PhysicalGains& gains,
                                         DisturbanceCompensation wc, const SampledLoop& loop);

/// A discrete Lyapunov certificate V(ξ) = ξᵀPξ of the sampled loop: P solves
/// A_dᵀPA_d − P = −I (SolveDiscreteLyapunov); certified when P ≻ 0 and P − A_dᵀPA_d ⪰ c I
/// with c > 0 are proved (verified.h), and then V(ξ_{k+1}) ≤ ρ_V² V(ξ_k) with
/// ρ_V² = 1 − c / λ_max(P) (λ_max bounded from above).
struct SteinCertificate {
  bool certified = false;
  Eigen::MatrixXd P;
  double decay_per_sample = 1.0;  ///< ρ_V < 1 when certified (1 otherwise).
  double relative_residual = 0.0;
};
SteinCertificate SolveSteinCertificate(const Eigen::Ref<const Eigen::MatrixXd>& Ad);

}  // namespace adrcert
