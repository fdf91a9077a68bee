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

#include "analysis/fits.hpp"
#include "analysis/tables.hpp"
#include "figures/pipeline/figure_tables.hpp"
#include "sim/toml_read.hpp"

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

  void record(const std::string& condition, Outcome outcome, const std::string& measured) {
    if (!applies(condition)) return;
    evaluated_.insert(condition);
    result.conditions.push_back(
        {condition, condition_table(condition)["reading"].value_or(std::string()), outcome, measured});
  }

  ClaimResult finish() {
    for (const auto& name : order_)
      if (applies(name) && !evaluated_.count(name))
        throw ClaimsFileError(file_ + ": " + id_ + "." + name + " is not a condition the code checks");
    result.passed = !result.conditions.empty();
    for (const auto& c : result.conditions) {
      result.passed = result.passed && c.holds();
      result.measured +=
          (result.measured.empty() ? "" : "; ") + c.id + " " + outcome_name(c.outcome) + ": " + c.measured;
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

double key_or_nan(const Table& t, const std::string& name, const std::string& source) {
  return t.key(name) ? t.number(name, source) : NAN;
}

// --- the error models of claims.toml's header ----------------------------------------------

enum class Side { kAbove, kBelow };

// A statistic against a threshold: holds when it lies beyond the threshold on the claim's side
// by more than z errors, fails when it lies beyond it on the other side by more than z errors,
// and is unresolved when the threshold is within z errors of it.
Outcome beyond(double value, double error, double threshold, Side side, double z) {
  if (!std::isfinite(value)) return Outcome::kFails;
  const double margin = side == Side::kAbove ? value - threshold : threshold - value;
  const double band = std::isfinite(error) ? z * error : INFINITY;
  if (margin > band) return Outcome::kHolds;
  if (-margin > band) return Outcome::kFails;
  return Outcome::kUnresolved;
}
// A decision with no error of its own (a fit's criterion, a peak already tested for significance).
Outcome decided(bool holds) { return holds ? Outcome::kHolds : Outcome::kFails; }
// Every part must hold: one failing part fails the whole, else one unresolved leaves it unresolved.
Outcome all_of(std::initializer_list<Outcome> parts) {
  Outcome o = Outcome::kHolds;
  for (Outcome p : parts) {
    if (p == Outcome::kFails) return Outcome::kFails;
    if (p == Outcome::kUnresolved) o = Outcome::kUnresolved;
  }
  return o;
}
Outcome all_of(const std::vector<Outcome>& parts) {
  Outcome o = Outcome::kHolds;
  for (Outcome p : parts) o = all_of({o, p});
  return o;
}
// One part holding suffices: every part failing fails the whole.
Outcome any_of(const std::vector<Outcome>& parts) {
  Outcome o = Outcome::kFails;
  for (Outcome p : parts) {
    if (p == Outcome::kHolds) return Outcome::kHolds;
    if (p == Outcome::kUnresolved) o = Outcome::kUnresolved;
  }
  return o;
}
// "agrees": the difference from the paper's number within z combined errors; unresolved where
// our own error exceeds the paper's resolution (the data could not tell a disagreement there).
Outcome agrees(double ours, double error, double paper, double paper_error, double z) {
  if (!std::isfinite(ours) || !std::isfinite(error)) return Outcome::kFails;
  if (std::abs(ours - paper) > z * std::hypot(error, paper_error)) return Outcome::kFails;
  return error <= paper_error ? Outcome::kHolds : Outcome::kUnresolved;
}

// A weighted straight line through (x, y +- e): its slope and the slope's error.
struct Trend {
  double slope = NAN, error = NAN;
  std::string text(const std::string& unit) const {
    return std::isfinite(slope) ? "slope " + pm(slope, error) + unit : std::string("no fit");
  }
};
Trend trend(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& e) {
  const analysis::FitResult f = analysis::fit_line(x, y, e);
  if (!f.converged) return {};
  return {f.parameter("b").value, f.parameter("b").error};
}

// Segregation on the scale from the mixed start (0) to one close-packed cluster (1).
struct Segregation {
  double index, error;
  std::string text() const { return "segregation index " + pm(index, error); }
};
Segregation segregation_of(const SatPoint& p) { return {p.index, p.index_error}; }
Segregation segregation_of(double start, double start_error, double late, double late_error, double one_cluster) {
  const double range = one_cluster - start;
  return {(late - start) / range, std::hypot(late_error, start_error) / std::abs(range)};
}
Segregation segregation_of(const Table& block, const std::string& source) {
  return segregation_of(block.number(layout::kStart, source), block.number(layout::kStartError, source),
                        block.number(layout::kLate, source), block.number(layout::kLateError, source),
                        block.number(layout::kOneCluster, source));
}

// Segregated: the index at or above the threshold by z_resolve errors, and its rise from the
// mixed start significant by z_rise. Mixed: below the threshold by z_resolve errors.
Outcome segregated(const Judge& j, const std::string& id, const Segregation& s) {
  return all_of({beyond(s.index, s.error, j.param(id, "segregation_index"), Side::kAbove, j.param(id, "z_resolve")),
                 beyond(s.index, s.error, 0.0, Side::kAbove, j.param(id, "z_rise"))});
}
Outcome mixed(const Judge& j, const std::string& id, const Segregation& s) {
  return beyond(s.index, s.error, j.param(id, "segregation_index"), Side::kBelow, j.param(id, "z_resolve"));
}
void segregated_condition(Judge& j, const std::string& id, const Segregation& s) {
  j.record(id, segregated(j, id, s), s.text() + " (segregated from " + fmt(j.param(id, "segregation_index")) + ")");
}
void mixed_condition(Judge& j, const std::string& id, const Segregation& s) {
  j.record(id, mixed(j, id, s), s.text() + " (mixed below " + fmt(j.param(id, "segregation_index")) + ")");
}

// A domain measure's start and late window means from a run's domain block.
struct Window {
  double start, start_error, late, late_error;
  double rise() const { return late - start; }
  double rise_error() const { return std::hypot(late_error, start_error); }
  std::string text() const { return fmt(start) + " -> " + pm(late, late_error); }
};
Window window(const Table& t, const std::string& measure, const std::string& source) {
  return {t.number(measure + "_start", source), t.number(measure + "_start_error", source),
          t.number(measure + "_late", source), t.number(measure + "_late_error", source)};
}
// Above its mixed start by z_rise errors.
Outcome grown(const Judge& j, const std::string& id, const Window& w) {
  return beyond(w.rise(), w.rise_error(), 0.0, Side::kAbove, j.param(id, "z_rise"));
}

// W's coarsening: its rise from the mixed start against W's resolution (one pixel of the image it
// is measured on). Coarsened: above it by z_resolve errors and above 0 by z_rise; not coarsened:
// below it by z_resolve errors.
struct WRise {
  double rise, error, resolution;
  std::string text() const { return "W's rise " + pm(rise, error) + " m (resolution " + fmt(resolution) + " m)"; }
};
WRise w_rise(double start, double start_error, double late, double late_error, double resolution) {
  return {late - start, std::hypot(late_error, start_error), resolution};
}
Outcome coarsened(const Judge& j, const std::string& id, const WRise& w) {
  return all_of({beyond(w.rise, w.error, w.resolution, Side::kAbove, j.param(id, "z_resolve")),
                 beyond(w.rise, w.error, 0.0, Side::kAbove, j.param(id, "z_rise"))});
}
Outcome not_coarsened(const Judge& j, const std::string& id, const WRise& w) {
  return beyond(w.rise, w.error, w.resolution, Side::kBelow, j.param(id, "z_resolve"));
}

// --- the figures ---------------------------------------------------------------------------

void fig1(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig1.summary.dat");
  const Table& wb = d.block(layout::kWBlock);
  const WRise w = w_rise(wb.number(layout::kStart, d.path), wb.number(layout::kStartError, d.path),
                         wb.number(layout::kLate, d.path), wb.number(layout::kLateError, d.path),
                         wb.number(layout::kResolution, d.path));
  j.record("W_grows", coarsened(j, "W_grows", w),
           w.text() + ", W from " + fmt(wb.number(layout::kStart, d.path)) + " to " +
               fmt(wb.number(layout::kLate, d.path)) + " m");
  const Table& dom = d.block(layout::kDomainsBlock);
  segregated_condition(j, "segregated", segregation_of(dom, d.path));
  // Rapid, then slower: the available area's rate of rise over the run's first quarter above its
  // rate over the rest, by z_rise combined errors (window means of the area, as the start's).
  const Window a = window(dom, "available_area", d.path);
  const double q = dom.number("available_area_quarter", d.path),
               qe = dom.number("available_area_quarter_error", d.path);
  const double t0 = dom.number("start_time_s", d.path), tq = dom.number("quarter_time_s", d.path),
               tl = dom.number("late_time_s", d.path);
  const double early = (q - a.start) / (tq - t0), early_error = std::hypot(qe, a.start_error) / (tq - t0);
  const double late = (a.late - q) / (tl - tq), late_error = std::hypot(a.late_error, qe) / (tl - tq);
  // The two rates share the quarter window: its error enters both with opposite signs.
  const double diff_error = std::sqrt(std::pow(a.start_error / (tq - t0), 2) + std::pow(a.late_error / (tl - tq), 2) +
                                      std::pow(qe * (1 / (tq - t0) + 1 / (tl - tq)), 2));
  j.record("fast_then_slow", beyond(early - late, diff_error, 0.0, Side::kAbove, j.param("fast_then_slow", "z_rise")),
           "available area's rate " + pm(early, early_error) + " per s over " + fmt(t0) + "-" + fmt(tq) + " s, then " +
               pm(late, late_error) + " per s to " + fmt(tl) + " s");
}

void fig2(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig2.summary.dat");
  const Table& gas = d.block_at(layout::kDomainsBlock, j.param("gas_mixed", "C"));
  mixed_condition(j, "gas_mixed", segregation_of(gas, d.path));
  const Table& liquid = d.block_at(layout::kDomainsBlock, j.param("liquid_domains", "C"));
  segregated_condition(j, "liquid_domains", segregation_of(liquid, d.path));
  // Slight: grown from the mixed start's own anisotropy, and short of stripes.
  const Window la = window(liquid, "anisotropy", d.path);
  const std::string sl = "liquid_slightly_anisotropic";
  j.record(sl,
           all_of({grown(j, sl, la), beyond(la.late, la.late_error, j.param(sl, "stripe_anisotropy"), Side::kBelow,
                                            j.param(sl, "z_resolve"))}),
           "anisotropy " + la.text() + ", rise " + pm(la.rise(), la.rise_error()));
  const Table& stripes = d.block_at(layout::kDomainsBlock, j.param("stripes", "C"));
  const Window sa = window(stripes, "anisotropy", d.path);
  const Segregation ss = segregation_of(stripes, d.path);
  j.record(
      "stripes",
      all_of({segregated(j, "stripes", ss), beyond(sa.late, sa.late_error, j.param("stripes", "stripe_anisotropy"),
                                                   Side::kAbove, j.param("stripes", "z_resolve"))}),
      ss.text() + ", anisotropy " + sa.text() + " (stripes from " + fmt(j.param("stripes", "stripe_anisotropy")) + ")");
}

struct Curve {
  double c, start, start_error, late, late_error, one_cluster, resolution;
  Segregation segregation() const { return segregation_of(start, start_error, late, late_error, one_cluster); }
  WRise w() const { return w_rise(start, start_error, late, late_error, resolution); }
};
std::vector<Curve> curves(const Data& d) {
  std::vector<Curve> out;
  for (const Table* t : d.blocks(layout::kCurveBlock))
    out.push_back({t->number(layout::kC, d.path), t->number(layout::kStart, d.path),
                   t->number(layout::kStartError, d.path), t->number(layout::kLate, d.path),
                   t->number(layout::kLateError, d.path), key_or_nan(*t, layout::kOneCluster, d.path),
                   key_or_nan(*t, layout::kResolution, d.path)});
  if (out.empty()) throw DataError(d.path + ": no curves");
  std::sort(out.begin(), out.end(), [](const Curve& a, const Curve& b) { return a.c < b.c; });
  return out;
}
std::string curve_text(const Curve& c, bool w) {
  return "C = " + fmt(c.c) + ": " + pm(c.start, c.start_error) + " -> " + pm(c.late, c.late_error) + ", " +
         (w ? c.w().text() : c.segregation().text());
}

// The weighted trend of a value (with its error) against x, over the curves or points given.
template <class P, class X, class V>
Trend trend_of(const std::vector<P>& ps, X x_of, V value_of) {
  std::vector<double> x, y, e;
  for (const auto& p : ps) {
    const auto [value, error] = value_of(p);
    x.push_back(x_of(p));
    y.push_back(value);
    e.push_back(error);
  }
  return trend(x, y, e);
}
template <class P>
std::pair<double, double> late_of(const P& p) {
  return {p.late, p.late_error};
}
std::pair<double, double> index_of(const SatPoint& p) { return {p.index, p.index_error}; }

// Figs. 3 (W) and 4 (the available area): no coarsening at the lowest C, coarsening at the
// highest, a late value that increases with C.
void flat_then_rise(Judge& j, const std::vector<Curve>& cs, bool w, const std::string& unit) {
  const Curve &low = cs.front(), &high = cs.back();
  j.record("lowest_flat", w ? not_coarsened(j, "lowest_flat", low.w()) : mixed(j, "lowest_flat", low.segregation()),
           curve_text(low, w));
  j.record("highest_rises",
           w ? coarsened(j, "highest_rises", high.w()) : segregated(j, "highest_rises", high.segregation()),
           curve_text(high, w));
  const Trend t = trend_of(
      cs, [](const Curve& c) { return c.c; }, late_of<Curve>);
  j.record("increases_with_C", beyond(t.slope, t.error, 0.0, Side::kAbove, j.param("increases_with_C", "z_rise")),
           "late value against C: " + t.text(unit + " per unit C"));
}

void fig3(Judge& j, const std::string& dir) { flat_then_rise(j, curves(Data::load(dir + "/fig3.dat")), true, " m"); }

void fig4(Judge& j, const std::string& dir) {
  const auto cs = curves(Data::load(dir + "/fig4.dat"));
  flat_then_rise(j, cs, false, "");
  int inversions = 0;
  std::string lates;
  const double z = j.param("ordered", "z_rise");
  for (std::size_t i = 0; i < cs.size(); ++i) {
    lates += (i ? ", " : "") + fmt(cs[i].late);
    if (i > 0 && cs[i].late < cs[i - 1].late - z * std::hypot(cs[i].late_error, cs[i - 1].late_error)) ++inversions;
  }
  // The caption's "always remain in the same order": no late value below the next lower C's by
  // z_rise combined errors. An inversion is resolved; none, with these errors, is as far as the
  // data can tell.
  j.record("ordered", decided(inversions == 0),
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

void fig5(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig5.dat");
  const Table& s = d.series(layout::kMainSeries);
  const auto ps = points(s, d.path);
  const SatPoint &low = ps.front(), &high = ps.back();
  const WRise highest =
      w_rise(high.start, high.start_error, high.late, high.late_error, s.number(layout::kResolution, d.path));
  j.record("rises", coarsened(j, "rises", highest),
           "W_sat " + pm(low.late, low.late_error) + " m (C = " + fmt(low.x) + ") -> " +
               pm(high.late, high.late_error) + " m (C = " + fmt(high.x) + "), at the highest C " + highest.text());
  const bool sqrt_ok = key_or_nan(s, "sqrt_ok", d.path) == 1, sig_ok = key_or_nan(s, "sigmoid_ok", d.path) == 1;
  {
    const double ct = sqrt_ok ? s.number("sqrt_C_t", d.path) : NAN,
                 e = sqrt_ok ? s.number("sqrt_C_t_err", d.path) : NAN;
    j.record("sqrt_onset",
             agrees(ct, e, j.param("sqrt_onset", "paper"), j.param("sqrt_onset", "paper_error"),
                    j.param("sqrt_onset", "z_agree")),
             sqrt_ok ? "square-root C_t = " + pm(ct, e) : std::string("square-root fit failed"));
  }
  {
    const double on = sig_ok ? s.number("sigmoid_onset", d.path) : NAN,
                 e = sig_ok ? s.number("sigmoid_onset_err", d.path) : NAN;
    j.record("half_slope_onset",
             agrees(on, e, j.param("half_slope_onset", "paper"), j.param("half_slope_onset", "paper_error"),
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
    // The steepest interior, and the first and last below it by z_rise: held; the steepest at
    // an end, or an end slope above every interior one by z_rise: failed.
    const bool interior = slopes.size() >= 3 && top > 0 && top + 1 < slopes.size();
    Outcome o = Outcome::kUnresolved;
    if (interior && below(0) && below(slopes.size() - 1)) o = Outcome::kHolds;
    if (slopes.size() < 3 || !interior) o = Outcome::kFails;
    auto text = [&](const Slope& sl) {
      return pm(sl.value, sl.error) + " (C = " + fmt(sl.from) + "-" + fmt(sl.to) + ")";
    };
    j.record("slow_fast_slow", o,
             "slopes (m per unit C): first " + text(slopes.front()) + ", steepest " + text(slopes[top]) + ", last " +
                 text(slopes.back()));
  }
  {
    const double margin = j.param("sigmoid_better", "aic_margin");
    const double aic_sqrt = sqrt_ok ? s.number("sqrt_chi2", d.path) + 2 * 3 : NAN;
    const double aic_sig = sig_ok ? s.number("sigmoid_chi2", d.path) + 2 * 4 : NAN;
    j.record(
        "sigmoid_better", decided(sqrt_ok && sig_ok && aic_sqrt - aic_sig > margin),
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
  const Trend t = trend_of(
      ps, [](const SatPoint& p) { return p.x; }, late_of<SatPoint>);
  j.record("rises", beyond(t.slope, t.error, 0.0, Side::kAbove, j.param("rises", "z_rise")),
           "area_sat against C: " + t.text(" per unit C") + " (" + pm(ps.front().late, ps.front().late_error) +
               " at C = " + fmt(ps.front().x) + " -> " + pm(ps.back().late, ps.back().late_error) + " at " +
               fmt(ps.back().x) + ")");
  const SatPoint& driven = point_at(ps, j.param("segregated_driven", "C"), d.path);
  segregated_condition(j, "segregated_driven", segregation_of(driven));
  const auto undriven = points(d.series("no oscillation"), d.path);
  const SatPoint& still = point_at(undriven, j.param("still_mixed", "C"), d.path);
  const Segregation st = segregation_of(still);
  j.record("still_mixed",
           all_of({mixed(j, "still_mixed", st),
                   beyond(driven.late - still.late, std::hypot(driven.late_error, still.late_error), 0.0, Side::kAbove,
                          j.param("still_mixed", "z_rise"))}),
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
    j.record(ids[k], decided(paper.pass[k]), with_clipped(paper.pass[k], clipped.pass[k], paper.text[k]));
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
  const auto judge_rule = [&](int rule) {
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
  };
  // The low-density peak "always present": under both cell rules, so that a peak made by the
  // open cells at the walls alone does not count.
  const RuleVerdicts paper = judge_rule(0), clipped = judge_rule(1);
  j.record("low_peak_always", decided(paper.pass[0] && clipped.pass[0]),
           with_clipped(paper.pass[0], clipped.pass[0], paper.text[0]));
  for (int k = 1; k < 3; ++k)
    j.record(k == 1 ? "high_peak_at_high_C" : "two_peaks_at_high_C", decided(paper.pass[k]),
             with_clipped(paper.pass[k], clipped.pass[k], paper.text[k]));
}

std::string points_text(const std::vector<SatPoint>& ps) {
  std::string s;
  for (const auto& p : ps)
    s += (s.empty() ? "" : ", ") + fmt(p.x) + ": " + fmt(p.start) + " -> " + pm(p.late, p.late_error) + " (index " +
         pm(p.index, p.index_error) + ")";
  return s;
}

void fig9(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig9.dat");
  const auto low = points(d.series("sigma -> 0.1 sigma"), d.path), standard = points(d.series("standard"), d.path);
  std::vector<Outcome> each;
  for (const auto& p : low) each.push_back(segregated(j, "all_segregated", segregation_of(p)));
  j.record("all_segregated", all_of(each), "low noise " + points_text(low));
  // Noise prevents segregation: where the standard noise stays mixed (its lowest C), the low noise
  // is more segregated by the segregation threshold.
  const SatPoint& s = standard.front();
  const SatPoint& l = point_at(low, s.x, d.path);
  const double gain = l.index - s.index, gain_error = std::hypot(l.index_error, s.index_error);
  j.record("noise_prevents",
           all_of({mixed(j, "noise_prevents", segregation_of(s)),
                   beyond(gain, gain_error, j.param("noise_prevents", "segregation_index"), Side::kAbove,
                          j.param("noise_prevents", "z_resolve"))}),
           "C = " + fmt(s.x) + ": standard index " + pm(s.index, s.index_error) + ", low noise's higher by " +
               pm(gain, gain_error) + "; standard noise " + points_text(standard));
}

// Figs. 10 and 12: mixed at low C, segregated at high C, the index rising with C.
void mixed_then_segregated(Judge& j, const std::string& dir, const std::string& id) {
  const Data d = Data::load(dir + "/" + id + ".dat");
  const auto ps = points(d.series(layout::kMainSeries), d.path);
  mixed_condition(j, "mixed_low", segregation_of(ps.front()));
  segregated_condition(j, "segregated_high", segregation_of(ps.back()));
  const Trend t = trend_of(
      ps, [](const SatPoint& p) { return p.x; }, index_of);
  j.record("increases_with_C", beyond(t.slope, t.error, 0.0, Side::kAbove, j.param("increases_with_C", "z_rise")),
           "segregation index against C: " + t.text(" per unit C") + "; " + points_text(ps));
}

void fig11(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig11.dat");
  const auto ps = points(d.series(layout::kMainSeries), d.path);
  segregated_condition(j, "segregated_low_noise", segregation_of(ps.front()));
  mixed_condition(j, "mixed_high_noise", segregation_of(ps.back()));
  const Trend t = trend_of(
      ps, [](const SatPoint& p) { return std::log10(p.x); }, index_of);
  j.record(
      "falls", beyond(t.slope, t.error, 0.0, Side::kBelow, j.param("falls", "z_rise")),
      "segregation index against log10(sigma / sigma_standard): " + t.text(" per decade") + "; " + points_text(ps));
}

// Congregated at a wall: its strip's late density at least wall_congregation times the bulk's
// (by z_resolve errors), and grown from the mixed start (by z_rise errors), so that a start that
// already has its c's at the wall does not count.
Outcome congregated(const Judge& j, const std::string& id, const Window& w) {
  return all_of({beyond(w.late, w.late_error, j.param(id, "wall_congregation"), Side::kAbove, j.param(id, "z_resolve")),
                 grown(j, id, w)});
}

// Figs. 13 and 14 scan C (the paper gives none): segregated at some C of the scan, and each
// wall condition judged at every C that segregates (unresolved where none does: there is
// nothing to place at or off the walls).
struct WallCondition {
  std::string id;
  std::function<Outcome(const Window& x, const Window& y)> judge;
};
void where_segregated(Judge& j, const Data& d, const std::vector<WallCondition>& walls) {
  std::vector<Outcome> any;
  std::vector<std::vector<Outcome>> each(walls.size());
  std::string seg, at;
  for (const Table* dom : d.blocks(layout::kDomainsBlock)) {
    const std::string c = "C = " + fmt(dom->number(layout::kC, d.path));
    const Segregation s = segregation_of(*dom, d.path);
    const Outcome o = segregated(j, "segregated", s);
    any.push_back(o);
    seg += (seg.empty() ? "" : "; ") + c + ": " + s.text();
    if (o != Outcome::kHolds) continue;
    const Window x = window(*dom, "wall_density_x", d.path), y = window(*dom, "wall_density_y", d.path);
    for (std::size_t k = 0; k < walls.size(); ++k) each[k].push_back(walls[k].judge(x, y));
    at += (at.empty() ? "" : "; ") + c + ": x walls " + x.text() + ", y walls " + y.text();
  }
  if (any.empty()) throw DataError(d.path + ": no domain blocks");
  j.record("segregated", any_of(any), seg);
  for (std::size_t k = 0; k < walls.size(); ++k)
    j.record(walls[k].id, each[k].empty() ? Outcome::kUnresolved : all_of(each[k]),
             at.empty() ? "no compacity of the scan segregated" : "wall-strip density / bulk's, " + at);
}

void fig13(Judge& j, const std::string& dir) {
  where_segregated(j, Data::load(dir + "/fig13.summary.dat"),
                   {{"at_walls", [&](const Window& x, const Window& y) {
                       return any_of({congregated(j, "at_walls", x), congregated(j, "at_walls", y)});
                     }}});
}

void fig14(Judge& j, const std::string& dir) {
  auto off = [&](const std::string& id, const Window& w) {
    return beyond(w.late, w.late_error, j.param(id, "wall_congregation"), Side::kBelow, j.param(id, "z_resolve"));
  };
  where_segregated(j, Data::load(dir + "/fig14.summary.dat"),
                   {{"not_at_y_walls", [&](const Window&, const Window& y) { return off("not_at_y_walls", y); }},
                    {"not_at_x_walls", [&](const Window& x, const Window&) { return off("not_at_x_walls", x); }}});
}

void fig15(Judge& j, const std::string& dir) {
  const Data d = Data::load(dir + "/fig15.summary.dat");
  const Table& dom = d.block(layout::kDomainsBlock);
  segregated_condition(j, "segregated", segregation_of(dom, d.path));
  const Window g = window(dom, "groups", d.path), a = window(dom, "wall_attached_fraction", d.path);
  // Several groups, and more than the mixed start's chance ones.
  j.record("groups",
           all_of({beyond(g.late, g.late_error, j.param("groups", "min_groups"), Side::kAbove,
                          j.param("groups", "z_resolve")),
                   grown(j, "groups", g)}),
           "groups of " + fmt(dom.number(layout::kGroupSizeKey, d.path)) + "+ c's: " + g.text());
  const double z = j.param("some_at_walls", "z_rise");
  j.record(
      "some_at_walls",
      all_of({beyond(a.late, a.late_error, 0.0, Side::kAbove, z), beyond(a.late, a.late_error, 1.0, Side::kBelow, z)}),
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
    return read_toml_file(path);
  } catch (const toml::parse_error& e) {
    throw ClaimsFileError(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

const toml::table* controls_table(const toml::table& file, const std::string& id, const std::string& claims_file) {
  const toml::node* n = file[id]["controls"].node();
  if (!n) return nullptr;
  const toml::table* t = n->as_table();
  if (!t) throw ClaimsFileError(claims_file + ": " + id + ".controls must be a table of NAME = [conditions]");
  return t;
}

}  // namespace

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kHolds: return "holds";
    case Outcome::kFails: return "fails";
    case Outcome::kUnresolved: return "unresolved";
  }
  return "?";
}

const ConditionResult* ClaimResult::condition(const std::string& id) const {
  for (const auto& c : conditions)
    if (c.id == id) return &c;
  return nullptr;
}

ClaimResult check_claim(const std::string& id, const std::string& dir, const std::string& profile,
                        const std::string& claims_file) {
  const auto it = checks().find(id);
  if (it == checks().end()) return {false, false, "no claim defined for " + id, "", {}};
  const toml::table file = parse_claims(claims_file);
  Judge judge(file, id, profile, claims_file);
  try {
    it->second(judge, dir);
  } catch (const ClaimsFileError&) { throw; } catch (const std::exception& e) {
    ClaimResult r = judge.result;
    r.passed = false;
    r.readable = false;
    r.measured = std::string("data table unreadable: ") + e.what();
    return r;
  }
  return judge.finish();
}

std::map<std::string, std::vector<std::string>> claim_controls(const std::string& id, const std::string& claims_file) {
  const toml::table file = parse_claims(claims_file);
  std::map<std::string, std::vector<std::string>> out;
  const toml::table* t = controls_table(file, id, claims_file);
  if (!t) return out;
  for (const auto& [key, value] : *t) {
    const std::string control(key.str());
    const toml::array* a = value.as_array();
    if (!a || a->empty())
      throw ClaimsFileError(claims_file + ": " + id + ".controls." + control +
                            " must be a non-empty array of conditions");
    for (const auto& e : *a) {
      const auto name = e.value<std::string>();
      if (!name) throw ClaimsFileError(claims_file + ": " + id + ".controls." + control + " must hold condition ids");
      out[control].push_back(*name);
    }
  }
  return out;
}

}  // namespace granseg::figures
