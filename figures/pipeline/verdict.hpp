// A figure's claim judged with its profile's notes, condition by condition: a noted known
// discrepancy is expected to fail (its passing is reported, so the note is removed), a noted
// realisation-dependent condition is reported and not judged, every other condition must pass.
#pragma once
#include <string>

#include "figures/pipeline/claims.hpp"
#include "figures/pipeline/plan.hpp"

namespace granseg::figures {

enum class Outcome { kPass, kFail, kKnownFail, kPassDespiteKnown, kNotJudged };

struct Verdict {
  ClaimResult claim;
  ProfileNotes notes;

  // Throws PlanError when a note names a condition the claim does not have.
  Verdict(ClaimResult claim, ProfileNotes notes);
  Outcome of(const ConditionResult& c) const;
  bool judged() const;       // some condition is judged
  bool as_expected() const;  // every condition as the profile expects
  // "PASS", "FAIL", ...: for the terminal (markdown = false) or REPORT.md.
  std::string summary(bool markdown) const;
  std::string condition_line(const ConditionResult& c) const;  // "ok", "FAIL (known: ...)", ...
};

}  // namespace granseg::figures
