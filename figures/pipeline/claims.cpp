#include "figures/pipeline/claims.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include "analysis/tables.hpp"
#include "figures/pipeline/figure_tables.hpp"

namespace granseg::figures {
namespace {

using analysis::Table;

struct ClaimsFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct DataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string fmt(double v) { return analysis::significant(v, 4); }
std::string pm(double v, double e) { return fmt(v) + " +- " + fmt(e); }

// A figure's data: the blocks of one file, found by their kind and keys.
struct Data {
  std::string path;
  std::vector<Table> tables;

  static Data load(const std::string& path) {
    if (!std::filesystem::exists(path))
      throw DataError("no data table " + path + " (run `make " + std::filesystem::path(path).stem().stem().string() +
                      "` first)");
    return {path, analysis::read_tables(path)};
  }
  std::vector<const Table*> blocks(const std::string& kind) const {
    std::vector<const Table*> out;
    for (const auto& t : tables)
      if (const std::string* k = t.key(layout::kBlock); k && *k == kind) out.push_back(&t);
    return out;
  }
  const Table& block(const std::string& kind) const {
    const auto all = blocks(kind);
    if (all.empty()) throw DataError(path + ": no block '" + kind + "'");
    return *all.front();
  }
  // The block of a kind whose key C is nearest c (within 1e-3, the tables' rounding).
  const Table& block_at(const std::string& kind, double c) const {
    for (const Table* t : blocks(kind))
      if (std::abs(t->number(layout::kC, path) - c) < 1e-3) return *t;
    throw DataError(path + ": no block '" + kind + "' at C = " + fmt(c));
  }
  const Table& series(const std::string& name) const {
    for (const Table* t : blocks(layout::kSeriesBlock))
      if (const std::string* s = t->key(layout::kSeries); s && *s == name) return *t;
    throw DataError(path + ": no series '" + name + "'");
  }
};

// A row of a saturation series, by column name.
struct SatPoint {
  double x, late, late_error, start, start_error, index, index_error;
};
std::vector<SatPoint> points(const Table& t, const std::string& source) {
  const auto x = t.column("x", source), late = t.column("late", source), le = t.column("late_error", source),
             start = t.column("start", source), se = t.column("start_error", source),
             index = t.column("segregation_index", source), ie = t.column("segregation_index_error", source);
  std::vector<SatPoint> out;
  for (std::size_t i = 0; i < x.size(); ++i) out.push_back({x[i], late[i], le[i], start[i], se[i], index[i], ie[i]});
  if (out.empty()) throw DataError(source + ": a series without points");
  return out;
}
const SatPoint& point_at(const std::vector<SatPoint>& ps, double x, const std::string& source) {
  for (const auto& p : ps)
    if (std::abs(p.x - x) < 1e-3) return p;
  throw DataError(source + ": no point at " + fmt(x));
}

// One figure's claim being judged: its entry of claims.toml and the results so far.
class Judge {
 public:
  Judge(const toml::table& file, const std::string& id, const std::string& profile, const std::string& claims_file)
      : id_(id), profile_(profile), file_(claims_file) {
    const toml::table* d = file["defaults"].as_table();
    const toml::table* f = file[id].as_table();
    if (!d) throw ClaimsFileError(claims_file + ": no [defaults] table");
    if (!f) throw ClaimsFileError(claims_file + ": no claim for " + id);
    defaults_ = *d;
    result.claim = (*f)["quote"].value_or(std::string());
    const toml::array* conds = (*f)["conditions"].as_array();
    if (!conds) throw ClaimsFileError(claims_file + ": " + id + " has no conditions");
    for (const auto& c : *conds) {
      const toml::table* t = c.as_table();
      const auto name = t ? (*t)["id"].value<std::string>() : std::nullopt;
      if (!name) throw ClaimsFileError(claims_file + ": a condition of " + id + " without an id");
      conditions_[*name] = *t;
      order_.push_back(*name);
    }
  }

