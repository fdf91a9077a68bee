// The names in the figure data tables (figures/out/<profile>/figN.dat, .summary.dat, .runs.dat),
// shared by the writer (figure_data.cpp), the claims (claims.cpp) and their tests, so that every
// value is read back by the name it was written under. Each file is a sequence of
// analysis::Table blocks; the key `holds` says what a block holds.
#pragma once

namespace granseg::figures::layout {

// The key naming what a block holds ("holds"), and its values.
inline constexpr const char* kBlock = "holds";
inline constexpr const char* kPanelBlock = "panel";          // snapshot: x_m y_m radius_m species
inline constexpr const char* kPanelsBlock = "panels";        // summary: the panels' W and area
inline constexpr const char* kDomainsBlock = "domains";      // summary: per-frame domain measures of one run
inline constexpr const char* kWBlock = "W";                  // summary: W against time of one run
inline constexpr const char* kCurveBlock = "curve";          // time series of one point
inline constexpr const char* kSeriesBlock = "series";        // late values against the scanned parameter
inline constexpr const char* kHistogramBlock = "histogram";  // Voronoi histogram of one point
inline constexpr const char* kPeaksBlock = "peaks";          // peaks of every histogram

// Keys.
inline constexpr const char* kC = "C";
inline constexpr const char* kSeries = "series";
inline constexpr const char* kMainSeries = "main";
inline constexpr const char* kScan = "scan";
inline constexpr const char* kStart = "start";
inline constexpr const char* kStartError = "start_error";
inline constexpr const char* kLate = "late";
inline constexpr const char* kLateError = "late_error";
inline constexpr const char* kTau = "tau_s";
inline constexpr const char* kFitOk = "fit_ok";
inline constexpr const char* kFitsFailed = "fits_failed";
inline constexpr const char* kUnsaturated = "unsaturated";  // runs whose fitted tau exceeds the run
inline constexpr const char* kSaturated = "saturated";
inline constexpr const char* kRuns = "runs";
inline constexpr const char* kOneCluster = "one_cluster";
inline constexpr const char* kResolution = "resolution_m";  // W's pixel, below which a change is not resolved
inline constexpr const char* kGroupSizeKey = "group_size";
inline constexpr const char* kPooledLateScatter = "pooled_late_relative_scatter";
inline constexpr const char* kPooledStartScatter = "pooled_start_relative_scatter";
inline constexpr const char* kPooledDof = "pooled_dof";
inline constexpr const char* kMainPeak = "main_peak";
inline constexpr const char* kMainPeakShare = "main_peak_share";

// A histogram peak counts when it stands this many standard errors above its key col
// (peak_prominence_significance): a one-sided 3-sigma test, false peaks 0.13 % of the time.
inline constexpr double kPeakSignificance = 3.0;

}  // namespace granseg::figures::layout
