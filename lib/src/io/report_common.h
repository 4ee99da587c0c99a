#pragma once
// Internal: what the report writers of every command share (io/report.h). Not installed.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "adrcert/io/report.h"
#include "json_fields.h"

namespace adrcert::internal {

/// [[lo, hi], ...] (times `scale`); an interval open at the range end ends at range_hi.
json Intervals(const IntervalSet& set, double scale = 1.0);
/// open_at_range_end, ends_verified (per interval) and undecided of a set, into j.
void IntervalFlags(const IntervalSet& set, json& j);
/// The scenario as every JSON report echoes it, with the gains `g` evaluated.
json ScenarioJson(const Scenario& s, const ScaledGains& g);
json OptimizedJson(const OptimizedCertificate& o);
json BoundsJson(const CertifiedBounds& b);
/// The robust box (docs/theory.md §11) as [lo, hi] pairs per axis, and where it came from.
json RobustBoxJson(const RobustBox& box, bool from_uncertainty);
/// One point of the box: s, T (0 for the T → 0 limit), friction and compensation slopes.
json RobustPointJson(const RobustPoint& p);
/// "B scale [..], T in [..] s, friction slope [..]" for text reports.
std::string RobustBoxText(const RobustBox& box, bool from_uncertainty);
inline json Optional(const std::optional<double>& x) { return x ? JsonNumber(*x) : json(nullptr); }
std::string Fmt(double x, const char* f = "%.6g");
std::string VecText(const Eigen::VectorXd& v);
std::string MatText(const Eigen::MatrixXd& M, const char* fmt = "%.6g");
/// A report object as printed: indented by 2; bytes that are not UTF-8 (a file name in
/// another encoding) replaced by U+FFFD, so that the output is always valid JSON.
std::string Dump(const json& j);
/// `cut_short`: the set's stage stopped at the budget (its undecided points are the ones not
/// reached).
std::string IntervalsText(const IntervalSet& set, bool cut_short = false);
/// Whether an exact set's finite upper end is located: a point proved unstable lies within
/// end_brackets outside it (VerifyIntervals' hi_outside). Where the proofs stop deciding
/// short of the boundary, the end is only a point proved stable somewhere below it.
inline bool UpperEndLocated(const Interval& iv) { return iv.hi && iv.hi_outside; }
std::string PlantLine(const Scenario& s, const ScaledGains& g);
/// The run's budget: `budget_seconds` (null: none) and `budget_default` into j.
void BudgetJson(double budget_seconds, bool budget_default, json& j);
/// "time budget: S s (the default beyond 8 axes; --max-seconds sets it)\n", empty without one.
std::string BudgetText(double budget_seconds, bool budget_default);
/// A staged workflow's completion into its report: "termination", the budget and
/// "not_computed", and null at every section left out ("robust.exact" is
/// j["robust"]["exact"]).
void CompletionJson(const Completion& c, json& j);
/// Empty when complete; else one line naming the sections left out.
std::string CompletionText(const Completion& c);
/// What a report prints for a section its budget left out.
inline constexpr const char* kNotComputedText = "not computed (time limit)";
/// kNotComputedText when the section was left out, else `text`.
std::string UnlessComputed(const Completion& c, std::string_view section, std::string text);

}  // namespace adrcert::internal
