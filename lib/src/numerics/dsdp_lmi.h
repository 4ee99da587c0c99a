#pragma once
// Internal: affine LMI problems solved by DSDP 5.8 (Benson & Ye, "DSDP5: Software for
// semidefinite programming", ACM TOMS 34(3), 2008; Debian libdsdp-dev), a dual-scaling
// interior-point method. The problem
//   maximize cᵀy  subject to  F_b(y) = F_b0 + Σ_k y_k F_bk ⪰ 0  (every block b)
// is DSDP's dual form max bᵀy s.t. C − Σ y_k A_k ⪰ 0 with b = c, C = F_b0, A_k = −F_bk.
// The answer is a candidate for the caller to re-verify, never a certificate by itself.
// Not installed.

#include <Eigen/Core>
#include <string>

#include "lmi_barrier.h"

namespace adrcert::internal {

struct DsdpSolution {
  bool converged = false;  ///< DSDP stopped with DSDP_CONVERGED and both problems feasible.
  Eigen::VectorXd y;       ///< the dual (LMI) variables; empty if DSDP failed outright.
  double objective = 0.0;  ///< cᵀy.
  int iterations = 0;
  std::string reason;  ///< DSDP's termination reason, for notes.
};

/// Whether DSDP was found at configure and linked (else MaximizeLmiDsdp says so in `reason`).
bool DsdpAvailable();

/// @param gap_tolerance DSDP's relative duality-gap tolerance.
DsdpSolution MaximizeLmiDsdp(const LmiProblem& problem, double gap_tolerance = 1e-7,
                             int max_iterations = 200);

}  // namespace adrcert::internal
