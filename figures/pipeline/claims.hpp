// The paper's claim about each figure, checked on the figure's data table. The claims'
// readings, thresholds and error models are data (paper_params/claims.toml); this code measures
// what each condition names and compares. Used by the CTest label `figures` and by REPORT.md.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace granseg::figures {

// A condition's outcome, computed from the statistic and its error: it holds (beyond its
// threshold on the claim's side by more than z errors), fails (beyond it on the other side), or
// is unresolved (the threshold lies within z errors: the data cannot tell at this profile).
enum class Outcome { kHolds, kFails, kUnresolved };
const char* outcome_name(Outcome o);  // "holds", "fails", "unresolved"

struct ConditionResult {
  std::string id;
  std::string reading;  // the condition, as claims.toml words it
  Outcome outcome = Outcome::kFails;
  std::string measured;  // the numbers the outcome rests on
  bool holds() const { return outcome == Outcome::kHolds; }
};

struct ClaimResult {
  bool passed = false;   // every condition holds
  bool readable = true;  // false: the data table is missing or unreadable (measured says why)
  std::string claim;     // the paper's sentence
  std::string measured;  // the conditions' outcomes and numbers, in a line
  std::vector<ConditionResult> conditions;
  const ConditionResult* condition(const std::string& id) const;  // nullptr when not judged here
};

// Reads <data_dir>/<id>.dat (and its .summary.dat) and the figure's entry of `claims_file`;
// conditions limited to other profiles are left out. A missing or unreadable table fails the
// claim; a claims file that does not match the code (a condition either lacks) is an error.
ClaimResult check_claim(const std::string& id, const std::string& data_dir, const std::string& profile,
                        const std::string& claims_file);

// Each control the claims file names for `id` ([figN.controls] NAME = [conditions]) with the
// conditions it must fail; empty when it names none.
std::map<std::string, std::vector<std::string>> claim_controls(const std::string& id, const std::string& claims_file);

}  // namespace granseg::figures
