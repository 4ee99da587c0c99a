#pragma once
/// @file sampled_loop.h
/// The linear sampled-data loop of docs/theory.md §10 — what firmware runs, and what the
/// simulator's sampled mode runs (simulation.h): at t_k = k h the law uses the observer
/// state before its update, v_k = B0⁻¹(−Kp ẑ1 − Kd ẑ2 − w_c ẑ3) (h = h_u = q = 0, xd = 0);
/// the applied input a_k = v_k, or v_{k−1} with a one-sample delay, is held on [t_k, t_k+h);
/// the observer steps ẑ⁺ = Φ ẑ + Γy x1 + Γw B0 a (zero-order hold or forward Euler of
/// ẑ' = A_o ẑ + L y + e2 w per axis); the plant with its lag is discretized exactly with the
/// held input (Van Loan). The one-step map ξ⁺ = A_d ξ, ξ = [x1; x2; u; ẑ1; ẑ2; ẑ3] (6n) or
/// [… ; v_prev] (7n with the delay): the sampled loop is exactly stable iff ρ(A_d) < 1.

#include <Eigen/Core>
#include <string_view>

#include "adrcert/model/compensation.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/model/simulation_settings.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/taylor_box.h"
#include "adrcert/numerics/verified.h"

namespace adrcert {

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

/// A_d for the plant, physical gains and compensation (6n×6n, or 7n×7n with the delay), its
/// exponentials by BalancedExp (enclosed_exp.h): accurate, but without an error bound; for
/// scans and simulation.
/// @throws std::invalid_argument on inconsistent sizes or a period that is not > 0.
/// @throws std::domain_error when B_model cannot be inverted in double precision.
Eigen::MatrixXd SampledLoopMatrix(const Plant& plant, const PhysicalGains& gains,
                                  DisturbanceCompensation wc, const SampledLoop& loop);

/// A box of gains and periods around the given ones: every gain within gains ± gains_rad
/// (entrywise; gains_rad empty: the gains exactly) and every period within
/// period ± period_rad.
struct SampledLoopRange {
  PhysicalGains gains_rad;
  double period_rad = 0.0;  ///< in [0, period).
  /// Every lag T_i in [T_lo_i, T_hi_i] (empty: plant.T exactly), 0 ≤ T_lo ≤ T_hi; needs
  /// period_rad = 0. A lag range from 0 is enclosed by the lag map's closed form,
  /// e = e^{−h/T} ∈ [0, e^{−h/T_hi}] and its integrals (sampled_robust.h); one from T_lo > 0
  /// by EnclosedExp of the Van Loan matrix with the radius of 1/T.
  Eigen::VectorXd T_lo, T_hi;
  /// Every B̃ with |B̃ − plant.B| ≤ B_rad entrywise (empty: plant.B exactly; B_model stays
  /// the law's).
  Eigen::MatrixXd B_rad;
  /// A plant friction slope δ_i in [friction_lo_i, friction_hi_i] per axis, x2' = B u −
  /// diag(δ) x2 between samples (docs/theory.md §10, "The uncertain sampled loop"; empty or
  /// zero: none). The plant's rows then come from one Van Loan exponential of the whole plant
  /// (x1, x2, u and the held input) with the radii of B, 1/T and δ; needs lags > 0.
  Eigen::VectorXd friction_lo, friction_hi;
};

/// A_d in a box that contains the exact one-step map of the given plant and gains, of every
/// gain within GainsRadius of them (the rounding of ToPhysical and ToScaled), and of every
/// gain and period of `range`: the exponentials of each lag and observer axis by
/// EnclosedExp, the law's B0⁻¹ by EnclosedInverse, the products with their rounding
/// (enclosure.h). Every proof about the sampled loop (VerifySchur, the Stein certificate,
/// the covering of its stable sets) covers this box.
/// @throws as SampledLoopMatrix; std::overflow_error when the box is too wide for double.
EnclosedMatrix EnclosedSampledLoopMatrix(const Plant& plant, const PhysicalGains& gains,
                                         DisturbanceCompensation wc, const SampledLoop& loop,
                                         const SampledLoopRange& range = {});

/// A cell of one parameter of the sampled loop: x = center + t·half_width, t ∈ [−1, 1].
struct SampledCell {
  double center = 0.0;
  double half_width = 0.0;  ///< ≥ 0; 0: the point `center`, its rounding enclosed.
  /// Of the exponentials giving the model's value (SemigroupExp's exp(x0 Z)): double is
  /// about 30× faster and enough where the cell's own width dominates the radius.
  ExpPrecision value_precision = ExpPrecision::kQuad;
};

/// A_d as a Taylor model over a cell of ω (taylor_box.h): the gains of every ω in the cell by
/// eq:design:scaled_gains from the scaled gains' K̄ and κ (gains.omega is not used), exactly,
/// with no rounding of ToPhysical; the exponentials by SemigroupExp, after the similarity
/// that makes the observer's Van Loan matrix ω·S Z S⁻¹, S = diag(1, ω, ω², 1, ω²). Every A_d(ω) of the cell,
/// ω = center + t·half_width, lies in c0 + t c1 + t² c2.
/// @throws as EnclosedSampledLoopMatrix.
TaylorBox SampledLoopOmegaModel(const Plant& plant, const ScaledGains& gains,
                                DisturbanceCompensation wc, const SampledLoop& loop,
                                const SampledCell& omega);
/// The same over a cell of the period (loop.period is not used), for the gains within
/// GainsRadius.
TaylorBox SampledLoopPeriodModel(const Plant& plant, const PhysicalGains& gains,
                                 DisturbanceCompensation wc, const SampledLoop& loop,
                                 const SampledCell& period);

/// The name of the method behind the sampled verdicts (the discrete inertia theorem on the
/// enclosed A_d, docs/theory.md §10), reported as `decided_by`.
inline constexpr std::string_view kSteinMethod = "stein_inertia";

/// Exact stability of the sampled loop.
struct SampledStability {
  HurwitzVerdict::Decision verdict = HurwitzVerdict::Decision::kUndecided;  ///< VerifySchur
  double spectral_radius = 0.0;  ///< ρ of the enclosed A_d's midpoint (double estimate).
  [[nodiscard]] bool stable() const { return verdict == HurwitzVerdict::Decision::kStable; }
};
SampledStability AnalyzeSampledStability(const Plant& plant, const PhysicalGains& gains,
                                         DisturbanceCompensation wc, const SampledLoop& loop);

/// The smallest ωh the sampled ω scan starts at.
inline constexpr double kMinOmegaPeriod = 1e-6;

/// The ω where the sampled loop is stable, for the gains' κ and K̄ at a fixed period: a log
/// scan of ρ(A_d) (options.points_per_decade; an interval narrower than one scan step can
/// be missed, as for the continuous set) with each change bisected to
/// options.relative_tolerance, then every interval re-decided and its ends bracketed by
/// VerifySchur on the enclosed A_d, and their interiors proved by a covering
/// (Interval::interior = kInteriorByGuardian, from interior_from: below it, or where the
/// covering did not reach, the points between the ends are scanned only). The scan starts at max(options.lo, kMinOmegaPeriod / h): below ωh ≈ 1e-6
/// the observer's eigenvalues lie within rounding of 1 and nothing can be proved. No
/// interval is extended to ω → 0 (lo is that start when the first point is stable).
IntervalSet SampledStableOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                        DisturbanceCompensation wc, const SampledLoop& loop,
                                        const LogScanOptions& options);

