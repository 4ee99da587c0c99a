#pragma once
/// @file region_svg.h
/// The (ω, κ) map of `adrcert region` as a plain SVG picture (docs/cli.md "region --svg"):
/// one cell per grid point, coloured by the same per-point fields the JSON and CSV report.

#include <string>

#include "adrcert/model/scenario.h"
#include "adrcert/workflows/region.h"

namespace adrcert {

/// The map as one standalone SVG document (no scripts, no external references). Every
/// cell is a `<rect>` whose class names its point's state, in this order of precedence:
/// `not-computed` (a time limit stopped its row), `paper` (the paper's certificate holds),
/// `certified` (in its κ row's optimized certificate set), `stable` (spectral abscissa
/// α < 0, the map's double-precision estimate) and `unstable`; its `<title>` gives ω, κ
/// and α. The scenario's own (ω, κ) is marked when it lies in the grid's range.
std::string RegionSvg(const Scenario& scenario, const RegionSummary& report);

}  // namespace adrcert
