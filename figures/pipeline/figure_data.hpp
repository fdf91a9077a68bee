// Turns a figure's cached runs into its data table (figures/out/<profile>/figN.dat): measures
// from the run files (in-situ W, available area and Voronoi densities on stored frames), GSL
// fits, histograms. The table's header names the profile, commit, runs and source files.
#pragma once
#include <string>

#include "plan.hpp"

namespace granseg::figures {

struct Provenance {
  std::string commit;  // git commit of the source tree ("unknown" outside git)
};

// Writes <out_dir>/<id>.dat (and <id>.fits for fitted curves), each via a temporary file.
void write_figure_data(const FigurePlan& plan, const PlanPaths& paths, const Provenance& provenance,
                       const std::string& out_dir);

}  // namespace granseg::figures
