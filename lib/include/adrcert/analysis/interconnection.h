#pragma once
/// @file interconnection.h
/// The closed loop in original coordinates s = [x1; x2; u; ẑ1; ẑ2; ẑ3] (docs/theory.md §3):
/// xd = 0, h = q = h_u = 0, v = B0⁻¹(−Kp ẑ1 − Kd ẑ2 − c ẑ3), c = 1 (w_c = ẑ3) or 0.
/// Plant gain B, observer input term B0 v. Its eigenvalues are the closed-loop poles for
/// either w_c mode and for B0 ≠ B; for w_c on and B0 = B it is similar to A of §2.

#include <Eigen/Core>

#include "adrcert/model/compensation.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/enclosure.h"

namespace adrcert {

/// The 6n×6n matrix M with s' = M s.
/// @throws std::invalid_argument on size mismatch between plant and gains.
Eigen::MatrixXd InterconnectionMatrix(const Plant& plant, const PhysicalGains& gains,
                                      DisturbanceCompensation wc);

/// The reduced (T → 0, u ≡ v) 5n×5n loop on [x1; x2; ẑ1; ẑ2; ẑ3]. The time scaling of
/// docs/theory.md §3 gives spec M(ω, T) = ω · spec M(1, ωT); as ωT → 0 the spectrum tends to
/// ω · spec(reduced) ∪ {−1/T}, so the stable ω set reaches down to 0 iff this is Hurwitz.
Eigen::MatrixXd ReducedInterconnectionMatrix(const Plant& plant, const PhysicalGains& gains,
                                             DisturbanceCompensation wc);

/// The same matrices in a box that contains the exact ones for the given plant and gains
/// (the assembly's rounding enclosed: B0⁻¹ by EnclosedInverse, T⁻¹ within one rounding, the
/// products and sums with theirs; the observer's B0·v term is B0·B0⁻¹K = K exactly). Every
/// proof about the continuous loop (VerifyHurwitz) covers this box. Empty (0×0) where B0
/// cannot be inverted in double precision.
EnclosedMatrix EnclosedInterconnectionMatrix(const Plant& plant, const PhysicalGains& gains,
                                             DisturbanceCompensation wc);
EnclosedMatrix EnclosedReducedInterconnectionMatrix(const Plant& plant, const PhysicalGains& gains,
                                                    DisturbanceCompensation wc);

}  // namespace adrcert
