#include "figures/pipeline/figure_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "analysis/disks.hpp"
#include "analysis/domains.hpp"
#include "analysis/fits.hpp"
#include "analysis/histogram.hpp"
#include "analysis/reference_states.hpp"
#include "analysis/run_file.hpp"
#include "analysis/tables.hpp"
#include "analysis/voronoi.hpp"
#include "figures/pipeline/figure_tables.hpp"
#include "sim/run_file_layout.hpp"

namespace granseg::figures {
namespace fs = std::filesystem;
using namespace granseg::analysis;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Voronoi histograms: normalised density in [0, 1] (1 = hexagonal close packing), 25 bins.
constexpr int kVoronoiBins = 25;

std::string fmt(double v) { return analysis::significant(v, 6); }

void key(Table& t, const std::string& name, double v) { t.keys.emplace_back(name, fmt(v)); }
void key(Table& t, const std::string& name, const std::string& v) { t.keys.emplace_back(name, v); }

// Every block starts with a "block k: title" comment, which the gnuplot scripts read for their
// panel titles and legends.
Table block(std::vector<Table>& tables, const std::string& kind, const std::string& title) {
  Table t;
  t.comments.push_back("block " + std::to_string(tables.size()) + ": " + title);
  key(t, layout::kBlock, kind);
  return t;
}

std::vector<std::string> provenance(const FigurePlan& plan, const PlanPaths& paths, const Provenance& prov) {
  std::vector<std::string> h;
  const auto runs = plan.all_runs();
  h.push_back(plan.id + ": " + plan.title);
  h.push_back("profile " + plan.profile + "; commit " + prov.commit + "; runs " + std::to_string(runs.size()) +
              "; runs per point " + std::to_string(plan.runs_per_point) + "; kind " + kind_name(plan.kind) +
              (plan.measure.empty() ? "" : "; measure " + plan.measure));
  for (const RunSpec* r : runs)
    h.push_back("source " + run_file_path(paths, *r) + "  (" + r->label + ", C = " + fmt(r->compacity) + ")");
  return h;
}

CDisks c_of_frame(const RunFile& f, std::size_t k) {
  std::vector<double> x, y, vx, vy;
  f.read_frame(k, &x, &y, &vx, &vy);
  return select_c(x, y, f.species(), f.radius()[kC]);
}

int c_count(const RunFile& f) {
  return static_cast<int>(std::count(f.species().begin(), f.species().end(), static_cast<std::uint8_t>(kC)));
}

double one_cluster(const RunFile& f) {
  return one_cluster_available_area(c_count(f), f.radius()[kC], f.radius()[kP], f.box());
}
// W's resolution: the pixel of the image it is measured on (the in-situ W's own parameters).
// W has no top of scale that does not grow with the tray (one cluster's W grows as sqrt(N_c),
// the paper's stripes keep their width), so its rises are judged against this instead.
double w_resolution(const RunFile& f) { return StripeWidthParams{}.pixel * f.radius()[kC]; }
// The top of the measure's scale (the available area with every c in one cluster), or NaN for W.
double one_cluster_of(const RunFile& f, const std::string& measure) { return measure == "W" ? kNaN : one_cluster(f); }

struct TimeSeries {
  std::vector<double> t, y;
};

// W from the in-situ series (every frame); the available area on every stored frame.
TimeSeries measure_series(const RunFile& f, const std::string& measure) {
  TimeSeries s;
  if (measure == "W") {
    const RunFile::Series w = f.read_series(run_layout::observable("W"));
    s.t = w.time;
    s.y = w.value;
    return s;
  }
  const double radius_p = f.radius()[kP];
  for (std::size_t k = 0; k < f.times().size(); ++k) {
    s.t.push_back(f.times()[k]);
    s.y.push_back(available_area_fraction(c_of_frame(f, k), f.box(), radius_p));
  }
  return s;
}

// W and the available area decorrelate over about a second (the domains' rearrangement): one
// second of series counts as one independent sample.
constexpr double kCorrelationTime = 1.0;  // s

// Standard error of the mean of y over samples [from, to), with kCorrelationTime per sample.
std::pair<double, double> window_mean(const TimeSeries& ts, std::size_t from, std::size_t to) {
  if (to <= from + 1) return {to > from ? ts.y[from] : kNaN, kNaN};
  double m = 0, var = 0;
  for (std::size_t i = from; i < to; ++i) m += ts.y[i] / static_cast<double>(to - from);
  for (std::size_t i = from; i < to; ++i) var += (ts.y[i] - m) * (ts.y[i] - m) / static_cast<double>(to - from - 1);
  const double span = ts.t[to - 1] - ts.t[from];
  const double independent = std::clamp(span / kCorrelationTime, 1.0, static_cast<double>(to - from));
  return {m, std::sqrt(var / independent)};
}

// The start: the mixed state after the replica initial condition has relaxed. The initial
// condition is an elastic, single-property equilibrium; under the scene's own dynamics its local
// structure relaxes within a second (measured: in scenes that stay mixed the available area is at
// its stationary level by the first stored frame after t = 0, 0.84 s at the paper's cadence, and
// at the quick cadence back from its dip by 1.0 s; docs/figures.md), while the paper's
// segregation takes seconds more (Fig. 1: domains by 4.18 s). The start is the mean of the frames
// in the two seconds after kRelaxation, and the fit of the late value leaves out the frames
// before it (at t = 0 the unrelaxed state would pass for a fast rise).
constexpr double kRelaxation = 1.0;   // s
constexpr double kStartWindow = 2.0;  // s

std::pair<std::size_t, std::size_t> start_window(const TimeSeries& ts) {
  const double t0 = ts.t.front() + kRelaxation;
  std::size_t a = 0;
  while (a < ts.t.size() && ts.t[a] < t0) ++a;
  std::size_t b = a;
  while (b < ts.t.size() && ts.t[b] < t0 + kStartWindow) ++b;
  return {std::min(a, ts.t.size() - 1), std::max(b, std::min(a + 2, ts.t.size()))};
}

// One run's start (start_window) and late-time value, the latter by the paper's method: y_sat of
// the exponential fit y_sat - (y_sat - y_0) exp(-t / tau) to the series after the relaxation. The
// fit's errors assume independent residuals; neighbouring samples closer than kCorrelationTime are
// not, so the errors are scaled by sqrt(kCorrelationTime / spacing).
// Two cases are flagged, never silently replaced: a fit that does not converge (fit_ok = 0; the
// last quarter's mean stands in), and a fit whose tau exceeds the run (saturated = 0): its y_sat
// is an extrapolation beyond the data (the runs table keeps it), and the late value is the fitted
// curve at the run's end, with the last quarter's standard error.
struct RunEstimate {
  double start = kNaN, start_error = kNaN, late = kNaN, late_error = kNaN;
  double y_sat = kNaN, tau = kNaN, tau_error = kNaN, rms_residual = kNaN, length = kNaN;
  bool fit_ok = false, saturated = false;
};

RunEstimate estimate_run(const TimeSeries& ts) {
  RunEstimate e;
  const std::size_t n = ts.y.size();
  if (n < 8) return e;  // too few samples: every value NaN
  e.length = ts.t.back() - ts.t.front();
  const auto [a, b] = start_window(ts);
  std::tie(e.start, e.start_error) = window_mean(ts, a, b);
  const auto [late, late_error] = window_mean(ts, n - n / 4, n);
  TimeSeries relaxed{{ts.t.begin() + static_cast<long>(a), ts.t.end()},
                     {ts.y.begin() + static_cast<long>(a), ts.y.end()}};
  const FitResult fit = fit_saturation(relaxed.t, relaxed.y);
  if (!fit.converged) {
    e.late = late;
    e.late_error = late_error;
    return e;
  }
  const double spacing = e.length / static_cast<double>(n - 1);
  const double inflation = std::sqrt(std::max(1.0, kCorrelationTime / spacing));
  e.fit_ok = true;
  e.y_sat = fit.parameter("y_sat").value;
  e.tau = fit.parameter("tau").value;
  e.tau_error = fit.parameter("tau").error * inflation;
  e.rms_residual = std::sqrt(fit.chi2 / static_cast<double>(relaxed.y.size()));
  e.saturated = e.tau < e.length;
  if (e.saturated) {
    e.late = e.y_sat;
    e.late_error = fit.parameter("y_sat").error * inflation;
  } else {
    const double y_0 = fit.parameter("y_0").value;
    e.late = e.y_sat - (e.y_sat - y_0) * std::exp(-ts.t.back() / e.tau);
    e.late_error = late_error;
  }
  return e;
}

// A point of a scan: the mean over its runs of the start and late values.
struct PointEstimate {
  double x = kNaN;
  std::vector<RunEstimate> runs;
  double start = kNaN, start_error = kNaN, late = kNaN, late_error = kNaN;
  int fits_failed = 0, unsaturated = 0;
};

double mean_of(const std::vector<RunEstimate>& runs, double RunEstimate::*field) {
  double m = 0;
  for (const auto& r : runs) m += r.*field / static_cast<double>(runs.size());
  return m;
}

// The errors of a scan's points. With one run per point, the run's own error. With several, the
// scatter between runs, which carries what one run's error cannot (the pattern a run ends in),
// pooled over the scan's points as a relative scatter s_rel (sum over points and runs of
// (y / mean - 1)^2 over sum of (runs - 1)): two or three runs alone give a standard deviation with
// one or two degrees of freedom, which can be near zero by chance. error = s_rel |mean| / sqrt(n).
struct Pooled {
  double relative_scatter = kNaN;
  int dof = 0;
};

Pooled pool(const std::vector<PointEstimate>& points, double RunEstimate::*field) {
  double sum = 0;
  Pooled p;
  for (const auto& pt : points) {
    if (pt.runs.size() < 2) continue;
    const double m = mean_of(pt.runs, field);
    for (const auto& r : pt.runs) sum += (r.*field / m - 1) * (r.*field / m - 1);
    p.dof += static_cast<int>(pt.runs.size()) - 1;
  }
  if (p.dof > 0) p.relative_scatter = std::sqrt(sum / p.dof);
  return p;
}

struct ScanEstimate {
  std::vector<PointEstimate> points;
  Pooled late_pool, start_pool;
};

ScanEstimate estimate_scan(std::vector<PointEstimate> points) {
  ScanEstimate s;
  s.late_pool = pool(points, &RunEstimate::late);
  s.start_pool = pool(points, &RunEstimate::start);
  for (auto& p : points) {
    const double n = static_cast<double>(p.runs.size());
    p.late = mean_of(p.runs, &RunEstimate::late);
    p.start = mean_of(p.runs, &RunEstimate::start);
    for (const auto& r : p.runs) {
      p.fits_failed += r.fit_ok ? 0 : 1;
      p.unsaturated += r.fit_ok && !r.saturated ? 1 : 0;
    }
    if (p.runs.size() > 1 && s.late_pool.dof > 0) {
      p.late_error = s.late_pool.relative_scatter * std::abs(p.late) / std::sqrt(n);
      p.start_error = s.start_pool.relative_scatter * std::abs(p.start) / std::sqrt(n);
    } else {
      double late_var = 0, start_var = 0;
      for (const auto& r : p.runs) {
        late_var += r.late_error * r.late_error / (n * n);
        start_var += r.start_error * r.start_error / (n * n);
      }
      p.late_error = std::sqrt(late_var);
      p.start_error = std::sqrt(start_var);
    }
  }
  s.points = std::move(points);
  return s;
}

void pool_keys(Table& t, const ScanEstimate& s) {
  key(t, layout::kPooledLateScatter, s.late_pool.relative_scatter);
  key(t, layout::kPooledStartScatter, s.start_pool.relative_scatter);
  key(t, layout::kPooledDof, static_cast<double>(s.late_pool.dof));
}

// Each run's fit, for the fit-quality table beside the figure's data.
void run_rows(Table& runs, double x, const PointEstimate& p) {
  for (std::size_t k = 0; k < p.runs.size(); ++k) {
    const RunEstimate& r = p.runs[k];
    runs.rows.push_back({x, static_cast<double>(k + 1), r.start, r.start_error, r.late, r.late_error, r.y_sat, r.tau,
                         r.tau_error, r.length, r.rms_residual, r.fit_ok ? 1.0 : 0.0, r.saturated ? 1.0 : 0.0});
  }
}

Table runs_table(const std::string& title) {
  Table runs;
  runs.comments.push_back(
      title +
      ": each run's start (mean of 1-3 s) and exponential fit y_sat - (y_sat - y_0) exp(-t / tau) "
      "after 1 s; fit_ok 0: the fit did not converge and the last quarter's mean stands in; saturated 0: "
      "tau exceeds the run, late is the fitted curve at the run's end");
  runs.columns = {"x",     "run",         "start",    "start_error",  "late",   "late_error", "y_sat",
                  "tau_s", "tau_error_s", "length_s", "rms_residual", "fit_ok", "saturated"};
  return runs;
}

std::size_t nearest_frame(const RunFile& f, double t) {
  const auto& times = f.times();
  std::size_t best = 0;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (std::abs(times[k] - t) < std::abs(times[best] - t)) best = k;
  return best;
}

// The domain measures of one run on every stored frame: clusters (bond 2 (R_c + R_p), groups of
// kGroupSize or more), c density in wall strips (a c whose rim is within 2 R_p of the wall) and
// the anisotropy of the c domains (the domain image of W, with its default pixel, blur and threshold).
constexpr int kGroupSize = 5;

Table domain_series(std::vector<Table>& tables, const RunFile& f, const RunSpec& run) {
  Table t = block(tables, layout::kDomainsBlock,
                  "domain measures against time (" + run.label + ", C = " + fmt(run.compacity) + ")");
  key(t, layout::kC, run.compacity);
  key(t, layout::kGroupSizeKey, static_cast<double>(kGroupSize));
  t.columns = {"time_s",           "available_area", "mean_cluster_size",
               "largest_fraction", "groups",         "wall_attached_fraction",
               "wall_density_x",   "wall_density_y", "anisotropy",
               "length_x_m",       "length_y_m"};
  const double rc = f.radius()[kC], rp = f.radius()[kP];
  // The wall strips are taken in the region the c centres can reach (the box shrunk by R_c), so
  // that a uniform arrangement gives 1: a c is in a strip when its rim is within 2 R_p of the wall.
  const Box reach{f.box().length_x - 2 * rc, f.box().length_y - 2 * rc};
  for (std::size_t k = 0; k < f.times().size(); ++k) {
    const CDisks c = c_of_frame(f, k);
    const ClusterStats cl = c_clusters(c, f.box(), 2 * (rc + rp), kGroupSize, 2 * rp);
    CDisks centres = c;
    for (double& x : centres.x) x -= rc;
    for (double& y : centres.y) y -= rc;
    const WallDensity wd = wall_density(centres, reach, 2 * rp);
    const DomainAnisotropy an = domain_anisotropy(c, f.box(), StripeWidthParams{});
    const double groups =
        static_cast<double>(std::count_if(cl.sizes.begin(), cl.sizes.end(), [](int s) { return s >= kGroupSize; }));
    t.rows.push_back({f.times()[k], available_area_fraction(c, f.box(), rp), cl.mean_size_per_c, cl.largest_fraction,
                      groups, cl.wall_attached_fraction, wd.x_walls, wd.y_walls, an.ratio(), an.length_x, an.length_y});
  }
  return t;
}

// Start (the first second after relaxation) and late (last quarter) means of a domain measure,
// as keys <name>_start, <name>_late and their errors.
void window_keys(Table& t, const std::string& column) {
  const std::vector<double> time = t.column("time_s", "domain series"), y = t.column(column, "domain series");
  TimeSeries ts;
  // An infinite anisotropy (domains spanning the box along y) counts at the largest finite value
  // seen, so that a mean exists, and stays infinite where no frame is finite; undefined frames
  // (NaN: no c, or domains spanning both ways) are left out. The table keeps every frame.
  double largest = -std::numeric_limits<double>::infinity();
  for (double v : y)
    if (std::isfinite(v)) largest = std::max(largest, v);
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (std::isnan(y[k])) continue;
    ts.t.push_back(time[k]);
    ts.y.push_back(std::isfinite(y[k]) || !std::isfinite(largest) ? y[k] : largest);
  }
  if (ts.y.size() < 4) {
    for (const char* s : {"_start", "_start_error", "_late", "_late_error"}) key(t, column + s, kNaN);
    return;
  }
  const std::size_t n = ts.y.size();
  const auto [a, b] = start_window(ts);
  const auto [s, se] = window_mean(ts, a, b);
  const auto [l, le] = window_mean(ts, n - std::max<std::size_t>(2, n / 4), n);
  key(t, column + "_start", s);
  key(t, column + "_start_error", se);
  key(t, column + "_late", l);
  key(t, column + "_late_error", le);
}

