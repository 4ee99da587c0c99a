#pragma once
/// @file report.h
/// Result structs → JSON (keys of INTERFACES.md) and readable text. The library never
/// prints; these return strings.

#include <string>

#include "adrcert/analysis.h"

namespace adrcert {

/// One JSON object with the `certify --json` keys of INTERFACES.md (exact.*,
/// paper_certificate.*) plus documented extras.
std::string CertifyJson(const Scenario& scenario, const CertifyResult& result);
std::string CertifyText(const Scenario& scenario, const CertifyResult& result);

/// One JSON object with the `bandwidth --json` keys (exact.omega_intervals,
/// paper_certificate.omega_intervals, omega_range).
std::string BandwidthJson(const Scenario& scenario, const BandwidthResult& result);
std::string BandwidthText(const Scenario& scenario, const BandwidthResult& result);

}  // namespace adrcert
