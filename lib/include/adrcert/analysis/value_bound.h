#pragma once
/// @file value_bound.h
/// Tight error bounds from value-bounded inputs (docs/theory.md §12). The loop in reference-shifted
/// original coordinates ξ = [e1; e2; ε1; ε2; ẑ3; u] (e = xd − x, ε1,2 = xd, xd' − ẑ1,2) is
/// linear and driven by three exogenous channels, whatever h, q and h_u depend on:
///
///     e1' = e2                    ε1' = K1(e1 − ε1) + ε2          ẑ3' = K3(ε1 − e1)
///     e2' = −B u + xd'' − d       ε2' = K2(e1 − ε1) − Kp ε1 − Kd ε2 − (1 − c) ẑ3
///     u'  = T⁻¹(B0⁻¹(Kp ε1 + Kd ε2 − c ẑ3 + xd'' − h_u) − u),      d = h + q,
///
/// c = 1 (w_c = ẑ3) or 0. So |e1_i| ≤ Σ_j ‖g_{e1_i←w_j}‖₁ ‖w_j‖∞ for |h| ≤ fc and |q| ≤ q̄
/// however steep h is; B0 ≠ B and w_c off are covered (the matrix is an affine change of the
/// coordinates of docs/theory.md §3). The δ-split writes Coulomb friction as h(x2) = h(xd') + δ(t)e2
/// with δ ∈ [0, fc·ft] (a damping of e2): then only h(xd') is exogenous, and the
/// time-varying δ is covered by one quadratic V at the slope vertices (invariant ellipsoid,
/// the *-norm LMI of docs/theory.md §11).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adrcert/analysis/peak_bound.h"
#include "adrcert/model/compensation.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert {

/// The channels of the exogenous-input loop, in the column order of ExogenousLoop::G.
enum class ExogenousChannel {
  kFeedforward,   ///< xd'': +I on e2', T⁻¹B0⁻¹ on u' (the reference's feedforward path).
  kPlant,         ///< d = h + q at the plant: −I on e2'.
  kCompensation,  ///< h_u: −T⁻¹B0⁻¹ on u'.
};

struct ExogenousLoop {
  int n = 0;
  Eigen::MatrixXd A;  ///< 6n × 6n (δ = 0).
  Eigen::MatrixXd G;  ///< 6n × 3n: columns [feedforward | plant | compensation], n each.
};
/// @throws std::invalid_argument on size mismatch between plant and gains.
ExogenousLoop MakeExogenousLoop(const Plant& plant, const PhysicalGains& gains,
                                DisturbanceCompensation wc);

/// Sup bounds of the exogenous signals, per axis (zero: the channel is absent).
struct ValueBoundInputs {
  Eigen::VectorXd feedforward;   ///< |xd''_i|.
  Eigen::VectorXd plant;         ///< |h_i + q_i| (fc_i + q̄_i).
  Eigen::VectorXd compensation;  ///< |h_u,i|.
  /// Rate bounds for the step route (|C A⁻¹b|·w̄ + ‖C e^{At}A⁻¹b‖₁·ẇ̄, taken per column where
  /// smaller); empty: none. |xd'''| for the feedforward, fc·ft·|xd''| for h_u = "reference".
  Eigen::VectorXd feedforward_rate, compensation_rate;
  /// Derivative route for the reference (docs/theory.md §8; valid for w_c = ẑ3, B0 = B): the
  /// L1 norms n × n of the error dynamics from xd'''_j to e1_i, times |xd'''_j| =
  /// feedforward_rate. Empty: none.
  Eigen::MatrixXd reference_l1;
  /// δ-split (plant friction h = −fc·tanh(ft·x2)): slope bounds fc_i·ft per axis (empty:
  /// no split) and the channel bounds after the split: h(xd') merged into the feedforward
  /// channel when h_u is the plant's own friction at xd' (h_u = h(xd') exactly).
  Eigen::VectorXd slope;
  Eigen::VectorXd split_feedforward, split_plant, split_compensation;
};

/// The invariant-ellipsoid bound of the δ-split, re-verified (docs/theory.md §11–§12).
struct EllipsoidBound {
  enum class Status {
    kVerified,    ///< the LMI holds at every slope vertex, proved by Cholesky with margin.
    kNotFound,    ///< no strictly feasible point (no common V at the vertices).
    kUnverified,  ///< the solver's point failed the independent check: not reported.
    kNotApplicable,
  };
  Status status = Status::kNotApplicable;
  /// Per axis (kVerified only); +inf for an axis of decoupled axes whose own LMI failed.
  Eigen::VectorXd peak_e1;
  Eigen::VectorXd alpha;  ///< per axis: the decay rate α of the ellipsoid used [1/s].
  int vertices = 0;
  int newton_steps = 0;
  std::string note;
};
/// "verified", "not_found", "unverified", "not_applicable".
std::string_view ToString(EllipsoidBound::Status s);

struct ValueBoundedPeak {
  bool stable = false;       ///< the exogenous loop proved Hurwitz (else nothing is set).
  ImpulseL1 l1;              ///< of (A, [G, A⁻¹G]): norms 6n × 6n.
  Eigen::VectorXd value_e1;  ///< Σ_j ‖g‖₁‖w_j‖∞ per axis, reference by the smaller route.
  /// Per axis: "value" (xd'' bound), "step" (xd'' and xd''' through the step response) or
  /// "derivative" (xd''' through the error dynamics of §8) for the reference part.
  std::vector<std::string> reference_route;
  EllipsoidBound split;  ///< the δ-split (kNotApplicable without friction slopes).
};

/// The value route and, where `in.slope` is set, the δ-split.
ValueBoundedPeak ComputeValueBoundedPeak(const Plant& plant, const PhysicalGains& gains,
                                         DisturbanceCompensation wc, const ValueBoundInputs& in);

/// The invariant-ellipsoid peak bound for x' = A(θ)x + Gw with A(θ) in the convex hull of
/// `vertices` and |w_j| ≤ wbar_j, for the outputs rows of C (one LMI per row, the decay
/// rate α searched on a log grid): limsup |c x| ≤ √(c Q cᵀ) when
/// [A_v Q + Q A_vᵀ + αQ, G̃; G̃ᵀ, −diag μ] ≺ 0 at every vertex, Σμ ≤ α, G̃ = G diag(w̄).
EllipsoidBound EllipsoidPeakBound(const std::vector<Eigen::MatrixXd>& vertices,
                                  const Eigen::MatrixXd& G, const Eigen::VectorXd& wbar,
                                  const Eigen::MatrixXd& C);

}  // namespace adrcert
