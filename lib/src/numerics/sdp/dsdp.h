#pragma once
// Internal: the SDP layer's second solver (sdp.h), DSDP 5.8 (Benson & Ye, "DSDP5: Software
// for semidefinite programming", ACM TOMS 34(3), 2008; Debian libdsdp-dev), a dual-scaling
// interior-point method — optional, found at configure; without it every solve ends
// kNotAvailable. The problem minimize cᵀy subject to F_b(y) = F_b0 + Σ_k y_k F_bk ⪰ 0 is
// DSDP's dual form max bᵀy s.t. C − Σ y_k A_k ⪰ 0 with b = −c, C = F_b0, A_k = −F_bk. The
// answer is a candidate for the caller to re-verify, never a certificate by itself.
// Not installed.

#include <Eigen/Core>
#include <string_view>

#include "sdp.h"

namespace adrcert::internal {

/// Whether DSDP was found at configure and linked.
bool DsdpAvailable();

/// DSDP through the SdpSolver interface: SdpOptions::relative_gap is DSDP's relative
/// duality-gap tolerance and max_iterations its iteration limit; y0 and the barrier-only
/// options are not used (DSDP starts from its own point). Converged means DSDP_CONVERGED with
/// both problems feasible; gap_bound is then relative_gap·max(1, |cᵀy|).
class DsdpSdpSolver final : public SdpSolver {
 public:
  SdpSummary Solve(const SdpProblem& problem, const Eigen::VectorXd& y0,
                   const SdpOptions& options) override;
  [[nodiscard]] std::string_view name() const override { return "dsdp"; }
};

}  // namespace adrcert::internal
