// The paper's claim about each figure, checked on the figure's data table. The claims'
// readings, tolerances and error models are data (paper_params/claims.toml); this code measures
// what each condition names and compares. Used by the CTest label `figures` and by REPORT.md.
#pragma once
#include <string>
#include <vector>

namespace granseg::figures {

struct ConditionResult {
  std::string id;
  std::string reading;  // the condition, as claims.toml words it
  bool passed = false;
  std::string measured;  // the numbers the verdict rests on
};

struct ClaimResult {
  bool passed = false;   // every condition passed
  std::string claim;     // the paper's sentence
  std::string measured;  // the conditions' verdicts and numbers, in a line
  std::vector<ConditionResult> conditions;
};

// Reads <data_dir>/<id>.dat (and its .summary.dat) and the figure's entry of `claims_file`;
// conditions limited to other profiles are left out. A missing or unreadable table fails the
// claim; a claims file that does not match the code (a condition either lacks) is an error.
ClaimResult check_claim(const std::string& id, const std::string& data_dir, const std::string& profile,
                        const std::string& claims_file);

}  // namespace granseg::figures