// The time course of a run's available area (Fig. 1's "rapid ... followed by slower
// coarsening"): its mean over kStartWindow around a quarter of the run, and the centres of the
// start, quarter and late (last quarter) windows, as keys available_area_quarter (and _error),
// start_time_s, quarter_time_s and late_time_s.
void course_keys(Table& t) {
  const TimeSeries ts{t.column("time_s", "domain series"), t.column("available_area", "domain series")};
  const std::size_t n = ts.t.size();
  double quarter = kNaN, quarter_error = kNaN, tq = kNaN, ts0 = kNaN, tl = kNaN;
  if (n >= 8) {
    const auto [a, b] = start_window(ts);
    ts0 = 0.5 * (ts.t[a] + ts.t[b - 1]);
    tq = ts.t.front() + 0.25 * (ts.t.back() - ts.t.front());
    std::size_t from = 0;
    while (from < n && ts.t[from] < tq - 0.5 * kStartWindow) ++from;
    std::size_t to = from;
    while (to < n && ts.t[to] < tq + 0.5 * kStartWindow) ++to;
    std::tie(quarter, quarter_error) = window_mean(ts, from, std::max(to, std::min(from + 2, n)));
    tl = 0.5 * (ts.t[n - std::max<std::size_t>(2, n / 4)] + ts.t.back());
  }
  key(t, "available_area_quarter", quarter);
  key(t, "available_area_quarter_error", quarter_error);
  key(t, "start_time_s", ts0);
  key(t, "quarter_time_s", tq);
  key(t, "late_time_s", tl);
}