  // A number of the condition's entry, else of [defaults].
  double param(const std::string& condition, const std::string& name) const {
    const auto& c = condition_table(condition);
    if (auto v = c[name].value<double>()) return *v;
    if (auto v = defaults_[name].value<double>()) return *v;
    throw ClaimsFileError(file_ + ": " + id_ + "." + condition + " has no number '" + name + "' (nor [defaults])");
  }

  // Whether the condition applies at this profile (its `profiles` list, when it has one).
  bool applies(const std::string& condition) const {
    const toml::array* p = condition_table(condition)["profiles"].as_array();
    if (!p) return true;
    for (const auto& e : *p)
      if (e.value<std::string>() == profile_) return true;
    return false;
  }

  void record(const std::string& condition, bool passed, const std::string& measured) {
    if (!applies(condition)) return;
    evaluated_.insert(condition);
    result.conditions.push_back(
        {condition, condition_table(condition)["reading"].value_or(std::string()), passed, measured});
  }

  ClaimResult finish() {
    for (const auto& name : order_)
      if (applies(name) && !evaluated_.count(name))
        throw ClaimsFileError(file_ + ": " + id_ + "." + name + " is not a condition the code checks");
    result.passed = !result.conditions.empty();
    for (const auto& c : result.conditions) {
      result.passed = result.passed && c.passed;
      result.measured +=
          (result.measured.empty() ? "" : "; ") + c.id + " " + (c.passed ? "ok" : "FAILS") + ": " + c.measured;
    }
    return result;
  }

  ClaimResult result;

