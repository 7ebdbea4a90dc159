// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The parts of the report's HTML document, in the order RenderHtml puts them: the document's
// head, the run's header (what was measured and how it was scored), the summary, the strip
// and plots along the run, the findings table, the section tables (sections.hpp), the worst
// findings in detail, the spectrum, the foot. Private to the report module; each a pure
// function of ReportInput, unit-tested on its own (tests/report/html_parts_test.cpp).
#include <string>
#include <vector>

#include "trackwave/report/html.hpp"

namespace trackwave::report::detail {

/// The run's chainage from its first to its last sample [m]; at least 1 m long.
struct ChainageRange {
  double c0 = 0, c1 = 1;
};
ChainageRange RunRange(const TrackRecord& rec);

/// "line L, track T" ("(unnamed)" for a run without a line).
std::string Where(const ReportInput& in);

/// From <!DOCTYPE html> to <body>: title, content security policy (nothing is loaded), CSS.
std::string DocumentHead(const ReportInput& in);

/// What was measured: line, date, vehicle, chainage and its frame, source file, profile, repairs.
std::string RunMetaTable(const ReportInput& in, ChainageRange run);
/// How it was scored: thresholds, defect limits, band filter, sections, response scoring.
std::string MethodMetaTable(const ReportInput& in);
/// The response scoring's line of the method table: its vehicle, engine, band and allowables,
/// and how many sections it scored (the others by status); "not done" without one.
std::string ResponseScoringMeta(const ReportInput& in);
/// The title, the run's line and both tables, then the speed groups.
std::string RunHeader(const ReportInput& in, ChainageRange run);

/// The findings, most severe first, then by ratio (stable: ties keep their order).
std::vector<const ReportFinding*> WorstFirst(const std::vector<ReportFinding>& findings);
/// Counts by severity and kind, the worst five (linked to their details), the warnings.
std::string Summary(const ReportInput& in, const std::vector<const ReportFinding*>& worst);

/// The legend of the score strip (the response's statuses when there is a response scoring).
std::string StripLegend(bool with_response);
/// Both rails' longitudinal level in the sensitive band of the most common section speed, with
/// its management amplitude; "" when the analysis has no sensitive band.
std::string SensitiveBandPlot(const ReportInput& in, ChainageRange run);
/// The predicted carbody acceleration along the run; "" without a response series.
std::string AccelerationOverview(const ReportInput& in, ChainageRange run);
/// "Along the run": the score strip, its legend and the two plots above.
std::string AlongTheRun(const ReportInput& in, ChainageRange run);

/// Whether a finding's section statistic lies near a record end or gap (its value biased by
/// the filter's edge).
bool NearEdge(const ReportInput& in, const scoring::Finding& f);
/// Every finding, worst first, sortable; a note when any is near an edge.
std::string FindingsTable(const ReportInput& in, const std::vector<const ReportFinding*>& worst);

/// One finding in detail: its signal, its section's predicted response, its metric's trend.
std::string FindingDetail(const ReportInput& in, const ReportFinding& finding);
/// The worst `in.top` findings in detail.
std::string FindingDetails(const ReportInput& in, const std::vector<const ReportFinding*>& worst);

/// The longitudinal level's Welch PSD against the reference spectrum, with the bands scored.
std::string Spectrum(const ReportInput& in);

/// The closing note, the sorting script, </html>.
std::string DocumentFoot(const ReportInput& in);

}  // namespace trackwave::report::detail
