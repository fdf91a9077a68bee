// The `granseg analyze` and `granseg fit` subcommands (docs/analysis.md), added to the
// granseg command line by main.cpp.
#pragma once
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "stripe_width.hpp"

namespace granseg::analysis {

struct AnalyzeOptions {
  std::string run_file;
  std::string measures = "W,area,voronoi,temperature";
  std::string prefix;  // default: the run file's path without ".h5"
  double from = -INFINITY, to = INFINITY;  // s, frames with from <= t <= to
  StripeWidthParams stripe;
  int bins = 50;
  double rho_max = 1.0;
  double min_peak = 0.05;  // peaks lower than this fraction of the highest bin are ignored
  bool write_h5 = true;
};

// Runs the analysis of one run file; returns the exit status. Throws on bad input with a
// message that names the file or option.
int analyze(const AnalyzeOptions& options);

struct FitOptions {
  std::string form;                 // "saturation" or "transition"
  std::vector<std::string> files;   // saturation: 1 or 2 runs; transition: 1 table
  std::string column;               // saturation: the y column (e.g. W_m, available_area)
  double from = -INFINITY;          // saturation: fit t >= from only, s
  double compacity = NAN;           // saturation: overrides the files' "compacity" key
  std::string c_column = "C", w_column = "W_sat", error_column = "error";  // transition
  std::string output;               // also write the result table here
};

// Exit status 0, or 4 when a fit did not converge (the reason is printed).
int fit(const FitOptions& options);

struct ExportOptions {
  std::string run_file;
  std::string format;  // extxyz or lammps-dump
  std::string frames;  // FIRST:LAST[:STRIDE] of the stored frames; "" = all
  std::string output;
};

// Writes the frames to options.output whole or not at all (a temporary renamed at the end).
// Exit status 0; throws std::invalid_argument on a bad format or frame range.
int export_run(const ExportOptions& options);

// Adds "analyze", "fit" and "export" to `app`; after parsing, run() executes the one given, if any.
class AnalysisCommands {
 public:
  explicit AnalysisCommands(CLI::App& app);
  bool parsed() const;
  int run() const;

 private:
  CLI::App* analyze_ = nullptr;
  CLI::App* fit_ = nullptr;
  CLI::App* export_ = nullptr;
  AnalyzeOptions analyze_options_;
  FitOptions fit_options_;
  ExportOptions export_options_;
};

// Validator for `granseg run --measure` (W, area, temperature).
CLI::Validator insitu_measure_validator();

}  // namespace granseg::analysis
