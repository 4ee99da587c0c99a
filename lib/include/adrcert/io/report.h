#pragma once
/// @file report.h
/// Result structs → JSON (keys of docs/json.md) and readable text. The library never
/// prints; these return strings.

#include <string>
#include <vector>

#include "adrcert/model/scenario.h"
#include "adrcert/simulation/simulation.h"
#include "adrcert/workflows/bandwidth.h"
#include "adrcert/workflows/certify.h"
#include "adrcert/workflows/crosscheck.h"
#include "adrcert/workflows/region.h"
#include "adrcert/workflows/tune.h"

namespace adrcert {

/// The scenario as every JSON report echoes it under "scenario" (its gains at its own ω, κ;
/// the Python module's `adrcert.scenario`).
std::string ScenarioEchoJson(const Scenario& scenario);
/// One optimized certificate (SearchCertificate) as `certify --json` reports it under
/// "optimized_certificate" (the Python module's `adrcert.search_certificate`).
std::string OptimizedCertificateJson(const OptimizedCertificate& certificate);

/// One JSON object with the `certify --json` keys of docs/json.md (exact.*,
/// paper_certificate.*, optimized_certificate.*, bounds.*) plus documented extras.
std::string CertifyJson(const Scenario& scenario, const CertifyResult& result);
std::string CertifyText(const Scenario& scenario, const CertifyResult& result);

/// One JSON object with the `bandwidth --json` keys (exact.omega_intervals,
/// paper_certificate.omega_intervals, omega_range).
std::string BandwidthJson(const Scenario& scenario, const BandwidthResult& result);
std::string BandwidthText(const Scenario& scenario, const BandwidthResult& result);

/// `region`: the (ω, κ) map with, per point, the exact spectral abscissa, the paper's
/// λ_min(Q_Y1) and the optimized margin, plus the best-κ search and the ω_max-vs-T table.
std::string RegionJson(const Scenario& scenario, const RegionReport& report);
std::string RegionText(const Scenario& scenario, const RegionReport& report);
/// One header line, then one line per grid point: omega,kappa,spectral_abscissa,
/// exact_stable,paper_lambda_min,paper_certified,optimized_margin,optimized_certified
/// (empty fields where a value does not apply).
std::string RegionCsv(const RegionMap& map);

/// `simulate --json` keys of docs/json.md (status, t_end, ISE, ISC, max_abs_e1,
/// tail_max_abs_e1, tail_max_zeta_bar; metrics null when diverged or failed; after a time
/// limit (status "time_limit") over [0, t_end], the tail ones null before the last 25 %)
/// plus mode and steps.
std::string SimulateJson(const Scenario& scenario, const SimulationResult& result);
std::string SimulateText(const Scenario& scenario, const SimulationResult& result);
/// The recorded time series: a header `t,<columns>` then one line per row.
std::string SimulateCsv(const SimulationResult& result);
/// The same in pieces, for streaming (SimulationRequest::row_sink): the header line, and
/// one row's line.
std::string SimulateCsvHeader(const std::vector<std::string>& columns);
std::string SimulateCsvRow(double t, const std::vector<double>& row);

/// `crosscheck --json`: predicted.{ultimate_zeta, ultimate_e1, peak_e1, …},
/// simulated.{tail_max_zeta_bar, tail_max_abs_e1, …}, ratios, sound, worst_case.
std::string CrosscheckJson(const Scenario& scenario, const CrosscheckResult& result);
std::string CrosscheckText(const Scenario& scenario, const CrosscheckResult& result);
std::string TuneJson(const Scenario& scenario, const TuneResult& result, TuneObjective objective);
std::string TuneText(const Scenario& scenario, const TuneResult& result, TuneObjective objective);

}  // namespace adrcert
