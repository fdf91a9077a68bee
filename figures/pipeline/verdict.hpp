// A figure's outcome, computed from its data table and its controls' tables, and compared with
// the outcome committed in paper_params/outcomes.toml. Nothing written in a profile switches a
// condition off: the outcome follows from the conditions' own outcomes and the controls'.
#pragma once
#include <string>
#include <vector>

#include "figures/pipeline/claims.hpp"

namespace granseg::figures {

// reproduced: every condition holds on the data, and every control fails at least one of the
// conditions carrying the mechanism it removes; not reproduced: a condition fails; not resolved:
// a condition is unresolved, a control meets a mechanism condition the data meets, or a control
// fails none of its conditions (or has no table); no data: the figure's table is missing.
enum class FigureOutcome { kReproduced, kNotReproduced, kNotResolved, kNoData };
const char* figure_outcome_name(FigureOutcome o);  // "reproduced", "not reproduced", ...
bool parse_figure_outcome(const std::string& name, FigureOutcome* out);

struct ControlVerdict {
  std::string name;
  std::vector<std::string> mechanism;  // the conditions it must fail (claims.toml's [figN.controls])
  ClaimResult claim;                   // the figure's claim judged on the control's tables
  bool fails_mechanism() const;        // some mechanism condition fails, resolved
  std::string line() const;            // its mechanism conditions' outcomes and numbers
};

struct Verdict {
  ClaimResult claim;
  std::vector<ControlVerdict> controls;
  FigureOutcome outcome = FigureOutcome::kNoData;
  // A condition's outcome on the data, with the control rule: one the data meets and a control
  // meant to fail it meets as well is unresolved.
  Outcome of(const ConditionResult& c) const;
  std::string why() const;  // the conditions and controls the outcome rests on, in a line
};

// Judges `id` on <data_dir>/ and each control named in claims.toml on control_data_dir(...);
// `controls` are figures.toml's names for the figure's controls, which must match claims.toml's.
Verdict judge_figure(const std::string& id, const std::string& data_dir, const std::string& profile,
                     const std::string& claims_file, const std::vector<std::string>& controls);

// The committed outcome of a figure at a profile (outcomes.toml: [profile] figN = { outcome =
// "...", measured = "..." }), with where it is written.
struct ExpectedOutcome {
  bool found = false;
  FigureOutcome outcome = FigureOutcome::kNoData;
  std::string measured;  // the numbers the expectation was measured with
  std::string where;     // file:line
};
ExpectedOutcome expected_outcome(const std::string& id, const std::string& profile, const std::string& outcomes_file);

}  // namespace granseg::figures
