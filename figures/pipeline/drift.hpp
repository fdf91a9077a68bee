// A figure's measures, and their drift from an accepted reference. A measure is a value of the
// figure's data tables that carries its own statistical error (a key K beside K_error or K_err,
// or a column K beside K_error), or a Voronoi main-peak position, whose tolerance is the histogram's
// bin. `make nightly` compares the nightly profile's measures with figures/reference/ (written
// by `granseg-figure reference` from an accepted paper-profile run) and reports drift in REPORT.md.
#pragma once
#include <string>
#include <vector>

namespace granseg::figures {

struct Measure {
  std::string name;  // block and quantity, no spaces: "series:main/C=0.4010/late"
  double value = 0;
  double error = 0;         // the statistical standard error, or (resolution) the bin width
  bool resolution = false;  // error is a resolution, not a standard error
};

// Every measure of <data_dir>/<id>.dat and its .summary.dat (when there is one). Throws
// std::runtime_error when the figure has no data table.
std::vector<Measure> figure_measures(const std::string& id, const std::string& data_dir);

// A measures file: '#' provenance lines, then "name value error statistical|resolution" rows.
void write_measures(const std::string& path, const std::vector<Measure>& measures,
                    const std::vector<std::string>& provenance);
// Throws std::runtime_error naming the file and line on a row it cannot read.
std::vector<Measure> read_measures(const std::string& path);

struct DriftResult {
  int compared = 0;                  // measures in both, with an error to judge them by
  int statistical = 0;               // of them, judged by their standard errors
  int missing = 0;                   // in the reference, absent now (a changed table counts as drift)
  double z_threshold = 0;            // the Bonferroni threshold for this many statistical comparisons
  double worst_z = 0;                // the largest |difference| / combined error among them
  std::string worst;                 // its name and numbers
  std::vector<std::string> drifted;  // each measure beyond its threshold, with its numbers
  bool drift() const { return missing > 0 || !drifted.empty(); }
  std::string text() const;  // one line for REPORT.md
};

// The threshold |z| such that n independent or correlated comparisons of undrifted data exceed
// it together with probability at most `false_alarm` (two-sided Bonferroni).
double bonferroni_z(int n, double false_alarm);

// Statistical measures drift when |now - ref| > bonferroni_z(n, false_alarm) * hypot(errors);
// resolution measures when they differ by more than their bin.
DriftResult compare_measures(const std::vector<Measure>& now, const std::vector<Measure>& reference,
                             double false_alarm);

}  // namespace granseg::figures