 private:
  const toml::table& condition_table(const std::string& condition) const {
    const auto it = conditions_.find(condition);
    if (it == conditions_.end())
      throw ClaimsFileError(file_ + ": " + id_ + " has no condition '" + condition + "' (the code checks it)");
    return it->second;
  }
  std::string id_, profile_, file_;
  toml::table defaults_;
  std::map<std::string, toml::table> conditions_;
  std::vector<std::string> order_;
  std::set<std::string> evaluated_;
};

// The error models of claims.toml's header.
bool rises(double late, double late_error, double start, double start_error, double z) {
  return late - start > z * std::hypot(late_error, start_error);
}
bool flat(double late, double late_error, double start, double start_error, double z) {
  return std::abs(late - start) < z * std::hypot(late_error, start_error);
}
bool agrees(double ours, double error, double paper, double paper_error, double z) {
  return std::abs(ours - paper) < z * std::hypot(error, paper_error);
}

// Segregation on the scale from the mixed start (0) to one close-packed cluster (1).
struct Segregation {
  double index, error;
  bool segregated(double threshold, double z) const { return index >= threshold && index > z * error; }
  bool mixed(double threshold) const { return index < threshold; }
  std::string text() const { return "segregation index " + pm(index, error); }
};
Segregation segregation_of(const SatPoint& p) { return {p.index, p.index_error}; }
Segregation segregation_of(const Table& domains, const std::string& source) {
  const double start = domains.number(layout::kStart, source), late = domains.number(layout::kLate, source);
  const double range = domains.number(layout::kOneCluster, source) - start;
  return {(late - start) / range,
          std::hypot(domains.number(layout::kLateError, source), domains.number(layout::kStartError, source)) /
              std::abs(range)};
}

void segregated_condition(Judge& j, const std::string& id, const Segregation& s) {
  j.record(id, s.segregated(j.param(id, "segregation_index"), j.param(id, "z_rise")),
           s.text() + " (segregated from " + fmt(j.param(id, "segregation_index")) + ")");
}
void mixed_condition(Judge& j, const std::string& id, const Segregation& s) {
  j.record(id, s.mixed(j.param(id, "segregation_index")),
           s.text() + " (mixed below " + fmt(j.param(id, "segregation_index")) + ")");
}

// A domain measure's start and late window means from a run's domain block.
struct Window {
  double start, start_error, late, late_error;
};
Window window(const Table& t, const std::string& measure, const std::string& source) {
  return {t.number(measure + "_start", source), t.number(measure + "_start_error", source),
          t.number(measure + "_late", source), t.number(measure + "_late_error", source)};
}

// --- the figures ---------------------------------------------------------------------------

void fig1(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig1.summary.dat");
  const Table& w = d.block(layout::kWBlock);
  const Table& dom = d.block(layout::kDomainsBlock);
  auto est = [&](const Table& t) {
    return Window{t.number(layout::kStart, d.path), t.number(layout::kStartError, d.path),
                  t.number(layout::kLate, d.path), t.number(layout::kLateError, d.path)};
  };
  const Window wv = est(w), av = est(dom);
  j.record("W_grows", rises(wv.late, wv.late_error, wv.start, wv.start_error, j.param("W_grows", "z_rise")),
           "W " + fmt(wv.start) + " -> " + pm(wv.late, std::hypot(wv.late_error, wv.start_error)) + " m");
  j.record("area_grows", rises(av.late, av.late_error, av.start, av.start_error, j.param("area_grows", "z_rise")),
           "available area " + fmt(av.start) + " -> " + pm(av.late, std::hypot(av.late_error, av.start_error)));
  segregated_condition(j, "segregated", segregation_of(dom, d.path));
}

void fig2(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig2.summary.dat");
  const Table& gas = d.block_at(layout::kDomainsBlock, j.param("gas_mixed", "C"));
  mixed_condition(j, "gas_mixed", segregation_of(gas, d.path));
  const Table& liquid = d.block_at(layout::kDomainsBlock, j.param("liquid_domains", "C"));
  segregated_condition(j, "liquid_domains", segregation_of(liquid, d.path));
  const Window la = window(liquid, "anisotropy", d.path);
  const double z = j.param("liquid_slightly_anisotropic", "z_rise"),
               stripe = j.param("liquid_slightly_anisotropic", "stripe_anisotropy");
  j.record("liquid_slightly_anisotropic", la.late > 1 + z * la.late_error && la.late < stripe,
           "late anisotropy " + pm(la.late, la.late_error) + " (start " + fmt(la.start) + ")");
  const Table& stripes = d.block_at(layout::kDomainsBlock, j.param("stripes", "C"));
  const Window sa = window(stripes, "anisotropy", d.path);
  const Segregation ss = segregation_of(stripes, d.path);
  j.record("stripes",
           ss.segregated(j.param("stripes", "segregation_index"), j.param("stripes", "z_rise")) &&
               sa.late >= j.param("stripes", "stripe_anisotropy"),
           ss.text() + ", late anisotropy " + pm(sa.late, sa.late_error) + " (stripes from " +
               fmt(j.param("stripes", "stripe_anisotropy")) + ")");
}

struct Curve {
  double c, start, start_error, late, late_error;
};
std::vector<Curve> curves(const Data& d) {
  std::vector<Curve> out;
  for (const Table* t : d.blocks(layout::kCurveBlock))
    out.push_back({t->number(layout::kC, d.path), t->number(layout::kStart, d.path),
                   t->number(layout::kStartError, d.path), t->number(layout::kLate, d.path),
                   t->number(layout::kLateError, d.path)});
  if (out.empty()) throw DataError(d.path + ": no curves");
  std::sort(out.begin(), out.end(), [](const Curve& a, const Curve& b) { return a.c < b.c; });
  return out;
}
std::string curve_text(const Curve& c) {
  return "C = " + fmt(c.c) + ": " + pm(c.start, c.start_error) + " -> " + pm(c.late, c.late_error);
}

void flat_then_rise(Judge& j, const std::vector<Curve>& cs) {
  const Curve &low = cs.front(), &high = cs.back();
  j.record("lowest_flat", flat(low.late, low.late_error, low.start, low.start_error, j.param("lowest_flat", "z_rise")),
           curve_text(low));
  j.record("highest_rises",
           rises(high.late, high.late_error, high.start, high.start_error, j.param("highest_rises", "z_rise")),
           curve_text(high));
}

void fig3(Judge& j, const std::string& dir) { flat_then_rise(j, curves(Data::load(dir + "/fig3.dat"))); }

void fig4(Judge& j, const std::string& dir) {
  const auto cs = curves(Data::load(dir + "/fig4.dat"));
  flat_then_rise(j, cs);
  int inversions = 0;
  std::string lates;
  const double z = j.param("ordered", "z_rise");
  for (std::size_t i = 0; i < cs.size(); ++i) {
    lates += (i ? ", " : "") + fmt(cs[i].late);
    if (i > 0 && cs[i].late < cs[i - 1].late - z * std::hypot(cs[i].late_error, cs[i - 1].late_error)) ++inversions;
  }
  j.record("ordered", inversions == 0,
           "late values by C: " + lates + " (" + std::to_string(inversions) + " inversions)");
  if (j.applies("rise_at_0.717")) {
    const double c = j.param("rise_at_0.717", "C");
    const auto it = std::find_if(cs.begin(), cs.end(), [c](const Curve& k) { return std::abs(k.c - c) < 1e-3; });
    if (it == cs.end()) throw DataError("fig4: no curve at C = " + fmt(c));
    const double rise = it->late - it->start, error = std::hypot(it->late_error, it->start_error);
    j.record("rise_at_0.717",
             agrees(rise, error, j.param("rise_at_0.717", "paper_rise"), j.param("rise_at_0.717", "paper_error"),
                    j.param("rise_at_0.717", "z_agree")),
             "rise " + pm(rise, error) + " against the paper's " +
                 pm(j.param("rise_at_0.717", "paper_rise"), j.param("rise_at_0.717", "paper_error")));
  }
}

double key_or_nan(const Table& t, const std::string& name, const std::string& source) {
  return t.key(name) ? t.number(name, source) : NAN;
}

void fig5(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig5.dat");
  const Table& s = d.series(layout::kMainSeries);
  const auto ps = points(s, d.path);
  const SatPoint &low = ps.front(), &high = ps.back();
  j.record("rises", rises(high.late, high.late_error, low.late, low.late_error, j.param("rises", "z_rise")),
           "W_sat " + pm(low.late, low.late_error) + " m (C = " + fmt(low.x) + ") -> " +
               pm(high.late, high.late_error) + " m (C = " + fmt(high.x) + ")");
  const bool sqrt_ok = key_or_nan(s, "sqrt_ok", d.path) == 1, sig_ok = key_or_nan(s, "sigmoid_ok", d.path) == 1;
  {
    const double ct = sqrt_ok ? s.number("sqrt_C_t", d.path) : NAN,
                 e = sqrt_ok ? s.number("sqrt_C_t_err", d.path) : NAN;
    j.record("sqrt_onset",
             sqrt_ok && agrees(ct, e, j.param("sqrt_onset", "paper"), j.param("sqrt_onset", "paper_error"),
                               j.param("sqrt_onset", "z_agree")),
             sqrt_ok ? "square-root C_t = " + pm(ct, e) : std::string("square-root fit failed"));
  }
  {
    const double on = sig_ok ? s.number("sigmoid_onset", d.path) : NAN,
                 e = sig_ok ? s.number("sigmoid_onset_err", d.path) : NAN;
    j.record("half_slope_onset",
             sig_ok && agrees(on, e, j.param("half_slope_onset", "paper"), j.param("half_slope_onset", "paper_error"),
                              j.param("half_slope_onset", "z_agree")),
             sig_ok ? "half-slope onset " + pm(on, e) + " (sigmoid C_t = " +
                          pm(s.number("sigmoid_C_t", d.path), s.number("sigmoid_C_t_err", d.path)) + ", width " +
                          fmt(s.number("sigmoid_width", d.path)) + ")"
                    : std::string("sigmoid fit failed"));
  }
  {
    // Slopes between points at least `baseline` apart in C (a scan step; a closer pair is
    // joined with the next), with their errors from the points'.
    const double baseline = j.param("slow_fast_slow", "baseline");
    struct Slope {
      double value, error, from, to;
    };
    std::vector<Slope> slopes;
    for (std::size_t i = 0; i + 1 < ps.size();) {
      std::size_t k = i + 1;
      while (k + 1 < ps.size() && ps[k].x - ps[i].x < baseline - 1e-9) ++k;
      const double dx = ps[k].x - ps[i].x;
      slopes.push_back(
          {(ps[k].late - ps[i].late) / dx, std::hypot(ps[k].late_error, ps[i].late_error) / dx, ps[i].x, ps[k].x});
      i = k;
    }
    // A last pair closer than the baseline: the last slope runs from the last point down to the
    // nearest point at least a baseline below it.
    if (!slopes.empty() && slopes.back().to - slopes.back().from < baseline - 1e-9 && ps.size() > 2) {
      std::size_t i = ps.size() - 2;
      while (i > 0 && ps.back().x - ps[i].x < baseline - 1e-9) --i;
      const double dx = ps.back().x - ps[i].x;
      slopes.back() = {(ps.back().late - ps[i].late) / dx, std::hypot(ps.back().late_error, ps[i].late_error) / dx,
                       ps[i].x, ps.back().x};
    }
    const auto top =
        static_cast<std::size_t>(std::max_element(slopes.begin(), slopes.end(),
                                                  [](const Slope& a, const Slope& b) { return a.value < b.value; }) -
                                 slopes.begin());
    const double z = j.param("slow_fast_slow", "z_rise");
    auto below = [&](std::size_t k) {
      return slopes[top].value - slopes[k].value > z * std::hypot(slopes[top].error, slopes[k].error);
    };
    const bool ok = slopes.size() >= 3 && top > 0 && top + 1 < slopes.size() && below(0) && below(slopes.size() - 1);
    auto text = [&](const Slope& sl) {
      return pm(sl.value, sl.error) + " (C = " + fmt(sl.from) + "-" + fmt(sl.to) + ")";
    };
    j.record("slow_fast_slow", ok,
             "slopes (m per unit C): first " + text(slopes.front()) + ", steepest " + text(slopes[top]) + ", last " +
                 text(slopes.back()));
  }
  {
    const double margin = j.param("sigmoid_better", "aic_margin");
    const double aic_sqrt = sqrt_ok ? s.number("sqrt_chi2", d.path) + 2 * 3 : NAN;
    const double aic_sig = sig_ok ? s.number("sigmoid_chi2", d.path) + 2 * 4 : NAN;
    j.record(
        "sigmoid_better", sqrt_ok && sig_ok && aic_sqrt - aic_sig > margin,
        "chi^2 sqrt " +
            (sqrt_ok ? fmt(s.number("sqrt_chi2", d.path)) + " / " + fmt(s.number("sqrt_dof", d.path)) : "(failed)") +
            ", sigmoid " +
            (sig_ok ? fmt(s.number("sigmoid_chi2", d.path)) + " / " + fmt(s.number("sigmoid_dof", d.path))
                    : "(failed)") +
            ": AIC difference " + fmt(aic_sqrt - aic_sig) + " (pooled relative scatter " +
            fmt(key_or_nan(s, layout::kPooledLateScatter, d.path)) + ", " +
            fmt(key_or_nan(s, layout::kPooledDof, d.path)) + " dof)");
  }
}

void fig6(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig6.dat");
  const auto ps = points(d.series(layout::kMainSeries), d.path);
  const SatPoint &low = ps.front(), &high = ps.back();
  j.record("rises", rises(high.late, high.late_error, low.late, low.late_error, j.param("rises", "z_rise")),
           "area_sat " + pm(low.late, low.late_error) + " (C = " + fmt(low.x) + ") -> " +
               pm(high.late, high.late_error) + " (C = " + fmt(high.x) + ")");
  const SatPoint& driven = point_at(ps, j.param("segregated_driven", "C"), d.path);
  segregated_condition(j, "segregated_driven", segregation_of(driven));
  const auto undriven = points(d.series("no oscillation"), d.path);
  const SatPoint& still = point_at(undriven, j.param("still_mixed", "C"), d.path);
  const Segregation st = segregation_of(still);
  j.record("still_mixed",
           st.mixed(j.param("still_mixed", "segregation_index")) &&
               rises(driven.late, driven.late_error, still.late, still.late_error, j.param("still_mixed", "z_rise")),
           "no oscillation: " + fmt(still.start) + " -> " + pm(still.late, still.late_error) + ", " + st.text() +
               "; driven " + pm(driven.late, driven.late_error));
}

struct PeakRow {
  double c, position, height, width, significance;
};
// The peaks of one cell rule (0 the paper's, 1 clipped to the box) that stand out of the
// histogram by layout::kPeakSignificance standard errors.
std::vector<PeakRow> significant_peaks(const Data& d, int rule) {
  const Table& t = d.block(layout::kPeaksBlock);
  const auto c = t.column("C", d.path), r = t.column("rule", d.path), pos = t.column("position", d.path),
             h = t.column("height", d.path), w = t.column("width_3/4", d.path), sig = t.column("significance", d.path);
  std::vector<PeakRow> out;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (r[i] == rule && sig[i] >= layout::kPeakSignificance) out.push_back({c[i], pos[i], h[i], w[i], sig[i]});
  return out;
}
std::vector<double> compacities_of(const Data& d) {
  std::vector<double> cs;
  for (const Table* t : d.blocks(layout::kHistogramBlock)) cs.push_back(t->number(layout::kC, d.path));
  if (cs.empty()) throw DataError(d.path + ": no histograms");
  std::sort(cs.begin(), cs.end());
  return cs;
}
std::vector<PeakRow> peaks_at(const std::vector<PeakRow>& all, double c) {
  std::vector<PeakRow> out;
  for (const auto& p : all)
    if (std::abs(p.c - c) < 1e-3) out.push_back(p);
  return out;
}
std::string peaks_text(const std::vector<PeakRow>& ps) {
  std::string s;
  for (const auto& p : ps) s += (s.empty() ? "" : ", ") + fmt(p.position) + " (" + fmt(p.significance) + " sigma)";
  return s.empty() ? "none" : s;
}
bool any_below(const std::vector<PeakRow>& ps, double x) {
  return std::any_of(ps.begin(), ps.end(), [x](const PeakRow& p) { return p.position < x; });
}
bool any_above(const std::vector<PeakRow>& ps, double x) {
  return std::any_of(ps.begin(), ps.end(), [x](const PeakRow& p) { return p.position >= x; });
}

// Figs. 7 and 8 are judged on the paper's cell rule; each condition's text also gives the verdict
// with the cells clipped to the box, so that a result resting on the cells that reach past the
// walls shows as such.
std::string with_clipped(bool paper, bool clipped, const std::string& text) {
  return text + (paper == clipped ? " (the same with clipped cells)"
                 : clipped        ? " (passes with clipped cells)"
                                  : " (fails with clipped cells)");
}

// Each condition's verdict and text under one cell rule (0 the paper's, 1 clipped).
struct RuleVerdicts {
  bool pass[3] = {false, false, false};
  std::string text[3];
};
void record_both_rules(Judge& j, const std::array<const char*, 3>& ids,
                       const std::function<RuleVerdicts(int)>& judge_rule) {
  const RuleVerdicts paper = judge_rule(0), clipped = judge_rule(1);
  for (int k = 0; k < 3; ++k)
    j.record(ids[k], paper.pass[k], with_clipped(paper.pass[k], clipped.pass[k], paper.text[k]));
}

void fig7(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig7.dat");
  const auto cs = compacities_of(d);
  const double low_density = j.param("lowest_low_peak_only", "low_density");
  const double high = j.param("highest_main_peak_high", "low_density");
  record_both_rules(j, {"lowest_low_peak_only", "crossover_two_peaks", "highest_main_peak_high"}, [&](int rule) {
    RuleVerdicts v;
    const auto all = significant_peaks(d, rule);
    const auto lowest = peaks_at(all, cs.front());
    v.pass[0] = !lowest.empty() && !any_above(lowest, low_density);
    std::string both;
    for (std::size_t k = 1; k + 1 < cs.size(); ++k) {
      const auto ps = peaks_at(all, cs[k]);
      if (any_below(ps, low_density) && any_above(ps, low_density)) both += (both.empty() ? "" : ", ") + fmt(cs[k]);
    }
    v.pass[1] = !both.empty();
    const Table& top = d.block_at(layout::kHistogramBlock, cs.back());
    const std::string suffix = rule == 0 ? "" : "_clipped";
    const double main = top.number(std::string(layout::kMainPeak) + suffix, d.path);
    const double share = top.number(std::string(layout::kMainPeakShare) + suffix, d.path);
    v.pass[2] = main >= high;
    v.text[0] = "C = " + fmt(cs.front()) + ": peaks at " + peaks_text(lowest);
    v.text[1] = both.empty() ? "no intermediate C has both" : "both at C = " + both;
    v.text[2] =
        "C = " + fmt(cs.back()) + ": main peak at rho = " + fmt(main) + " (" + fmt(100 * share) + " % of the c's)";
    return v;
  });
}

void fig8(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig8.dat");
  const auto cs = compacities_of(d);
  const double low_density = j.param("low_peak_always", "low_density");
  const double high = j.param("high_peak_at_high_C", "low_density");
  record_both_rules(j, {"low_peak_always", "high_peak_at_high_C", "two_peaks_at_high_C"}, [&](int rule) {
    RuleVerdicts v;
    const auto all = significant_peaks(d, rule);
    std::string missing, lows;
    for (double c : cs) {
      const auto ps = peaks_at(all, c);
      if (!any_below(ps, low_density)) missing += (missing.empty() ? "" : ", ") + fmt(c);
      double lowest = NAN;
      for (const auto& p : ps)
        if (p.position < low_density) lowest = std::isnan(lowest) ? p.position : std::min(lowest, p.position);
      lows += (lows.empty() ? "" : ", ") + fmt(lowest);
    }
    v.pass[0] = missing.empty();
    const auto top = peaks_at(all, cs.back());
    double rightmost = NAN;
    for (const auto& p : top) rightmost = std::isnan(rightmost) ? p.position : std::max(rightmost, p.position);
    v.pass[1] = rightmost >= high;
    v.pass[2] = any_below(top, low_density) && any_above(top, low_density);
    v.text[0] = missing.empty()
                    ? "low-density peak at rho = " + lows + " (C = " + fmt(cs.front()) + " ... " + fmt(cs.back()) + ")"
                    : "none at C = " + missing;
    v.text[1] = "C = " + fmt(cs.back()) + ": rightmost peak at " + fmt(rightmost);
    v.text[2] = "C = " + fmt(cs.back()) + ": peaks at " + peaks_text(top);
    return v;
  });
}

std::string points_text(const std::vector<SatPoint>& ps) {
  std::string s;
  for (const auto& p : ps)
    s += (s.empty() ? "" : ", ") + fmt(p.x) + ": " + fmt(p.start) + " -> " + pm(p.late, p.late_error) + " (index " +
         fmt(p.index) + ")";
  return s;
}

void fig9(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig9.dat");
  const auto low = points(d.series("sigma -> 0.1 sigma"), d.path), standard = points(d.series("standard"), d.path);
  bool all = true;
  for (const auto& p : low)
    all = all && segregation_of(p).segregated(j.param("all_segregated", "segregation_index"),
                                              j.param("all_segregated", "z_rise"));
  j.record("all_segregated", all, "low noise " + points_text(low));
  bool not_below = true;
  for (const auto& s : standard) {
    const SatPoint& l = point_at(low, s.x, d.path);
    not_below = not_below && !rises(s.late, s.late_error, l.late, l.late_error, j.param("noise_prevents", "z_rise"));
  }
  const bool standard_mixed = segregation_of(standard.front()).mixed(j.param("noise_prevents", "segregation_index"));
  j.record("noise_prevents", standard_mixed && not_below, "standard noise " + points_text(standard));
}

void mixed_then_segregated(Judge& j, const std::string& dir, const std::string& id) {
  const Data d = Data::load(dir + "/" + id + ".dat");
  const auto ps = points(d.series(layout::kMainSeries), d.path);
  mixed_condition(j, "mixed_low", segregation_of(ps.front()));
  segregated_condition(j, "segregated_high", segregation_of(ps.back()));
  j.result.conditions.back().measured += "; " + points_text(ps);
}

void fig11(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig11.dat");
  const auto ps = points(d.series(layout::kMainSeries), d.path);
  segregated_condition(j, "segregated_low_noise", segregation_of(ps.front()));
  mixed_condition(j, "mixed_high_noise", segregation_of(ps.back()));
  j.record(
      "falls",
      rises(ps.front().late, ps.front().late_error, ps.back().late, ps.back().late_error, j.param("falls", "z_rise")),
      points_text(ps));
}

void fig13(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig13.summary.dat");
  const Table& dom = d.block(layout::kDomainsBlock);
  segregated_condition(j, "segregated", segregation_of(dom, d.path));
  const Window x = window(dom, "wall_density_x", d.path), y = window(dom, "wall_density_y", d.path);
  const double level = j.param("at_walls", "wall_congregation");
  auto congregated = [&](const Window& w) { return w.late >= level; };
  j.record("at_walls", congregated(x) || congregated(y),
           "wall-strip density / bulk: x walls " + fmt(x.start) + " -> " + pm(x.late, x.late_error) + ", y walls " +
               fmt(y.start) + " -> " + pm(y.late, y.late_error));
}

void fig14(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig14.summary.dat");
  const Table& dom = d.block(layout::kDomainsBlock);
  segregated_condition(j, "segregated", segregation_of(dom, d.path));
  const Window x = window(dom, "wall_density_x", d.path), y = window(dom, "wall_density_y", d.path);
  j.record("not_at_y_walls", y.late < j.param("not_at_y_walls", "wall_congregation"),
           "y walls " + fmt(y.start) + " -> " + pm(y.late, y.late_error));
  j.record("not_at_x_walls", x.late < j.param("not_at_x_walls", "wall_congregation"),
           "x walls " + fmt(x.start) + " -> " + pm(x.late, x.late_error));
}

void fig15(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig15.summary.dat");
  const Table& dom = d.block(layout::kDomainsBlock);
  segregated_condition(j, "segregated", segregation_of(dom, d.path));
  const Window g = window(dom, "groups", d.path), a = window(dom, "wall_attached_fraction", d.path);
  j.record("groups", g.late >= 2,
           "late groups of " + fmt(dom.number(layout::kGroupSizeKey, d.path)) + "+ c's: " + pm(g.late, g.late_error));
  const double z = j.param("some_at_walls", "z_rise");
  j.record("some_at_walls", a.late - z * a.late_error > 0 && a.late + z * a.late_error < 1,
           "late fraction of grouped c's in wall-attached groups " + pm(a.late, a.late_error));
}

using Check = std::function<void(Judge&, const std::string&)>;

const std::map<std::string, Check>& checks() {
  static const std::map<std::string, Check> all = {
      {"fig1", fig1},   {"fig2", fig2},
      {"fig3", fig3},   {"fig4", fig4},
      {"fig5", fig5},   {"fig6", fig6},
      {"fig7", fig7},   {"fig8", fig8},
      {"fig9", fig9},   {"fig10", [](Judge& j, const std::string& d) { mixed_then_segregated(j, d, "fig10"); }},
      {"fig11", fig11}, {"fig12", [](Judge& j, const std::string& d) { mixed_then_segregated(j, d, "fig12"); }},
      {"fig13", fig13}, {"fig14", fig14},
      {"fig15", fig15},
  };
  return all;
}

toml::table parse_claims(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ClaimsFileError(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

}  // namespace

ClaimResult check_claim(const std::string& id, const std::string& dir, const std::string& profile,
                        const std::string& claims_file) {
  const auto it = checks().find(id);
  if (it == checks().end()) return {false, "no claim defined for " + id, "", {}};
  const toml::table file = parse_claims(claims_file);
  Judge judge(file, id, profile, claims_file);
  try {
    it->second(judge, dir);
  } catch (const ClaimsFileError&) { throw; } catch (const std::exception& e) {
    ClaimResult r = judge.result;
    r.passed = false;
    r.measured = std::string("data table unreadable: ") + e.what();
    return r;
  }
  return judge.finish();
}

}  // namespace granseg::figures
