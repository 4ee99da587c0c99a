#pragma once
/// @file peak_bound.h
/// The tight worst-case bound of docs/theory.md §8 (last paragraph): for the linear error system
/// ζ' = Aζ + G w of §2 with inputs w = [xd''' ; z3'] (ũ and z̃3 channels), the peak of
/// e1_i over all inputs with |w_j(t)| ≤ w̄_j is Σ_j ‖g_ij‖₁ w̄_j, g_ij the impulse response
/// from w_j to e1_i. Exact for that input class (the bang-bang input sign(g_ij(T − t))
/// attains it as T → ∞). With state-dependent z3' and h_u' a small-gain step extends it
/// when the loop gain is below one.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "adrcert/analysis/lyapunov_bounds.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert {

/// L1 norms ∫₀^∞ |e_kᵀ e^{At} G e_j| dt for all outputs k and inputs j, computed by
/// integrating X' = AX, s' = |X| with Odeint's adaptive Dormand–Prince 5(4) (rtol 1e-10)
/// until ‖X(t)‖ has decayed below 1e-12 of its peak: relative accuracy ~1e-7 on the
/// integrals, the tail beyond the horizon below 1e-10 of the total.
struct ImpulseL1 {
  bool stable = false;  ///< A proved Hurwitz (VerifyHurwitz; else the norms are not computed).
  /// The integration reached its horizon (false after its step cap — 4e6 steps up to a
  /// 24×24 A with 8 inputs, fewer beyond, steps × rows(A)² × cols(G) ≤ 4e6·24²·8 —:
  /// norms not set).
  bool converged = false;
  /// "dopri5", or "exponential" (exact e^{Ah} steps on a doubling grid, Simpson on |X|)
  /// for stiff A (fastest decay rate > 1e4·|α|) or when Dormand–Prince needs over 4e6 steps.
  std::string method;
  Eigen::MatrixXd norms;  ///< outputs × inputs (6n × 2n for the error dynamics of §2).
  double horizon = 0.0;   ///< integration end time [s].
  int steps = 0;
  /// Sign changes of the impulse responses of the e1 outputs (axis i, input j), for the
  /// worst-case input: crossings[i * 2n + j].
  std::vector<std::vector<double>> crossings;
  std::vector<std::vector<double>> initial_sign;  ///< sign of g_ij at t = 0+, [i][j].
};

/// A of docs/theory.md §2 and the input matrix G (ũ rows: B⁻¹ for xd''', z̃3 rows: I for z3').
Eigen::MatrixXd PeakInputMatrix(const Plant& plant);
/// kAuto: "exponential" when stiff (fastest decay rate > 1e4·|α|), else "dopri5".
enum class L1Method { kAuto, kDopri5, kExponential };
ImpulseL1 ComputeImpulseL1(const Plant& plant, const PhysicalGains& gains,
                           L1Method method = L1Method::kAuto);
/// The same for any x' = Ax + Gw: norms is rows(A) × cols(G); the first n outputs are the
/// "e1" rows whose sign changes are recorded (for the worst-case input).
/// @throws std::invalid_argument on inconsistent sizes.
ImpulseL1 ComputeImpulseL1(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, int n,
                           L1Method method = L1Method::kAuto);

struct PeakBound {
  enum class Status {
    kExact,          ///< exogenous inputs (h ≡ 0, q = q(t)): the bound is tight.
    kSmallGain,      ///< state-dependent terms, closed by a small-gain step (gain < 1).
    kNotApplicable,  ///< unstable loop, or small-gain loop gain ≥ 1.
    /// The minimum over the routes of docs/theory.md §12 (value-bounded inputs, δ-split) and the
    /// above; `routes` names the one each axis took.
    kValueBounded,
  };
  Status status = Status::kNotApplicable;
  Eigen::VectorXd peak_e1;  ///< per axis (when applicable).
  double loop_gain = 0.0;   ///< small-gain loop gain (0 for exogenous inputs).
  /// Per axis, the route of the reported bound: "derivative" (this file's), "value" or
  /// "delta_split" (value_bound.h). Empty when not applicable.
  std::vector<std::string> routes;
  std::string note;
  ImpulseL1 l1;
};
/// "exact", "small_gain", "not_applicable", "value_bounded".
std::string_view ToString(PeakBound::Status s);

/// The tight peak bound on |e1_i| (limsup over t) for the bounds `in` (per-axis xd3,
/// z3rate; the state-dependent Lipschitz constants of docs/theory.md §8 in unscaled ζ).
PeakBound ComputePeakBound(const Plant& plant, const ScaledGains& gains, const BoundInputs& in);

/// Drives the linear error loop from rest with the bang-bang input w_j(t) = w̄_j ·
/// sign(g_ij(T − t)) on [0, T], T = the L1 horizon, and returns e1_i(T) (an independent
/// Odeint integration; equals the tight bound up to the tail beyond T).
double WorstCasePeak(const Plant& plant, const PhysicalGains& gains, const ImpulseL1& l1,
                     const Eigen::VectorXd& input_bounds, int axis);
/// The same for any x' = Ax + Gw and its ImpulseL1 (output `axis` among its first n rows).
double WorstCasePeak(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const ImpulseL1& l1,
                     const Eigen::VectorXd& input_bounds, int axis);

}  // namespace adrcert
