#include "figures/pipeline/verdict.hpp"

#include <utility>

namespace granseg::figures {

Verdict::Verdict(ClaimResult c, ProfileNotes n) : claim(std::move(c)), notes(std::move(n)) {
  auto check = [&](const std::map<std::string, std::string>& noted, const char* kind) {
    for (const auto& [id, why] : noted) {
      bool found = false;
      std::string ids;
      for (const auto& cond : claim.conditions) {
        found = found || cond.id == id;
        ids += (ids.empty() ? "" : ", ") + cond.id;
      }
      if (!found && !claim.conditions.empty())
        throw PlanError(notes.file + ": " + kind + " names '" + id +
                        "', not a condition of this claim (conditions: " + ids + ")");
    }
  };
  check(notes.known_discrepancy, "known_discrepancy");
  check(notes.realisation_dependent, "realisation_dependent");
}

Outcome Verdict::of(const ConditionResult& c) const {
  if (notes.realisation_dependent.count(c.id)) return Outcome::kNotJudged;
  if (notes.known_discrepancy.count(c.id)) return c.passed ? Outcome::kPassDespiteKnown : Outcome::kKnownFail;
  return c.passed ? Outcome::kPass : Outcome::kFail;
}

bool Verdict::judged() const {
  if (claim.conditions.empty()) return true;  // an unreadable table: judged, and failed
  for (const auto& c : claim.conditions)
    if (of(c) != Outcome::kNotJudged) return true;
  return false;
}

bool Verdict::as_expected() const {
  if (claim.conditions.empty()) return false;
  for (const auto& c : claim.conditions) {
    const Outcome k = of(c);
    if (k == Outcome::kFail || k == Outcome::kPassDespiteKnown) return false;
  }
  return true;
}

std::string Verdict::summary(bool markdown) const {
  std::string known, open, surprises, failed;
  auto add = [](std::string& list, const std::string& id) { list += (list.empty() ? "" : ", ") + id; };
  for (const auto& c : claim.conditions) {
    switch (of(c)) {
      case Outcome::kKnownFail: add(known, c.id); break;
      case Outcome::kNotJudged: add(open, c.id); break;
      case Outcome::kPassDespiteKnown: add(surprises, c.id); break;
      case Outcome::kFail: add(failed, c.id); break;
      case Outcome::kPass: break;
    }
  }
  std::string s;
  if (claim.conditions.empty())
    s = markdown ? "**FAIL**" : "FAIL";
  else if (!failed.empty())
    s = (markdown ? "**FAIL**: " : "FAIL: ") + failed;
  else if (!surprises.empty())
    s = (markdown ? "**passes where a known discrepancy is noted** (remove the note): "
                  : "FAIL: passes where a known discrepancy is noted (remove the note): ") +
        surprises;
  else if (!known.empty())
    s = (markdown ? "fails as known: " : "FAIL as known at this profile: ") + known;
  else if (!open.empty())
    s = markdown ? "judged conditions pass" : "PASS (the judged conditions)";
  else
    s = markdown ? "pass" : "PASS";
  if (!known.empty() && (!failed.empty() || !surprises.empty())) s += "; known: " + known;
  if (!open.empty()) s += "; not judged (realisation-dependent): " + open;
  return s;
}

std::string Verdict::condition_line(const ConditionResult& c) const {
  switch (of(c)) {
    case Outcome::kPass: return "ok";
    case Outcome::kFail: return "FAIL";
    case Outcome::kKnownFail: return "fails, known: " + notes.known_discrepancy.at(c.id);
    case Outcome::kPassDespiteKnown:
      return "PASSES despite the known discrepancy noted (remove it): " + notes.known_discrepancy.at(c.id);
    case Outcome::kNotJudged:
      return std::string(c.passed ? "passes" : "fails") +
             " here, not judged (realisation-dependent: " + notes.realisation_dependent.at(c.id) + ")";
  }
  return "";
}

}  // namespace granseg::figures