void estimate_keys(Table& t, const RunEstimate& e) {
  key(t, layout::kStart, e.start);
  key(t, layout::kStartError, e.start_error);
  key(t, layout::kLate, e.late);
  key(t, layout::kLateError, e.late_error);
  key(t, layout::kTau, e.tau);
  key(t, layout::kFitOk, e.fit_ok ? 1.0 : 0.0);
  key(t, layout::kSaturated, e.saturated ? 1.0 : 0.0);
}

void snapshots(const FigurePlan& plan, const PlanPaths& paths, std::vector<Table>& data, std::vector<Table>& summary) {
  // One panel per requested time: a single point with several times (Fig. 1), or one time per
  // point of the scan (Fig. 2).
  const Series& series = plan.series.front();
  std::vector<std::pair<const RunSpec*, double>> panels;
  if (series.points.size() == 1) {
    for (double t : plan.times) panels.emplace_back(&series.points[0].runs[0], t);
  } else {
    for (std::size_t i = 0; i < series.points.size(); ++i)
      panels.emplace_back(&series.points[i].runs[0], plan.times.at(std::min(i, plan.times.size() - 1)));
  }
  Table shown = block(summary, layout::kPanelsBlock, "the panels");
  shown.columns = {"panel", "time_s", "C", "W_m", "available_area"};
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const RunFile f(run_file_path(paths, *panels[i].first));
    const std::size_t k = nearest_frame(f, panels[i].second);
    std::vector<double> x, y, vx, vy;
    f.read_frame(k, &x, &y, &vx, &vy);
    const double t = f.times()[k];
    Table panel =
        block(data, layout::kPanelBlock,
              "t = " + fmt(t) + " s, C = " + fmt(panels[i].first->compacity) + " (" + panels[i].first->label + ")");
    panel.columns = {"x_m", "y_m", "radius_m", "species"};  // species 0 = c, 1 = p
    // The tray, so that a panel is drawn to its edges and no farther.
    key(panel, "box_length_x_m", f.box().length_x);
    key(panel, "box_length_y_m", f.box().length_y);
    for (std::size_t j = 0; j < x.size(); ++j)
      panel.rows.push_back({x[j], y[j], f.radius()[f.species()[j]], static_cast<double>(f.species()[j])});
    data.push_back(std::move(panel));
    const CDisks c = select_c(x, y, f.species(), f.radius()[kC]);
    const RunFile::Series w = f.read_series(run_layout::observable("W"));
    const auto wk = std::find(w.step.begin(), w.step.end(), f.steps()[k]);
    shown.rows.push_back({static_cast<double>(i), t, panels[i].first->compacity,
                          wk == w.step.end() ? kNaN : w.value[wk - w.step.begin()],
                          available_area_fraction(c, f.box(), f.radius()[kP])});
  }
  summary.push_back(std::move(shown));
  // Each run shown, through its whole length: the claims read the trend of W, of the available
  // area and of the domains, not one frame.
  std::set<const RunSpec*> done;
  for (const auto& [run, time] : panels) {
    if (!done.insert(run).second) continue;
    const RunFile f(run_file_path(paths, *run));
    Table d = domain_series(summary, f, *run);
    TimeSeries area{d.column("time_s", "domains"), d.column("available_area", "domains")};
    estimate_keys(d, estimate_run(area));
    key(d, layout::kOneCluster, one_cluster(f));
    for (const char* m : {"available_area", "mean_cluster_size", "largest_fraction", "groups", "wall_attached_fraction",
                          "wall_density_x", "wall_density_y", "anisotropy"})
      window_keys(d, m);
    course_keys(d);
    summary.push_back(std::move(d));
    Table w = block(summary, layout::kWBlock, "W against time (" + run->label + ", C = " + fmt(run->compacity) + ")");
    key(w, layout::kC, run->compacity);
    const TimeSeries ws = measure_series(f, "W");
    estimate_keys(w, estimate_run(ws));
    key(w, layout::kResolution, w_resolution(f));
    w.columns = {"time_s", "W_m"};
    for (std::size_t k = 0; k < ws.t.size(); ++k) w.rows.push_back({ws.t[k], ws.y[k]});
    summary.push_back(std::move(w));
  }
}

