#pragma once
/// @file compensation.h
/// The control law's compensation terms (eq:general:control law), (eq:general:known dynamics
/// compensation): whether the disturbance estimate ẑ3 is used (w_c) and which model h_u of
/// the known dynamics is subtracted.

#include <Eigen/Core>
#include <string_view>

namespace adrcert {

/// Which disturbance-compensation term the control law uses (eq:general:control law).
enum class DisturbanceCompensation {
  kObserver,  ///< w_c = ẑ3 (ADRC).
  kOff,       ///< w_c = 0 (PD law on the observer's state estimate).
};
/// "observer" / "off".
std::string_view ToString(DisturbanceCompensation wc);

/// The compensation h_u of the known dynamics (eq:general:known dynamics compensation).
enum class HuDesign {
  kNone,       ///< h_u = 0.
  kReference,  ///< h_u = −fc·tanh(ft·xd')  (the paper's h2, friction's sign: docs/theory.md §9).
  kEstimate,   ///< h_u = −fc·tanh(ft·ẑ2)   (the paper's h1).
};
/// The scenario file's names: "none", "reference", "estimate".
std::string_view ToString(HuDesign h);

struct Compensation {
  DisturbanceCompensation w_c = DisturbanceCompensation::kObserver;  ///< "w_c": true.
  HuDesign h_u = HuDesign::kNone;                                    ///< "h_u": "none".
  Eigen::VectorXd fc;  ///< per axis; default: disturbance.friction.fc (else zeros).
  double ft = 0.0;     ///< default: disturbance.friction.ft (else 0).
};

}  // namespace adrcert
