#pragma once
/// @file work_budget.h
/// The largest problems each workflow accepts, with the reason: the work and memory of the
/// certificate search grow like n⁶ and n⁴ in the number of axes n (its Newton Hessian is
/// dense over the m = 13n² + n entries of P̄c, P̄o, each a 6n×6n matrix), those of the exact
/// analysis and the simulator like n³.

#include <string_view>

#include "adrcert/model/scenario.h"

namespace adrcert {

/// certify, bandwidth, region, crosscheck and tune (they search certificates): n ≤ 8 (the
/// whole block-diagonal certificate search took ~30 s at n = 6; coupled axes that split in
/// modal coordinates, docs/theory.md §7 and §11, take `bandwidth` under a second and
/// `certify` ~13 s at n = 8).
inline constexpr int kMaxAxesCertificate = 8;
/// simulate (and the exact analysis alone): n ≤ 32 (the closed loop is 6n×6n).
inline constexpr int kMaxAxesSimulation = 32;

/// @throws std::invalid_argument naming plant.B, the axis count and the command's limit
///         when scenario.n() exceeds `max_axes`.
void CheckAxisBudget(const Scenario& scenario, int max_axes, std::string_view command);

}  // namespace adrcert