// One curve per point; with several runs per point the curve is their mean, and each run's
// series follows in its own column. Each block's keys hold the point's start and late values.
void time_series(const FigurePlan& plan, const PlanPaths& paths, std::vector<Table>& data,
                 std::vector<Table>& runs_out) {
  const std::string name = plan.measure == "W" ? "W_m" : "available_area";
  Table runs = runs_table("each run of the figure's curves");
  for (const Series& s : plan.series) {
    std::vector<PointEstimate> estimates;
    std::vector<std::vector<TimeSeries>> series_of_points;
    std::vector<double> one_clusters, resolutions;
    for (const Point& p : s.points) {
      PointEstimate e;
      e.x = p.runs[0].compacity;
      std::vector<TimeSeries> ts;
      for (const RunSpec& r : p.runs) {
        const RunFile f(run_file_path(paths, r));
        if (&r == &p.runs.front()) {
          one_clusters.push_back(one_cluster_of(f, plan.measure));
          resolutions.push_back(plan.measure == "W" ? w_resolution(f) : kNaN);
        }
        ts.push_back(measure_series(f, plan.measure));
        e.runs.push_back(estimate_run(ts.back()));
      }
      estimates.push_back(std::move(e));
      series_of_points.push_back(std::move(ts));
    }
    const ScanEstimate scan = estimate_scan(estimates);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const Point& p = s.points[i];
      const auto& ts = series_of_points[i];
      const PointEstimate& e = scan.points[i];
      std::string labels;
      for (const RunSpec& r : p.runs) labels += (labels.empty() ? "" : ", ") + r.label;
      Table t = block(data, layout::kCurveBlock, "C = " + fmt(e.x) + " (" + labels + ")");
      key(t, layout::kC, e.x);
      key(t, layout::kStart, e.start);
      key(t, layout::kStartError, e.start_error);
      key(t, layout::kLate, e.late);
      key(t, layout::kLateError, e.late_error);
      key(t, layout::kOneCluster, one_clusters[i]);
      key(t, layout::kResolution, resolutions[i]);
      key(t, layout::kFitsFailed, static_cast<double>(e.fits_failed));
      key(t, layout::kUnsaturated, static_cast<double>(e.unsaturated));
      key(t, layout::kRuns, static_cast<double>(e.runs.size()));
      pool_keys(t, scan);
      std::size_t n = ts[0].t.size();
      for (const auto& one : ts) n = std::min(n, one.t.size());  // same cadence; a shorter run cuts all
      t.columns = {"time_s", name};
      if (ts.size() > 1)
        for (std::size_t k = 0; k < ts.size(); ++k) t.columns.push_back(name + "_" + std::to_string(k + 1));
      for (std::size_t k = 0; k < n; ++k) {
        std::vector<double> row{ts[0].t[k], 0.0};
        for (const auto& one : ts) row[1] += one.y[k] / static_cast<double>(ts.size());
        if (ts.size() > 1)
          for (const auto& one : ts) row.push_back(one.y[k]);
        t.rows.push_back(std::move(row));
      }
      data.push_back(std::move(t));
      run_rows(runs, e.x, e);
    }
  }
  runs_out.push_back(std::move(runs));
}

