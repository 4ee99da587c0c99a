#pragma once
// Internal: robust analyses without their argument checks, for the analysis layer's own
// nested calls (robust_certificate.cc, robust_certified_edge.cc, robust_cover.cc: a box's
// sub-cells, a scan's points), whose public entry has checked the box, the gains and the
// options once. Not installed.

#include <string>

#include "adrcert/analysis/robust_certificate.h"
#include "adrcert/analysis/robust_certified_edge.h"

namespace adrcert::internal {

bool RobustOneSdpAppliesUnchecked(const RobustBox& box, std::string* why = nullptr);
bool RobustOneSdpAppliesUnchecked(const RobustBox& box, const ScaledGains& gains,
                                  std::string* why = nullptr);
RobustEdge RobustCertifiedEdgeUnchecked(const RobustBox& box, const ScaledGains& gains,
                                        double omega_hi, double omega_ref, double margin,
                                        RobustEdgeMethod method = RobustEdgeMethod::kAuto);

RobustCertificate SearchRobustCertificateUnchecked(const RobustBox& box, const PhysicalGains& gains,
                                                   const RobustCertificateOptions& options);

}  // namespace adrcert::internal
