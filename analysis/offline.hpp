// The offline analysis of run files (docs/analysis.md): the measures of stored frames, the GSL
// fits of saturation and transition, the export of frames. Each takes options and returns what it
// made; the command line (app/) writes and prints it.
#pragma once
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "analysis/run_file.hpp"
#include "analysis/stripe_width.hpp"
#include "analysis/tables.hpp"

namespace granseg::analysis {

struct AnalyzeOptions {
  std::string run_file;
  std::string measures = "W,area,voronoi,temperature";
  std::string prefix;                      // default: the run file's path without ".h5"
  double from = -INFINITY, to = INFINITY;  // s, frames with from <= t <= to
  StripeWidthParams stripe;
  int bins = 50;
  double rho_max = 1.0;
  double min_peak = 0.05;  // peaks lower than this fraction of the highest bin are ignored
  bool write_h5 = true;
};

// What an analysis made: tables by name (written as <prefix>.<name>.dat) and the groups for
// the run file's /analysis.
struct AnalysisOutput {
  std::string prefix;  // the options' prefix, or the run file's path without ".h5"
  std::vector<std::pair<std::string, Table>> tables;
  std::vector<AnalysisGroup> groups;
  std::vector<std::string> warnings;
};

// Measures the stored frames of one run file. Throws std::invalid_argument on bad input with a
// message that names the file or option.
AnalysisOutput analyze(const AnalyzeOptions& options);

struct FitOptions {
  std::string form;                // "saturation" or "transition"
  std::vector<std::string> files;  // saturation: 1 or 2 runs; transition: 1 table
  std::string column;              // saturation: the y column (e.g. W_m, available_area)
  double from = -INFINITY;         // saturation: fit t >= from only, s
  double compacity = NAN;          // saturation: overrides the files' "compacity" key
  std::string c_column = "C", w_column = "W_sat", error_column = "error";  // transition
  std::string output;                                                      // also write the result table here
};

// The fit's table (parameters as keys; the saturated value, or the fitted curves, as rows).
// converged is false when a fit did not converge: the table then has its status keys and no rows.
struct FitOutput {
  Table table;
  bool converged = true;
  std::string message;  // why not, for the command line
  std::vector<std::string> warnings;
};
FitOutput fit(const FitOptions& options);

struct ExportOptions {
  std::string run_file;
  std::string format;              // extxyz, lammps-dump or lammps-data
  std::string frames;              // FIRST:LAST[:STRIDE] of the stored frames; "" = all
  std::string length_unit = "mm";  // m, mm or um (analysis/export.hpp: why mm)
  std::string output;
};

// Writes the frames to options.output whole or not at all (a temporary renamed at the end) and
// returns how many; throws std::invalid_argument on a bad format or frame range.
std::size_t export_run(const ExportOptions& options);

}  // namespace granseg::analysis