/// The largest sample period h_max such that the loop is stable for every h in
/// [range_lo, h_max] (the scan below), ZOH or Euler observer, with or without the delay.
/// The end is proved (stable at h_max, unstable just above, each on its enclosed A_d), and
/// the periods between by a covering (interior_proved; per interval, Interval::interior).
struct SamplePeriodLimit {
  enum class Status {
    kFound,               ///< h_max proved: stable at h_max, unstable within the bracket above.
    kStableThroughout,    ///< stable up to range_hi (no limit found in the scanned range).
    kUnstableAtSmallest,  ///< unstable already at range_lo (the continuous loop is unstable).
    kUndecided,           ///< the verdicts near the limit could not be proved.
  };
  Status status = Status::kUndecided;
  double period = 0.0;    ///< h_max [s] (range_hi when stable throughout; 0 when none).
  /// Every period of [range_lo, h_max] is proved stable (the covering of the first
  /// interval, Interval::interior); otherwise only the end is, and the shorter periods are
  /// scanned.
  bool interior_proved = false;
  IntervalSet intervals;  ///< every stable h interval in the scanned range.
  double range_lo = 0.0, range_hi = 0.0;
};
/// "found", "stable_throughout_range", "unstable_at_smallest_period", "undecided".
std::string_view ToString(SamplePeriodLimit::Status s);
/// Scans h over [1e-4, 1e2]/r, r = max(K1, 1/min T) the loop's fastest rate, 40 points per
/// decade, ends bisected to 1e-8 relative and proved by VerifySchur.
SamplePeriodLimit MaxStableSamplePeriod(const Plant& plant, const PhysicalGains& gains,
                                        DisturbanceCompensation wc, ObserverDiscretization observer,
                                        bool delay);

/// A discrete Lyapunov certificate V(ξ) = ξᵀPξ of the sampled loop: P solves
/// A_dᵀPA_d − P = −I (SolveDiscreteLyapunov); certified when P ≻ 0 and P − A_dᵀPA_d ⪰ c I
/// with c > 0 are proved (verified.h), and then V(ξ_{k+1}) ≤ ρ_V² V(ξ_k) with
/// ρ_V² = 1 − c / λ_max(P) (λ_max bounded from above).
struct SteinCertificate {
  bool certified = false;
  /// Where P comes from: the Stein equation above, or (certify's sampled.stein_certificate,
  /// where it proves a larger margin) the decay-scaled SDP of the robust search on the one
  /// plant (sampled_robust_certificate.h); relative_residual is the Stein solve's either way.
  enum class Method { kSteinEquation, kDecaySdp };
  Method method = Method::kSteinEquation;
  Eigen::MatrixXd P;
  double decay_per_sample = 1.0;  ///< ρ_V < 1 when certified (1 otherwise).
  /// c / λ_max(P): V(ξ_{k+1}) ≤ (1 − margin) V(ξ_k), accurate where ρ_V rounds to 1.
  double margin = 0.0;
  double relative_residual = 0.0;
};
SteinCertificate SolveSteinCertificate(const Eigen::Ref<const Eigen::MatrixXd>& Ad);
/// The same, certified for every matrix of the box (the decrease P − ÃᵀPÃ ⪰ c I proved for
/// every Ã in it; P from the midpoint).
SteinCertificate SolveSteinCertificate(const EnclosedMatrix& Ad);

}  // namespace adrcert
