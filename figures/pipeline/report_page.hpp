// The report page (`granseg-figure report`: <out>/index.html): every figure with its computed
// outcome, the paper's sentence, each condition on the data and on each control, the drift, the
// profile, commit and cost, and links to the plots and tables. One self-contained file: no
// network fonts, styles or scripts (one inline script marks an image that does not load).
#pragma once
#include <string>
#include <vector>

#include "figures/pipeline/verdict.hpp"

namespace granseg::figures {

struct PageFigure {
  std::string id, title;
  Verdict verdict;
  std::string expectation;                                 // "as expected", or how it differs from outcomes.toml
  std::string drift;                                       // the drift line (REPORT.md's), "" without a reference
  std::string plot;                                        // the PNG, relative to the page ("" if there is none)
  std::vector<std::pair<std::string, std::string>> links;  // label, path relative to the page
  int runs = 0;                                            // the figure's runs and its controls', each once
  double estimated_core_s = 0;                             // by the cost model
  double measured_core_s = 0;                              // the run files' own wall times (cached runs)
  int measured_runs = 0;                                   // runs with a measured time
};

struct ReportPage {
  std::string profile, profile_description, commit, version;
  std::vector<PageFigure> figures;
};

// HTML text with &, <, > and " escaped.
std::string html_escaped(const std::string& text);

// Writes the page to `path` whole (under a temporary name, then renamed).
void write_report_page(const std::string& path, const ReportPage& page);

}  // namespace granseg::figures
