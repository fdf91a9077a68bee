// Turns a figure's cached runs into its data table (figures/out/<profile>/figN.dat): measures
// from the run files (in-situ W, available area and Voronoi densities on stored frames), GSL
// fits, histograms. The table's header names the profile, commit, runs and source files.
#pragma once
#include <string>
#include <vector>

#include "analysis/tables.hpp"
#include "figures/pipeline/plan.hpp"

namespace granseg::figures {

struct Provenance {
  std::string commit;  // git commit of the source tree ("unknown" outside git)
};

// The columns segregation_index and its error, (late - start) / (one_cluster - start), appended
// to a series table that has late, late_error, start, start_error and one_cluster.
void add_segregation_index(analysis::Table& series);
// The square-root and sigmoid fits of late(x), weighted by late_error, as keys sqrt_*, sigmoid_*
// (and the sigmoid's half-slope onset, sigmoid_onset), plus the experiment's C_t when given.
void add_transition_fits(analysis::Table& series, const std::vector<double>& experimental_transition);

// Writes <out_dir>/<id>.dat, and beside it <id>.summary.dat (snapshots: the runs' series),
// <id>.runs.dat (each run's fit) and <id>.fits (the fits as gnuplot variables), each whole or
// not at all.
void write_figure_data(const FigurePlan& plan, const PlanPaths& paths, const Provenance& provenance,
                       const std::string& out_dir);

}  // namespace granseg::figures