void fit_keys(Table& t, const std::string& prefix, const FitResult& fit) {
  key(t, prefix + "_ok", fit.converged ? 1.0 : 0.0);
  if (!fit.converged) {
    key(t, prefix + "_failure", fit.reason);
    return;
  }
  for (const auto& par : fit.parameters) {
    key(t, prefix + "_" + par.name, par.value);
    key(t, prefix + "_" + par.name + "_err", par.error);
  }
  key(t, prefix + "_chi2", fit.chi2);
  key(t, prefix + "_dof", static_cast<double>(fit.dof));
}

void saturation(const FigurePlan& plan, const PlanPaths& paths, std::vector<Table>& data,
                std::vector<Table>& runs_out) {
  Table runs = runs_table("each run of the figure's points");
  for (std::size_t si = 0; si < plan.series.size(); ++si) {
    const Series& s = plan.series[si];
    std::vector<PointEstimate> estimates;
    std::vector<double> one_clusters;
    double resolution = kNaN;
    for (const Point& p : s.points) {
      PointEstimate e;
      e.x = s.scan == "noise_scale" ? p.value : p.runs[0].compacity;
      for (const RunSpec& r : p.runs) {
        const RunFile f(run_file_path(paths, r));
        e.runs.push_back(estimate_run(measure_series(f, plan.measure)));
        if (&r == &p.runs.front()) {
          one_clusters.push_back(one_cluster_of(f, plan.measure));
          if (plan.measure == "W") resolution = w_resolution(f);
        }
      }
      estimates.push_back(std::move(e));
    }
    const ScanEstimate scan = estimate_scan(estimates);
    Table t = block(data, layout::kSeriesBlock, s.name.empty() ? s.scene_file : s.name);
    key(t, layout::kSeries, s.name.empty() ? std::string(layout::kMainSeries) : s.name);
    key(t, layout::kScan, s.scan == "noise_scale" ? "noise_scale" : "compacity");
    pool_keys(t, scan);
    if (std::isfinite(resolution)) key(t, layout::kResolution, resolution);
    t.comments.push_back(
        "late: the exponential fit's y_sat; start: the mean of 1-3 s (after the initial condition's "
        "relaxation); both the mean of the runs; errors: one run's own, or the pooled scatter between runs "
        "(pooled_*); one_cluster: the measure (W or the available area) "
        "with every c in one close-packed cluster; segregation_index: (late - start) / (one_cluster - "
        "start)");
    t.columns = {"x", "late", "late_error", "start", "start_error", "one_cluster", "fits_failed", "unsaturated"};
    for (int k = 0; k < plan.runs_per_point; ++k) t.columns.push_back("late_" + std::to_string(k + 1));
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const PointEstimate& e = scan.points[i];
      std::vector<double> row{e.x,
                              e.late,
                              e.late_error,
                              e.start,
                              e.start_error,
                              one_clusters[i],
                              static_cast<double>(e.fits_failed),
                              static_cast<double>(e.unsaturated)};
      for (std::size_t k = 0; k < static_cast<std::size_t>(plan.runs_per_point); ++k)
        row.push_back(k < e.runs.size() ? e.runs[k].late : kNaN);
      t.rows.push_back(std::move(row));
      run_rows(runs, e.x, e);
    }
    add_segregation_index(t);
    if (plan.transition_fits && si == 0) add_transition_fits(t, plan.experimental_transition);
    data.push_back(std::move(t));
  }
  runs_out.push_back(std::move(runs));
}

