#pragma once
/// @file numerical_warnings.h
/// Inputs that validation accepts but whose verdicts the numerics may not resolve: gain
/// polynomials close to the Hurwitz boundary and ill-conditioned input matrices. The
/// workflows report these as warnings (the verified decisions then say "undecided" rather
/// than guess).

#include <string>
#include <vector>

#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert {

/// Relative Hurwitz margin below which a gain polynomial is reported: (K̄1K̄2 − K̄3)/(K̄1K̄2)
/// for the observer, the damping K̄d/(2√K̄p) for the controller.
inline constexpr double kHurwitzMarginWarning = 1e-6;
/// Condition number of B or B_model above which it is reported.
inline constexpr double kConditionWarning = 1e6;

/// One message per finding, each naming the field and the value:
/// "gains.observer[0]: Hurwitz margin (K1*K2 - K3)/(K1*K2) = 3e-09 below 1e-06: …".
std::vector<std::string> NumericalWarnings(const Plant& plant, const ScaledGains& gains);

}  // namespace adrcert
