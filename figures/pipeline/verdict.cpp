#include "figures/pipeline/verdict.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <stdexcept>

#include "figures/pipeline/plan.hpp"
#include "sim/toml_read.hpp"

namespace granseg::figures {
namespace {

constexpr FigureOutcome kAll[] = {FigureOutcome::kReproduced, FigureOutcome::kNotReproduced,
                                  FigureOutcome::kNotResolved, FigureOutcome::kNoData};

bool lists(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

const char* figure_outcome_name(FigureOutcome o) {
  switch (o) {
    case FigureOutcome::kReproduced: return "reproduced";
    case FigureOutcome::kNotReproduced: return "not reproduced";
    case FigureOutcome::kNotResolved: return "not resolved";
    case FigureOutcome::kNoData: return "no data";
  }
  return "?";
}

bool parse_figure_outcome(const std::string& name, FigureOutcome* out) {
  for (FigureOutcome o : kAll)
    if (name == figure_outcome_name(o)) {
      *out = o;
      return true;
    }
  return false;
}

bool ControlVerdict::fails_mechanism() const {
  for (const auto& id : mechanism)
    if (const ConditionResult* c = claim.condition(id); c && c->outcome == Outcome::kFails) return true;
  return false;
}

std::string ControlVerdict::line() const {
  if (!claim.readable) return "control " + name + ": " + claim.measured;
  std::string s;
  for (const auto& id : mechanism)
    if (const ConditionResult* c = claim.condition(id))
      s += (s.empty() ? "" : "; ") + id + " " + outcome_name(c->outcome) + ": " + c->measured;
  return "control " + name + " (" + (fails_mechanism() ? "fails" : "does not fail") + " the mechanism): " + s;
}

Outcome Verdict::of(const ConditionResult& c) const {
  if (c.outcome != Outcome::kHolds) return c.outcome;
  for (const auto& k : controls)
    if (lists(k.mechanism, c.id))
      if (const ConditionResult* kc = k.claim.condition(c.id); kc && kc->outcome == Outcome::kHolds)
        return Outcome::kUnresolved;
  return Outcome::kHolds;
}

std::string Verdict::why() const {
  if (!claim.readable) return claim.measured;
  std::string failed, unresolved;
  auto add = [](std::string& list, const std::string& id) { list += (list.empty() ? "" : ", ") + id; };
  for (const auto& c : claim.conditions) {
    if (of(c) == Outcome::kFails) add(failed, c.id);
    if (of(c) == Outcome::kUnresolved)
      add(unresolved, c.id + (c.outcome == Outcome::kHolds ? " (a control meets it too)" : ""));
  }
  std::string weak;
  for (const auto& k : controls)
    if (!k.fails_mechanism()) add(weak, k.name);
  std::string s;
  if (!failed.empty()) s += "fails: " + failed;
  if (!unresolved.empty()) s += std::string(s.empty() ? "" : "; ") + "unresolved: " + unresolved;
  if (!weak.empty()) s += std::string(s.empty() ? "" : "; ") + "controls failing none of their conditions: " + weak;
  if (controls.empty()) s += std::string(s.empty() ? "" : "; ") + "no control";
  return s.empty() ? "every condition holds and every control fails its mechanism" : s;
}

Verdict judge_figure(const std::string& id, const std::string& data_dir, const std::string& profile,
                     const std::string& claims_file, const std::vector<std::string>& controls) {
  Verdict v;
  v.claim = check_claim(id, data_dir, profile, claims_file);
  const auto named = claim_controls(id, claims_file);
  for (const auto& [n, conditions] : named)
    if (!lists(controls, n))
      throw PlanError(claims_file + ": " + id + ".controls names '" + n + "', not a control of figures.toml's " + id);
  for (const auto& n : controls) {
    const auto it = named.find(n);
    if (it == named.end())
      throw PlanError(claims_file + ": " + id + ".controls lacks figures.toml's control '" + n +
                      "' (the conditions it must fail)");
    ControlVerdict k;
    k.name = n;
    k.mechanism = it->second;
    for (const auto& c : k.mechanism)
      if (v.claim.readable && !v.claim.condition(c))
        throw PlanError(claims_file + ": " + id + ".controls." + n + " names '" + c +
                        "', not a condition judged at profile " + profile);
    k.claim = check_claim(id, control_data_dir(data_dir, n), profile, claims_file);
    v.controls.push_back(std::move(k));
  }
  if (!v.claim.readable) {
    v.outcome = FigureOutcome::kNoData;
    return v;
  }
  bool failed = false, unresolved = false;
  for (const auto& c : v.claim.conditions) {
    failed = failed || v.of(c) == Outcome::kFails;
    unresolved = unresolved || v.of(c) == Outcome::kUnresolved;
  }
  bool controls_fail = !v.controls.empty();
  for (const auto& k : v.controls) controls_fail = controls_fail && k.fails_mechanism();
  v.outcome = failed                         ? FigureOutcome::kNotReproduced
              : unresolved || !controls_fail ? FigureOutcome::kNotResolved
                                             : FigureOutcome::kReproduced;
  return v;
}

ExpectedOutcome expected_outcome(const std::string& id, const std::string& profile, const std::string& outcomes_file) {
  toml::table file;
  try {
    file = read_toml_file(outcomes_file);
  } catch (const toml::parse_error& e) {
    throw PlanError(outcomes_file + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  ExpectedOutcome out;
  const toml::node* n = file[profile][id].node();
  if (!n) return out;
  const toml::table* t = n->as_table();
  out.where = outcomes_file + ":" + std::to_string(n->source().begin.line);
  const auto word = t ? (*t)["outcome"].value<std::string>() : std::nullopt;
  if (!word || !parse_figure_outcome(*word, &out.outcome) || out.outcome == FigureOutcome::kNoData)
    throw PlanError(out.where + ": key '" + profile + "." + id +
                    ".outcome' must be \"reproduced\", \"not reproduced\" or \"not resolved\"");
  out.measured = (*t)["measured"].value_or(std::string());
  if (out.measured.empty())
    throw PlanError(out.where + ": key '" + profile + "." + id + ".measured' must give the numbers behind it");
  out.found = true;
  return out;
}

}  // namespace granseg::figures