// A histogram of Voronoi densities and its peaks, each with its significance.
struct RuleHistogram {
  Histogram histogram;
  std::vector<Peak> peaks;
  std::vector<double> significance;  // each peak's prominence in standard errors
  std::vector<double> height_error;  // each peak's density's standard error
};

struct VoronoiResult {
  RuleHistogram paper, clipped;
  double compacity = 0;
  int frames = 0;
  std::string label;
};

RuleHistogram rule_histogram(const std::vector<double>& rho, double variance_inflation) {
  RuleHistogram r;
  r.histogram = normalized_histogram(rho, 0.0, 1.0, kVoronoiBins);
  r.peaks = find_peaks(r.histogram);
  for (const Peak& pk : r.peaks) {
    r.significance.push_back(peak_prominence_significance(r.histogram, pk, variance_inflation));
    r.height_error.push_back(density_error(r.histogram, pk.bin, variance_inflation));
  }
  return r;
}

// The histogram of a point pools the last `frames` frames of each of its runs. Two rules for
// the cells at the walls. The paper's (Sec. III: "Polygonal cells on the edge of the system which
// are not bounded are discarded") keeps bounded cells that reach past a wall whole, so their area
// counts ground outside the tray: with few c's (the quick profile's 100) they make a spike in the
// lowest bin. Clipping every cell to the box gives each c the part of the tray nearest to it. The
// paper's rule is judged, as the paper's procedure; the clipped rule is shown and reported beside it.
VoronoiResult voronoi_of(const FigurePlan& plan, const PlanPaths& paths, const Point& p) {
  std::vector<double> rho_paper, rho_clipped;
  VoronoiResult out;
  double spacing = 0;
  for (const RunSpec& r : p.runs) {
    const RunFile f(run_file_path(paths, r));
    const std::size_t n = f.times().size();
    const std::size_t first = n > static_cast<std::size_t>(plan.frames) ? n - plan.frames : 0;
    for (std::size_t k = first; k < n; ++k) {
      const CDisks c = c_of_frame(f, k);
      for (double v : voronoi_densities(c, f.box()))
        if (std::isfinite(v)) rho_paper.push_back(v);
      for (double v : voronoi_densities_clipped(c, f.box()))
        if (std::isfinite(v)) rho_clipped.push_back(v);
    }
    out.frames += static_cast<int>(n - first);
    if (n > 1) spacing = (f.times().back() - f.times().front()) / static_cast<double>(n - 1);
    out.label += (out.label.empty() ? "" : "; ") + r.label + ", frames " + std::to_string(first) + "-" +
                 std::to_string(n - 1) + " (t >= " + fmt(n ? f.times()[first] : 0) + " s)";
  }
  // Frames closer than kCorrelationTime show the same cells again: each bin's count is
  // Poisson with its variance inflated by the frames per independent frame.
  const double inflation = spacing > 0 ? std::max(1.0, kCorrelationTime / spacing) : 1.0;
  out.paper = rule_histogram(rho_paper, inflation);
  out.clipped = rule_histogram(rho_clipped, inflation);
  out.compacity = p.runs[0].compacity;
  return out;
}

