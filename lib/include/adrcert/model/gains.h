#pragma once
/// @file gains.h
/// Observer and controller gains in the paper's two forms: scaled (bandwidth ω, relative
/// controller bandwidth κ, scaled gains K̄) and physical (Table 2 style Kp, Kd, K1..K3).
/// Conversion: (eq:design:scaled_gains), docs/theory.md §4.

#include <Eigen/Core>

namespace adrcert {

/// Scaled (bandwidth) parametrization. Every vector has one entry per axis.
/// Kp = K̄p(κω)², Kd = K̄d κω, K1 = K̄1 ω, K2 = K̄2 ω², K3 = K̄3 ω³ (eq:design:scaled_gains).
struct ScaledGains {
  double omega = 1.0;          ///< observer bandwidth ω > 0 [rad/s].
  double kappa = 1.0;          ///< controller bandwidth relative to ω, κ > 0.
  Eigen::VectorXd k1, k2, k3;  ///< K̄1, K̄2, K̄3 (observer polynomial s³+K̄1s²+K̄2s+K̄3).
  Eigen::VectorXd kp, kd;      ///< K̄p, K̄d (controller polynomial s²+K̄ds+K̄p).

  [[nodiscard]] int n() const { return static_cast<int>(k1.size()); }
};

/// Physical gains, one entry per axis (diagonal matrices of the paper).
struct PhysicalGains {
  Eigen::VectorXd Kp, Kd, K1, K2, K3;
  [[nodiscard]] int n() const { return static_cast<int>(Kp.size()); }
};

/// The paper's bandwidth tuning (Table 1): K̄o = (3, 3, 1) puts the observer poles at −ω
/// (triple), K̄c = (1, 2) the controller poles at −κω (double).
ScaledGains BandwidthGains(int n, double omega, double kappa);

/// Physical gains from scaled ones (eq:design:scaled_gains).
PhysicalGains ToPhysical(const ScaledGains& g);

/// The radius within which the analyses know physical gains: ToPhysical's products (at
/// most three roundings an entry) and, for gains a scenario gives in physical form, the
/// ToScaled quotients before them (three more): γ_6·|g| entrywise (γ_k = 2ku/(1 − ku)).
/// The proofs cover every gain within it, so they hold for the file's numbers and for the
/// exact products of the scaled gains alike.
PhysicalGains GainsRadius(const PhysicalGains& g);

/// The gains of axis i alone (n = 1).
PhysicalGains AxisGains(const PhysicalGains& g, int i);

/// Scaled gains from physical ones for a chosen (ω, κ). Any ω, κ > 0 give an exact
/// representation of the same loop; only the scaled coordinates (and so the paper's
/// Q̄ = I certificate and the printed bounds) depend on the choice.
/// @throws std::invalid_argument when ω or κ is not a positive finite number.
ScaledGains ToScaled(const PhysicalGains& g, double omega, double kappa);

/// The default choice of scaling for physical gains: ω = max_i K1_i / 3 and
/// κ = max_i (Kd_i / 2) / ω, so that an axis tuned in bandwidth form (K̄1 = 3, K̄d = 2)
/// maps back exactly to its bandwidths.
struct ScalingChoice {
  double omega;
  double kappa;
};
ScalingChoice DefaultScaling(const PhysicalGains& g);

/// Checks sizes (all vectors of length n), finiteness, ω, κ > 0 and that every axis's
/// observer polynomial s³ + K̄1 s² + K̄2 s + K̄3 and controller polynomial s² + K̄d s + K̄p
/// is Hurwitz (Routh: all coefficients > 0 and K̄1 K̄2 > K̄3); then the valid ranges of
/// model/valid_ranges.h: ω in kOmega, κ in kKappa, scaled gains in kScaledGain (so every
/// physical gain is a normal double far from overflow), physical gains in kPhysicalGain.
/// @param field prefix used in messages, e.g. "gains".
/// @throws std::invalid_argument naming the field, the value and what was expected.
void ValidateGains(const ScaledGains& g, int n, const char* field = "gains");
void ValidateGains(const PhysicalGains& g, int n, const char* field = "gains");

}  // namespace adrcert
