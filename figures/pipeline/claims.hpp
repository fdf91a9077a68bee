// The paper's claim about each figure, checked on the figure's data table with a stated
// tolerance. Used by the CTest label `figures` and by figures/out/REPORT.md.
#pragma once
#include <string>

namespace granseg::figures {

struct ClaimResult {
  bool passed = false;
  std::string claim;     // what the paper says, in a line
  std::string measured;  // the numbers the verdict rests on
};

// Reads <data_dir>/<id>.dat (and its .fits / .summary.dat); a missing table fails the claim.
ClaimResult check_claim(const std::string& id, const std::string& data_dir);

}  // namespace granseg::figures
