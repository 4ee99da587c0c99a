#pragma once
/// @file report.h
/// Result structs → JSON (keys of docs/json.md) and readable text. The library never
/// prints; these return strings. Each `…Json` is its `…Value` (the same object as an
/// nlohmann::json, for callers that want the object, e.g. the Python module) printed.

#include <nlohmann/json_fwd.hpp>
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
nlohmann::json ScenarioEchoValue(const Scenario& scenario);
/// One optimized certificate (SearchCertificate) as `certify --json` reports it under
/// "optimized_certificate" (the Python module's `adrcert.search_certificate`).
std::string OptimizedCertificateJson(const OptimizedCertificate& certificate);
nlohmann::json OptimizedCertificateValue(const OptimizedCertificate& certificate);

/// One JSON object with the `certify --json` keys of docs/json.md (exact.*,
/// paper_certificate.*, optimized_certificate.*, bounds.*) plus documented extras.
std::string CertifyJson(const Scenario& scenario, const CertifySummary& result);
nlohmann::json CertifyValue(const Scenario& scenario, const CertifySummary& result);
std::string CertifyText(const Scenario& scenario, const CertifySummary& result);

/// One JSON object with the `bandwidth --json` keys (exact.omega_intervals,
/// paper_certificate.omega_intervals, omega_range).
std::string BandwidthJson(const Scenario& scenario, const BandwidthSummary& result);
nlohmann::json BandwidthValue(const Scenario& scenario, const BandwidthSummary& result);
std::string BandwidthText(const Scenario& scenario, const BandwidthSummary& result);

/// `region`: the (ω, κ) map with, per point, the exact spectral abscissa, the paper's
/// λ_min(Q_Y1) and the optimized margin, plus the best-κ search and the ω_max-vs-T table.
std::string RegionJson(const Scenario& scenario, const RegionSummary& report);
nlohmann::json RegionValue(const Scenario& scenario, const RegionSummary& report);
std::string RegionText(const Scenario& scenario, const RegionSummary& report);
/// One header line, then one line per grid point: omega,kappa,spectral_abscissa,
/// exact_stable,paper_lambda_min,paper_certified,optimized_margin,optimized_certified
/// (empty fields where a value does not apply).
std::string RegionCsv(const RegionMap& map);

/// `simulate --json` keys of docs/json.md (status, t_end, ISE, ISC, max_abs_e1,
/// tail_max_abs_e1, tail_max_zeta_bar; metrics null when diverged or failed; after a time
/// limit (status "time_limit") over [0, t_end], the tail ones null before the last 25 %)
/// plus mode and steps.
std::string SimulateJson(const Scenario& scenario, const SimulationResult& result);
nlohmann::json SimulateValue(const Scenario& scenario, const SimulationResult& result);
std::string SimulateText(const Scenario& scenario, const SimulationResult& result);
/// The recorded time series: a header `t,<columns>` then one line per row.
std::string SimulateCsv(const SimulationResult& result);
/// The same in pieces, for streaming (SimulationRequest::row_sink): the header line, and
/// one row's line.
std::string SimulateCsvHeader(const std::vector<std::string>& columns);
std::string SimulateCsvRow(double t, const std::vector<double>& row);

/// `crosscheck --json`: predicted.{ultimate_zeta, ultimate_e1, peak_e1, …},
/// simulated.{tail_max_zeta_bar, tail_max_abs_e1, …}, ratios, sound, worst_case.
std::string CrosscheckJson(const Scenario& scenario, const CrosscheckSummary& result);
nlohmann::json CrosscheckValue(const Scenario& scenario, const CrosscheckSummary& result);
std::string CrosscheckText(const Scenario& scenario, const CrosscheckSummary& result);
std::string TuneJson(const Scenario& scenario, const TuneSummary& result, TuneObjective objective);
nlohmann::json TuneValue(const Scenario& scenario, const TuneSummary& result,
                         TuneObjective objective);
std::string TuneText(const Scenario& scenario, const TuneSummary& result, TuneObjective objective);

}  // namespace adrcert
