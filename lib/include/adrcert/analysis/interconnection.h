#pragma once
/// @file interconnection.h
/// The closed loop in original coordinates s = [x1; x2; u; ẑ1; ẑ2; ẑ3] (MATH.md §3):
/// xd = 0, h = q = h_u = 0, v = B0⁻¹(−Kp ẑ1 − Kd ẑ2 − c ẑ3), c = 1 (w_c = ẑ3) or 0.
/// Plant gain B, observer input term B0 v. Its eigenvalues are the closed-loop poles for
/// either w_c mode and for B0 ≠ B; for w_c on and B0 = B it is similar to A of §2.

#include <Eigen/Core>

#include "adrcert/model/compensation.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert {

/// The 6n×6n matrix M with s' = M s.
/// @throws std::invalid_argument on size mismatch between plant and gains.
Eigen::MatrixXd InterconnectionMatrix(const Plant& plant, const PhysicalGains& gains,
                                      DisturbanceCompensation wc);

/// The reduced (T → 0, u ≡ v) 5n×5n loop on [x1; x2; ẑ1; ẑ2; ẑ3]. The time scaling of
/// MATH.md §3 gives spec M(ω, T) = ω · spec M(1, ωT); as ωT → 0 the spectrum tends to
/// ω · spec(reduced) ∪ {−1/T}, so the stable ω set reaches down to 0 iff this is Hurwitz.
Eigen::MatrixXd ReducedInterconnectionMatrix(const Plant& plant, const PhysicalGains& gains,
                                             DisturbanceCompensation wc);

}  // namespace adrcert