// The peak that holds most c's: each significant peak owns the histogram between the lowest bins
// that separate it from its neighbours (the paper's "larger peak on the right" at high C is the
// one holding more of the c's, not the narrow peak of the few isolated ones).
std::pair<double, double> main_peak(const RuleHistogram& v) {
  const auto& d = v.histogram.density;
  std::vector<std::size_t> bins;
  for (std::size_t k = 0; k < v.peaks.size(); ++k)
    if (v.significance[k] >= layout::kPeakSignificance) bins.push_back(v.peaks[k].bin);
  if (bins.empty()) return {kNaN, kNaN};
  std::vector<std::size_t> edges{0};
  for (std::size_t k = 1; k < bins.size(); ++k)
    edges.push_back(
        static_cast<std::size_t>(std::min_element(d.begin() + bins[k - 1], d.begin() + bins[k] + 1) - d.begin()));
  edges.push_back(d.size());
  double total = 0;
  for (double x : d) total += x;
  double best = -1, position = kNaN;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    double weight = 0;
    for (std::size_t i = edges[k]; i < edges[k + 1]; ++i) weight += d[i];
    if (weight > best) {
      best = weight;
      position = v.histogram.centre(bins[k]);
    }
  }
  return {position, best / total};
}

Table peaks_table(std::vector<Table>& tables, const std::vector<VoronoiResult>& results) {
  Table t = block(tables, layout::kPeaksBlock, "peaks of the Voronoi histograms");
  t.comments.push_back(
      "rule: 0 the paper's (unbounded cells discarded), 1 cells clipped to the box; width_3/4: nan "
      "where the peak has no 3/4-maximum width (width_status: 0 ok, 1 open below, 2 open above, 3 "
      "both); significance: prominence over its key col, in standard errors of the two bins; "
      "height_error: the peak bin's standard error (both Poisson, inflated for correlated frames)");
  t.columns = {"C",         "rule",         "peak_index",   "position",    "height",
               "width_3/4", "width_status", "significance", "height_error"};
  for (int rule = 0; rule < 2; ++rule)
    for (const VoronoiResult& v : results) {
      const RuleHistogram& h = rule == 0 ? v.paper : v.clipped;
      for (std::size_t i = 0; i < h.peaks.size(); ++i) {
        const Peak& pk = h.peaks[i];
        t.rows.push_back({v.compacity, static_cast<double>(rule), static_cast<double>(i), pk.position, pk.height,
                          pk.status == PeakWidthStatus::kOk ? pk.width() : kNaN, static_cast<double>(pk.status),
                          h.significance[i], h.height_error[i]});
      }
    }
  return t;
}

