// The `granseg analyze`, `fit` and `export` subcommands (docs/analysis.md, docs/output.md): their
// options (CLI11), and the writing and printing of what the analysis library returns.
#pragma once
#include <CLI/CLI.hpp>

#include "analysis/offline.hpp"

namespace granseg::app {

// Adds "analyze", "fit" and "export" to `app`; after parsing, run() executes the one given, if
// any, and returns its exit status (fit: 4 when a fit did not converge).
class AnalysisCommands {
 public:
  explicit AnalysisCommands(CLI::App& app);
  bool parsed() const;
  int run() const;

 private:
  CLI::App* analyze_ = nullptr;
  CLI::App* fit_ = nullptr;
  CLI::App* export_ = nullptr;
  analysis::AnalyzeOptions analyze_options_;
  analysis::FitOptions fit_options_;
  analysis::ExportOptions export_options_;
};

// Validator for `granseg run --measure` (W, area, temperature).
CLI::Validator insitu_measure_validator();

}  // namespace granseg::app
