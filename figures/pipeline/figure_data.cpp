#include "figure_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "disks.hpp"
#include "fits.hpp"
#include "histogram.hpp"
#include "run_file.hpp"
#include "voronoi.hpp"

namespace granseg::figures {
namespace fs = std::filesystem;
using namespace granseg::analysis;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Voronoi histograms: normalised density in [0, 1] (1 = hexagonal close packing), 25 bins.
constexpr int kVoronoiBins = 25;

struct Table {
  std::ostringstream text;
  void block(const std::string& title) {
    if (blocks++ > 0) text << "\n\n";  // gnuplot separates `index` blocks by two blank lines
    text << "# block " << blocks - 1 << ": " << title << "\n";
  }
  int blocks = 0;
};

std::string header(const FigurePlan& plan, const PlanPaths& paths, const Provenance& prov) {
  std::ostringstream h;
  const auto runs = plan.all_runs();
  h << "# " << plan.id << ": " << plan.title << "\n";
  h << "# profile " << plan.profile << "; commit " << prov.commit << "; runs " << runs.size()
    << "; runs per point " << plan.runs_per_point << "; kind "
    << kind_name(plan.kind) << (plan.measure.empty() ? "" : "; measure " + plan.measure) << "\n";
  for (const RunSpec* r : runs)
    h << "# source " << run_file_path(paths, *r) << "  (" << r->label << ", C = " << r->compacity << ")\n";
  return h.str();
}

CDisks c_of_frame(const RunFile& f, std::size_t k) {
  std::vector<double> x, y, vx, vy;
  f.read_frame(k, &x, &y, &vx, &vy);
  return select_c(x, y, f.species(), f.radius()[kC]);
}

struct TimeSeries {
  std::vector<double> t, y;
};

// W from the in-situ series (every frame); the available area on every stored frame.
TimeSeries measure_series(const RunFile& f, const std::string& measure) {
  TimeSeries s;
  if (measure == "W") {
    const RunFile::Series w = f.read_series("/observables/W");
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

std::size_t nearest_frame(const RunFile& f, double t) {
  const auto& times = f.times();
  std::size_t best = 0;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (std::abs(times[k] - t) < std::abs(times[best] - t)) best = k;
  return best;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

void snapshots(const FigurePlan& plan, const PlanPaths& paths, Table& table, std::ostringstream& summary) {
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
  summary << "# columns: panel time_s C W_m available_area\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const RunFile f(run_file_path(paths, *panels[i].first));
    const std::size_t k = nearest_frame(f, panels[i].second);
    std::vector<double> x, y, vx, vy;
    f.read_frame(k, &x, &y, &vx, &vy);
    const double t = f.times()[k];
    table.block("t = " + fmt(t) + " s, C = " + fmt(panels[i].first->compacity) + " (" + panels[i].first->label + ")");
    table.text << "# columns: x_m y_m radius_m species(0=c,1=p)\n";
    for (std::size_t j = 0; j < x.size(); ++j)
      table.text << fmt(x[j]) << " " << fmt(y[j]) << " " << fmt(f.radius()[f.species()[j]]) << " "
                 << static_cast<int>(f.species()[j]) << "\n";
    const CDisks c = select_c(x, y, f.species(), f.radius()[kC]);
    const RunFile::Series w = f.read_series("/observables/W");
    const auto wk = std::find(w.step.begin(), w.step.end(), f.steps()[k]);
    summary << i << " " << fmt(t) << " " << fmt(panels[i].first->compacity) << " "
            << fmt(wk == w.step.end() ? kNaN : w.value[wk - w.step.begin()]) << " "
            << fmt(available_area_fraction(c, f.box(), f.radius()[kP])) << "\n";
  }
  // The available area from the first to the last stored frame of each run shown, so the
  // claims about segregation (Figs. 13-15) read the trend, not one snapshot.
  const RunFile f(run_file_path(paths, *panels.back().first));
  summary << "\n\n# block 1: available area against time (" << panels.back().first->label << ")\n"
          << "# columns: time_s available_area\n";
  for (std::size_t k = 0; k < f.times().size(); ++k)
    summary << fmt(f.times()[k]) << " " << fmt(available_area_fraction(c_of_frame(f, k), f.box(), f.radius()[kP])) << "\n";
  // W measured in situ on every frame: a single snapshot's W is set by a few chance contacts.
  const TimeSeries w = measure_series(f, "W");
  summary << "\n\n# block 2: W against time (" << panels.back().first->label << ")\n# columns: time_s W_m\n";
  for (std::size_t k = 0; k < w.t.size(); ++k) summary << fmt(w.t[k]) << " " << fmt(w.y[k]) << "\n";
}

// One curve per point; with several runs per point the curve is their mean, and each run's
// series follows in its own column so that the claims can see the scatter between runs.
void time_series(const FigurePlan& plan, const PlanPaths& paths, Table& table) {
  const std::string name = plan.measure == "W" ? "W_m" : "available_area";
  for (const Series& s : plan.series)
    for (const Point& p : s.points) {
      std::vector<TimeSeries> runs;
      std::string labels;
      for (const RunSpec& r : p.runs) {
        runs.push_back(measure_series(RunFile(run_file_path(paths, r)), plan.measure));
        labels += (labels.empty() ? "" : ", ") + r.label;
      }
      std::size_t n = runs[0].t.size();
      for (const auto& ts : runs) n = std::min(n, ts.t.size());  // same cadence; a shorter run cuts all
      table.block("C = " + fmt(p.runs[0].compacity) + " (" + labels + ")");
      table.text << "# columns: time_s " << name << (runs.size() > 1 ? "_mean " + name + "_per_run..." : "") << "\n";
      for (std::size_t k = 0; k < n; ++k) {
        double mean = 0;
        for (const auto& ts : runs) mean += ts.y[k] / static_cast<double>(runs.size());
        table.text << fmt(runs[0].t[k]) << " " << fmt(mean);
        if (runs.size() > 1)
          for (const auto& ts : runs) table.text << " " << fmt(ts.y[k]);
        table.text << "\n";
      }
    }
}

std::string fit_line(const std::string& prefix, const FitResult& fit) {
  std::ostringstream o;
  o << prefix << "_ok = " << (fit.converged ? 1 : 0) << "\n";
  if (!fit.converged) {
    o << "# " << prefix << " fit failed: " << fit.reason << "\n";
    return o.str();
  }
  for (const auto& par : fit.parameters)
    o << prefix << "_" << par.name << " = " << fmt(par.value) << "\n" << prefix << "_" << par.name << "_err = " << fmt(par.error) << "\n";
  o << prefix << "_chi2 = " << fmt(fit.chi2) << "\n" << prefix << "_dof = " << fit.dof << "\n";
  return o.str();
}

// Mean of y over samples [from, to) and its standard error, counting 1 s of series as one
// independent sample (W and the available area decorrelate over about a second).
std::pair<double, double> window_mean(const TimeSeries& ts, std::size_t from, std::size_t to) {
  double m = 0, var = 0;
  for (std::size_t i = from; i < to; ++i) m += ts.y[i] / static_cast<double>(to - from);
  for (std::size_t i = from; i < to; ++i) var += (ts.y[i] - m) * (ts.y[i] - m) / static_cast<double>(to - from - 1);
  const double span = ts.t[to - 1] - ts.t[from];
  const double independent = std::clamp(span, 1.0, static_cast<double>(to - from));
  return {m, std::sqrt(var / independent)};
}

struct LateValue {
  double value = kNaN, error = kNaN;
  double early = kNaN;      // mean over 5-15 % of the run: the mixed state after the start
  std::string how;          // which estimate, and why
};

// The paper's late-time value: y_sat of the exponential fit. It is used where the fit
// converged and saturated within the run (tau < a third of its length); otherwise (a flat
// series leaves tau undetermined; a slow one extrapolates beyond the data) the mean of the last
// quarter stands in, and the table says so. The error is the larger of the fit's and the
// late quarter's standard error, since the fit's residuals are correlated in time.
LateValue late_value(const TimeSeries& ts) {
  LateValue out;
  const std::size_t n = ts.y.size();
  if (n < 8) { out.how = "too few frames (" + std::to_string(n) + ")"; return out; }
  const auto [late, late_error] = window_mean(ts, n - n / 4, n);
  out.early = window_mean(ts, n / 20, std::max(n / 20 + 2, 3 * n / 20)).first;
  const FitResult fit = fit_saturation(ts.t, ts.y);
  const double length = ts.t.back() - ts.t.front();
  if (fit.converged && fit.parameter("tau").value < length / 3) {
    out.value = fit.parameter("y_sat").value;
    out.error = std::max(fit.parameter("y_sat").error, late_error);
    out.how = "exponential fit: tau = " + fmt(fit.parameter("tau").value) + " +- " + fmt(fit.parameter("tau").error) +
              " s, y_0 = " + fmt(fit.parameter("y_0").value);
    return out;
  }
  out.value = late;
  out.error = late_error;
  out.how = "mean of the last quarter (" +
            (fit.converged ? "fit tau = " + fmt(fit.parameter("tau").value) + " s exceeds a third of the run"
                           : "fit failed: " + fit.reason) + ")";
  return out;
}

void saturation(const FigurePlan& plan, const PlanPaths& paths, Table& table, std::ostringstream& fits) {
  const std::string unit = plan.measure == "W" ? "W_sat_m" : "area_sat";
  for (std::size_t si = 0; si < plan.series.size(); ++si) {
    const Series& s = plan.series[si];
    std::vector<double> xs, ys, errs;
    table.block(s.name.empty() ? s.scene_file : s.name);
    table.text << "# columns: " << (s.scan == "noise_scale" ? "sigma_over_sigma_standard" : "C") << " " << unit
               << "_mean error early_mean " << unit << "_per_run... (error: several runs: the standard error of "
               << "their mean, s/sqrt(n), two runs: half their difference, combined with their own errors; one run: "
               << "its error; early: 5-15 % of the run)\n";
    for (const Point& p : s.points) {
      std::vector<LateValue> runs;
      for (const RunSpec& r : p.runs) {
        const RunFile f(run_file_path(paths, r));
        runs.push_back(late_value(measure_series(f, plan.measure)));
        fits << "# " << r.label << ": late value " << fmt(runs.back().value) << " +- " << fmt(runs.back().error)
             << " from " << runs.back().how << "; early " << fmt(runs.back().early) << "\n";
      }
      double mean = 0, early = 0, own = 0;
      std::vector<double> values;
      for (const auto& v : runs) {
        mean += v.value / runs.size();
        early += v.early / runs.size();
        own += v.error * v.error / (runs.size() * runs.size());
        values.push_back(v.value);
      }
      double error = std::sqrt(own);
      if (runs.size() > 1) {
        // The scatter between runs carries what one run's error cannot: which pattern of
        // stripes it ended in. The paper's bar (two runs) is half their difference; their own
        // errors are added in quadrature so that runs agreeing by chance do not give a zero bar.
        const RunMean across = combine_runs(values);
        mean = across.mean;
        error = std::hypot(across.error, error);
      }
      const double x = s.scan == "noise_scale" ? p.value : p.runs[0].compacity;
      table.text << fmt(x) << " " << fmt(mean) << " " << fmt(error) << " " << fmt(early);
      for (const auto& v : runs) table.text << " " << fmt(v.value);
      table.text << "\n";
      if (std::isfinite(mean)) { xs.push_back(x); ys.push_back(mean); errs.push_back(error); }
    }
    if (plan.transition_fits && si == 0) {
      // Weighted by the two-run error bars; a zero bar (identical runs) would weigh infinitely.
      bool usable = std::all_of(errs.begin(), errs.end(), [](double e) { return std::isfinite(e) && e > 0; });
      const std::vector<double> weights = usable ? errs : std::vector<double>{};
      fits << fit_line("sqrt", fit_sqrt_transition(xs, ys, weights));
      fits << fit_line("sigmoid", fit_sigmoid_transition(xs, ys, weights));
      if (plan.experimental_transition.size() == 2)
        fits << "experiment_Ct = " << fmt(plan.experimental_transition[0]) << "\nexperiment_Ct_err = "
             << fmt(plan.experimental_transition[1]) << "\n";
    }
  }
}

struct VoronoiResult {
  Histogram histogram;
  std::vector<Peak> peaks;
  double compacity = 0;
  std::string label;
};

// The histogram of a point pools the last `frames` frames of each of its runs.
VoronoiResult voronoi_of(const FigurePlan& plan, const PlanPaths& paths, const Point& p) {
  std::vector<double> rho;
  VoronoiResult out;
  for (const RunSpec& r : p.runs) {
    const RunFile f(run_file_path(paths, r));
    const std::size_t n = f.times().size();
    const std::size_t first = n > static_cast<std::size_t>(plan.frames) ? n - plan.frames : 0;
    for (std::size_t k = first; k < n; ++k)
      for (double v : voronoi_densities(c_of_frame(f, k), f.box())) if (std::isfinite(v)) rho.push_back(v);
    out.label += (out.label.empty() ? "" : "; ") + r.label + ", frames " + std::to_string(first) + "-" +
                 std::to_string(n - 1) + " (t >= " + fmt(n ? f.times()[first] : 0) + " s)";
  }
  out.histogram = normalized_histogram(rho, 0.0, 1.0, kVoronoiBins);
  out.peaks = find_peaks(out.histogram);
  out.compacity = p.runs[0].compacity;
  return out;
}

void voronoi(const FigurePlan& plan, const PlanPaths& paths, Table& table) {
  for (const Point& p : plan.series.front().points) {
    const VoronoiResult v = voronoi_of(plan, paths, p);
    table.block("C = " + fmt(v.compacity) + " (" + v.label + ")");
    table.text << "# samples " << v.histogram.samples << "; peaks:";
    for (const Peak& pk : v.peaks)
      table.text << " [position " << fmt(pk.position) << " height " << fmt(pk.height) << " width_3/4 "
                 << (pk.status == PeakWidthStatus::kOk ? fmt(pk.width()) : std::string(to_string(pk.status))) << "]";
    table.text << "\n# columns: rho density\n";
    for (std::size_t k = 0; k < v.histogram.density.size(); ++k)
      table.text << fmt(v.histogram.centre(k)) << " " << fmt(v.histogram.density[k]) << "\n";
  }
}

void voronoi_peaks(const FigurePlan& plan, const PlanPaths& paths, Table& table) {
  table.block("peaks of the Voronoi histograms");
  table.text << "# columns: C peak_index(0 = leftmost) position height width_3/4 (nan where the peak has no "
                "3/4-maximum width) width_status\n";
  for (const Point& p : plan.series.front().points) {
    const VoronoiResult v = voronoi_of(plan, paths, p);
    for (std::size_t i = 0; i < v.peaks.size(); ++i) {
      const Peak& pk = v.peaks[i];
      table.text << fmt(v.compacity) << " " << i << " " << fmt(pk.position) << " " << fmt(pk.height) << " "
                 << fmt(pk.status == PeakWidthStatus::kOk ? pk.width() : kNaN) << " " << to_string(pk.status) << "\n";
    }
  }
}

}  // namespace

void write_figure_data(const FigurePlan& plan, const PlanPaths& paths, const Provenance& prov, const std::string& out_dir) {
  fs::create_directories(out_dir);
  Table table;
  std::ostringstream extra;
  switch (plan.kind) {
    case Kind::kSnapshots: snapshots(plan, paths, table, extra); break;
    case Kind::kTimeSeries: time_series(plan, paths, table); break;
    case Kind::kSaturation: saturation(plan, paths, table, extra); break;
    case Kind::kVoronoi: voronoi(plan, paths, table); break;
    case Kind::kVoronoiPeaks: voronoi_peaks(plan, paths, table); break;
  }
  const std::string head = header(plan, paths, prov);
  write_atomically(out_dir + "/" + plan.id + ".dat", head + table.text.str());
  const std::string extra_name = plan.kind == Kind::kSnapshots ? ".summary.dat" : ".fits";
  if (!extra.str().empty() || plan.kind == Kind::kSaturation)
    write_atomically(out_dir + "/" + plan.id + extra_name, head + extra.str());
}

}  // namespace granseg::figures
