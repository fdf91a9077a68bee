// A figure's measures, and their drift from an accepted reference. A measure is a value of the
// figure's data tables that carries its own statistical error (a key K beside K_error or K_err,
// or a column K beside K_error), or of a Voronoi peak its height (with its error), its position
// (to a resolution: the bins that could have been its top) and the number of peaks. `make nightly` compares the nightly
// profile's measures with figures/reference/ (written by `granseg-figure reference` from two realisations of the paper
// profile) and reports drift in REPORT.md.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace granseg::figures {

struct Measure {
  std::string name;  // block and quantity, no spaces: "series:main/C=0.4010/late"
  double value = 0;
  double error = 0;         // the statistical standard error, or the resolution
  bool resolution = false;  // error is a resolution, not a standard error
};

// Every measure of <data_dir>/<id>.dat and its .summary.dat (when there is one). Throws
// std::runtime_error when the figure has no data table.
std::vector<Measure> figure_measures(const std::string& id, const std::string& data_dir);

// How far a figure's single-run errors fall short of the scatter between realisations. A run's
// own error (a fit's, a time average's) leaves out what differs between realisations (the
// pattern a run ends in), so two realisations of the same settings can differ by many of them,
// and by more in some quantities than in others (the largest domain's share of a striped tray
// far more than its available area).
// Error model: the difference d_i between realisations A and B of a statistical measure is
// normal with variance factor_g^2 (e_Ai^2 + e_Bi^2), one factor per group g: a quantity at the
// figure's points (measure_group). Its estimate from the group's n measures,
// factor_g^2 = sum_i d_i^2 / (e_Ai^2 + e_Bi^2) / n, has n degrees of freedom, so a later
// difference over factor_g times its combined error follows Student's t with n degrees of
// freedom. A quantity measured at fewer than kMinGroup points joins the figure's other such
// quantities in one group (kPooledGroup). A factor below 1 is taken as 1: the errors are never
// shrunk. dof 0: not estimated, the errors taken as they are (a figure whose errors are already
// the scatter between each point's runs).
struct RealisationScale {
  double factor = 1;
  int dof = 0;
};
using RealisationScales = std::map<std::string, RealisationScale>;  // by measure group
inline constexpr int kMinGroup = 3;
inline constexpr const char* kPooledGroup = "*";

// The quantity a measure is of, its point left out: "domains/C=0.717/largest_fraction_late" is
// of "domains/largest_fraction_late", "peaks/C=0.74/rule=0/peak=2/height" of
// "peaks/rule=0/height".
std::string measure_group(const std::string& name);

// The scales from two realisations' measures of one figure: the statistical measures in both
// with finite values and errors, leaving out those equal in both (nothing random in them).
RealisationScales realisation_scales(const std::vector<Measure>& first, const std::vector<Measure>& second);

// The scale a measure is judged with: its group's, else the pooled group's, else none.
RealisationScale scale_of(const RealisationScales& scales, const std::string& name);

// The measures a second realisation cannot confirm: each resolution measure of `first` that
// `second` lacks or places more than its resolution away. They depend on the realisation (a peak
// that one run shows and another does not) and cannot tell drift from another realisation.
std::vector<std::string> realisation_dependent(const std::vector<Measure>& first, const std::vector<Measure>& second);

struct Reference {
  std::vector<Measure> measures;
  RealisationScales scales;
};

// A measures file: '#' provenance lines, "realisation_scale GROUP FACTOR DOF" rows, then
// "name value error statistical|resolution" rows.
void write_measures(const std::string& path, const std::vector<Measure>& measures,
                    const std::vector<std::string>& provenance, const RealisationScales& scales = {});
// Throws std::runtime_error naming the file and line on a row it cannot read.
Reference read_measures(const std::string& path);

struct DriftResult {
  int compared = 0;                  // measures in both, with an error to judge them by
  int statistical = 0;               // of them, judged by their standard errors
  int missing = 0;                   // in the reference, absent now (listed in drifted: a changed table drifts)
  int scaled = 0;                    // of them, with errors scaled by a realisation scale
  double worst_z = 0;                // |difference| / combined (scaled) error of the measure nearest
  double worst_threshold = 0;        // its threshold (Bonferroni for this many comparisons), and that
  std::string worst;                 // its name and numbers
  std::vector<std::string> drifted;  // each measure beyond its threshold, with its numbers
  bool drift() const { return missing > 0 || !drifted.empty(); }
  std::string text() const;  // one line for REPORT.md
};

// The threshold |z| such that n independent or correlated comparisons of undrifted data exceed
// it together with probability at most `false_alarm` (two-sided Bonferroni): normal z, or with
// dof > 0 Student's t with dof degrees of freedom (errors scaled by an estimated factor).
double bonferroni_z(int n, double false_alarm, int dof = 0);

// Statistical measures drift when |now - ref| > bonferroni_z(n, false_alarm, scale.dof) *
// scale.factor * hypot(errors), scale the measure's (scale_of); resolution measures when they
// differ by more than their bin.
DriftResult compare_measures(const std::vector<Measure>& now, const Reference& reference, double false_alarm);

}  // namespace granseg::figures