void voronoi(const FigurePlan& plan, const PlanPaths& paths, std::vector<Table>& data, bool peaks_first) {
  std::vector<VoronoiResult> results;
  for (const Point& p : plan.series.front().points) results.push_back(voronoi_of(plan, paths, p));
  if (peaks_first) data.push_back(peaks_table(data, results));
  for (const VoronoiResult& v : results) {
    Table t = block(data, layout::kHistogramBlock, "C = " + fmt(v.compacity) + " (" + v.label + ")");
    key(t, layout::kC, v.compacity);
    key(t, "frames", static_cast<double>(v.frames));
    key(t, "samples", static_cast<double>(v.paper.histogram.samples));
    key(t, "samples_clipped", static_cast<double>(v.clipped.histogram.samples));
    const auto [position, share] = main_peak(v.paper);
    key(t, layout::kMainPeak, position);
    key(t, layout::kMainPeakShare, share);
    const auto [position_clipped, share_clipped] = main_peak(v.clipped);
    key(t, std::string(layout::kMainPeak) + "_clipped", position_clipped);
    key(t, std::string(layout::kMainPeakShare) + "_clipped", share_clipped);
    t.columns = {"rho", "density", "density_clipped"};
    for (std::size_t k = 0; k < v.paper.histogram.density.size(); ++k)
      t.rows.push_back({v.paper.histogram.centre(k), v.paper.histogram.density[k], v.clipped.histogram.density[k]});
    data.push_back(std::move(t));
  }
  if (!peaks_first) data.push_back(peaks_table(data, results));
}

// gnuplot reads a figure's fits as variables: "name = value" lines of the block's numeric keys.
std::string gnuplot_variables(const std::vector<Table>& tables) {
  std::ostringstream o;
  for (const Table& t : tables)
    for (const auto& [k, v] : t.keys) {
      char* end = nullptr;
      std::strtod(v.c_str(), &end);
      if (k.find('/') == std::string::npos && end && *end == 0 && !v.empty()) o << k << " = " << v << "\n";
    }
  return o.str();
}

}  // namespace

void add_segregation_index(Table& t) {
  const auto late = t.column("late", "series"), le = t.column("late_error", "series"),
             start = t.column("start", "series"), se = t.column("start_error", "series"),
             top = t.column("one_cluster", "series");
  t.columns.push_back("segregation_index");
  t.columns.push_back("segregation_index_error");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double range = top[i] - start[i];
    t.rows[i].push_back((late[i] - start[i]) / range);
    t.rows[i].push_back(std::hypot(le[i], se[i]) / std::abs(range));
  }
}

void add_transition_fits(Table& t, const std::vector<double>& experimental_transition) {
  const auto x = t.column("x", "series"), late = t.column("late", "series"), le = t.column("late_error", "series");
  std::vector<double> xs, ys, errs;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(late[i]) && le[i] > 0) {
      xs.push_back(x[i]);
      ys.push_back(late[i]);
      errs.push_back(le[i]);
    }
  const FitResult sq = fit_sqrt_transition(xs, ys, errs);
  const FitResult sig = fit_sigmoid_transition(xs, ys, errs);
  fit_keys(t, "sqrt", sq);
  fit_keys(t, "sigmoid", sig);
  if (sig.converged) {
    const FitParameter onset = sigmoid_half_slope_onset(sig);
    key(t, "sigmoid_onset", onset.value);
    key(t, "sigmoid_onset_err", onset.error);
  }
  if (experimental_transition.size() == 2) {
    key(t, "experiment_Ct", experimental_transition[0]);
    key(t, "experiment_Ct_err", experimental_transition[1]);
  }
}

void write_figure_data(const FigurePlan& plan, const PlanPaths& paths, const Provenance& prov,
                       const std::string& out_dir) {
  fs::create_directories(out_dir);
  std::vector<Table> data, extra;
  switch (plan.kind) {
    case Kind::kSnapshots: snapshots(plan, paths, data, extra); break;
    case Kind::kTimeSeries: time_series(plan, paths, data, extra); break;
    case Kind::kSaturation: saturation(plan, paths, data, extra); break;
    case Kind::kVoronoi: voronoi(plan, paths, data, false); break;
    case Kind::kVoronoiPeaks: voronoi(plan, paths, data, true); break;
  }
  const std::vector<std::string> head = provenance(plan, paths, prov);
  data.front().comments.insert(data.front().comments.begin(), head.begin(), head.end());
  const std::string base = out_dir + "/" + plan.id;
  write_tables(base + ".dat", data);
  if (plan.kind == Kind::kSnapshots) {
    extra.front().comments.insert(extra.front().comments.begin(), head.begin(), head.end());
    write_tables(base + ".summary.dat", extra);
  } else if (!extra.empty()) {
    write_tables(base + ".runs.dat", extra);
  }
  if (plan.kind == Kind::kSaturation) write_atomically(base + ".fits", gnuplot_variables(data));
}

}  // namespace granseg::figures
