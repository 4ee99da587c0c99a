#pragma once
/// @file work_budget.h
/// The largest problems each workflow accepts (and beyond which certify and bandwidth run
/// under a time budget), with the reason: the work and memory of the
/// certificate search grow like n⁶ and n⁴ in the number of axes n (its Newton Hessian is
/// dense over the m = (13n² + 5n)/2 entries of P̄c, P̄o, each a 6n×6n matrix), those of the exact
/// analysis and the simulator like n³.

#include <string_view>

#include "adrcert/model/scenario.h"
#include "adrcert/numerics/run_control.h"

namespace adrcert {

/// certify, bandwidth, region, crosscheck and tune (they search certificates) answer n ≤ 8
/// whole and run under a budget beyond (the whole block-diagonal certificate search takes
/// ~0.7 s at n = 6 with different gains per axis, the robust certified set's bisection ~17 s;
/// coupled axes that split in modal coordinates, docs/theory.md §7 and §11, take `bandwidth`
/// under a second and `certify` ~12 s at n = 8).
inline constexpr int kMaxAxesCertificate = 8;
/// simulate (and the exact analysis alone): n ≤ 32 (the closed loop is 6n×6n).
inline constexpr int kMaxAxesSimulation = 32;
/// the certificate commands beyond kMaxAxesCertificate axes: up to 16 they run under a time
/// budget and return what they computed, labelled (at n = 16 the whole certificate search's
/// Newton Hessian is 1704 × 1704, factored at each step, and its basis holds 2 × 1704
/// matrices of 96 × 96: ~0.3 GB).
inline constexpr int kMaxAxesBudgeted = 16;
/// The budget [s] of the certificate commands beyond kMaxAxesCertificate axes when the caller
/// gives none (a smaller one given is kept).
inline constexpr double kDefaultSecondsBeyondAxes = 120.0;

/// @throws std::invalid_argument naming plant.B, the axis count and the command's limit
///         when scenario.n() exceeds `max_axes`.
void CheckAxisBudget(const Scenario& scenario, int max_axes, std::string_view command);

/// The run control of a certificate command on `scenario`: `control` itself up to
/// kMaxAxesCertificate axes; beyond, up to kMaxAxesBudgeted, with max_seconds =
/// kDefaultSecondsBeyondAxes where `control` has no budget (*defaulted set true then).
/// @throws std::invalid_argument as CheckAxisBudget beyond kMaxAxesBudgeted axes.
RunControl StagedRunControl(const Scenario& scenario, const RunControl& control,
                            std::string_view command, bool* defaulted);

}  // namespace adrcert
