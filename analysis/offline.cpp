#include "analysis/offline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "analysis/disks.hpp"
#include "analysis/export.hpp"
#include "analysis/fits.hpp"
#include "analysis/histogram.hpp"
#include "analysis/insitu.hpp"
#include "analysis/measures.hpp"
#include "analysis/run_file.hpp"
#include "analysis/tables.hpp"
#include "analysis/voronoi.hpp"

namespace granseg::analysis {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

bool has(const std::vector<Measure>& ms, Measure m) {
  for (Measure o : ms)
    if (o == m) return true;
  return false;
}

std::string default_prefix(const std::string& run_file) {
  std::filesystem::path p(run_file);
  if (p.extension() == ".h5") p.replace_extension();
  return p.string();
}

// Collected results of one analysis: scalar series in frame order, and Voronoi densities.
struct Collected {
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::map<std::string, std::vector<double>> series;
  std::vector<double> rho_all, rho_mean, rho_cells;
};

Table time_table(const Collected& c, const std::vector<std::pair<std::string, std::string>>& columns,
                 const std::vector<std::pair<std::string, std::string>>& keys, const std::string& what) {
  Table t;
  t.comments.push_back("granseg analyze: " + what);
  t.keys = keys;
  t.columns.push_back("time_s");
  for (const auto& col : columns) t.columns.push_back(col.second);
  for (std::size_t k = 0; k < c.time.size(); ++k) {
    std::vector<double> row{c.time[k]};
    for (const auto& col : columns) row.push_back(c.series.at(col.first)[k]);
    t.rows.push_back(row);
  }
  return t;
}

}  // namespace

AnalysisOutput analyze(const AnalyzeOptions& o) {
  AnalysisOutput result;
  const auto measures = parse_measures(o.measures, all_measures(), "--measure");
  if (!(o.stripe.pixel > 0)) throw std::invalid_argument("--pixel must be > 0 (units of R_c)");
  if (!(o.stripe.blur >= 0)) throw std::invalid_argument("--blur must be >= 0 (units of R_c)");
  if (!(o.stripe.threshold > 0 && o.stripe.threshold < 1))
    throw std::invalid_argument("--threshold must lie in (0, 1)");
  Collected c;
  Box box;
  double compacity = NAN;
  {
    const RunFile run(o.run_file);
    box = run.box();
    compacity = run.compacity();
    const bool needs_c = has(measures, Measure::kStripeWidth) || has(measures, Measure::kAvailableArea) ||
                         has(measures, Measure::kVoronoi);
    if (needs_c && std::isnan(run.radius()[kC]))
      throw std::invalid_argument(o.run_file + ": no c particles, so W, area and voronoi are undefined");
    if (has(measures, Measure::kAvailableArea) && std::isnan(run.radius()[kP]))
      throw std::invalid_argument(o.run_file + ": no p particles, so the area available to p's has no R_p");
    if (!run.complete()) result.warnings.push_back(o.run_file + " is not marked complete");
    MeasureContext ctx;
    ctx.box = box;
    ctx.radius = run.radius();
    ctx.mass = run.mass();
    ctx.stripe = o.stripe;
    const auto scalars = [&] {
      std::vector<Measure> s;
      for (Measure m : measures)
        if (m != Measure::kVoronoi) s.push_back(m);
      return s;
    }();
    std::vector<double> x, y, vx, vy;
    for (std::size_t k = 0; k < run.times().size(); ++k) {
      const double t = run.times()[k];
      if (t < o.from || t > o.to) continue;
      run.read_frame(k, &x, &y, &vx, &vy);
      c.step.push_back(run.steps()[k]);
      c.time.push_back(t);
      for (const auto& [name, value] : scalar_measures({x, y, vx, vy, run.species()}, scalars, ctx))
        c.series[name].push_back(value);
      if (has(measures, Measure::kVoronoi)) {
        double sum = 0;
        int cells = 0;
        for (double r : voronoi_densities(select_c(x, y, run.species(), ctx.radius[kC]), box)) {
          if (std::isnan(r)) continue;
          c.rho_all.push_back(r);
          sum += r;
          ++cells;
        }
        c.rho_mean.push_back(cells ? sum / cells : NAN);
        c.rho_cells.push_back(cells);
      }
    }
    if (c.time.empty()) {
      const auto& ts = run.times();
      throw std::invalid_argument(
          o.run_file + ": no stored frame with " + number(o.from) + " <= t <= " + number(o.to) +
          " s (--from/--to); the file has " + std::to_string(ts.size()) + " frames" +
          (ts.empty() ? "" : ", t = " + number(ts.front()) + " .. " + number(ts.back()) + " s"));
    }
  }  // the read-only handle is closed before the file is reopened for writing

  const std::string prefix = o.prefix.empty() ? default_prefix(o.run_file) : o.prefix;
  const std::vector<std::pair<std::string, std::string>> base_keys = {{"run_file", o.run_file},
                                                                      {"compacity", number(compacity)},
                                                                      {"frames", std::to_string(c.time.size())},
                                                                      {"from_s", number(c.time.front())},
                                                                      {"to_s", number(c.time.back())}};
  std::vector<std::pair<std::string, Table>> tables;
  std::vector<AnalysisGroup> groups;
  if (has(measures, Measure::kStripeWidth)) {
    auto keys = base_keys;
    keys.insert(keys.end(), {{"pixel_R_c", number(o.stripe.pixel)},
                             {"blur_R_c", number(o.stripe.blur)},
                             {"threshold", number(o.stripe.threshold)}});
    tables.emplace_back("W", time_table(c, {{"W", "W_m"}}, keys, "mean stripe width W of the c domains along x"));
    groups.push_back(time_series("W", c.step, c.time, c.series.at("W")));
  }
  if (has(measures, Measure::kAvailableArea)) {
    tables.emplace_back("area", time_table(c, {{"available_area", "available_area"}}, base_keys,
                                           "area available to the p's, fraction of Lx Ly"));
    groups.push_back(time_series("available_area", c.step, c.time, c.series.at("available_area")));
  }
  if (has(measures, Measure::kTemperature)) {
    std::vector<std::pair<std::string, std::string>> cols;
    for (const char* s : {"c", "p"})
      for (const char* k : {"_x", "_y", ""})
        cols.emplace_back(std::string("temperature_") + s + k, std::string("T_") + s + k + "_J");
    tables.emplace_back(
        "temperature",
        time_table(c, cols, base_keys, "granular temperature T = m <(v - <v>)^2> per species and component, J"));
    for (const auto& col : cols) groups.push_back(time_series(col.first, c.step, c.time, c.series.at(col.first)));
  }
  if (has(measures, Measure::kVoronoi)) {
    const Histogram h = normalized_histogram(c.rho_all, 0.0, o.rho_max, o.bins);
    const auto peaks = find_peaks(h, o.min_peak);
    Table t;
    t.comments.push_back("granseg analyze: normalised histogram of the Voronoi densities rho_i of the c's (unit area)");
    t.keys = base_keys;
    t.keys.insert(t.keys.end(), {{"cells", std::to_string(h.samples)},
                                 {"above_range", std::to_string(h.above)},
                                 {"bins", std::to_string(o.bins)},
                                 {"rho_max", number(o.rho_max)},
                                 {"peaks", std::to_string(peaks.size())}});
    AnalysisGroup g;
    g.name = "voronoi_histogram";
    for (std::size_t k = 0; k < peaks.size(); ++k) {
      const std::string p = "peak_" + std::to_string(k + 1) + "_";
      const bool ok = peaks[k].status == PeakWidthStatus::kOk;
      for (auto* kv : {&t.keys, &g.attributes}) {
        kv->emplace_back(p + "rho", number(peaks[k].position));
        kv->emplace_back(p + "density", number(peaks[k].height));
        kv->emplace_back(p + "width_3_4_max", ok ? number(peaks[k].width()) : "none");
        kv->emplace_back(p + "status", to_string(peaks[k].status));
      }
    }
    t.columns = {"rho", "density"};
    std::vector<double> centres;
    for (std::size_t k = 0; k < h.density.size(); ++k) {
      t.rows.push_back({h.centre(k), h.density[k]});
      centres.push_back(h.centre(k));
    }
    tables.emplace_back("voronoi", t);
    g.reals = {{"rho", centres}, {"density", h.density}};
    groups.push_back(g);
    tables.emplace_back("voronoi_frames", [&] {
      Collected cc = c;
      cc.series["mean_rho"] = c.rho_mean;
      cc.series["cells"] = c.rho_cells;
      return time_table(cc, {{"mean_rho", "mean_rho"}, {"cells", "cells"}}, base_keys,
                        "per frame: mean Voronoi density of the bounded cells inside the box, and their number");
    }());
    groups.push_back(time_series("voronoi_mean_rho", c.step, c.time, c.rho_mean));
  }
  result.prefix = prefix;
  result.tables = std::move(tables);
  result.groups = std::move(groups);
  return result;
}

namespace {

void add_parameters(Table* t, const std::string& prefix, const FitResult& r) {
  t->keys.emplace_back(prefix + "status", r.converged ? "converged" : "failed: " + r.reason);
  if (!r.converged) return;
  for (const auto& p : r.parameters) {
    t->keys.emplace_back(prefix + p.name, number(p.value));
    t->keys.emplace_back(prefix + p.name + "_error", number(p.error));
  }
  t->keys.emplace_back(prefix + "chi2_per_dof", number(r.dof > 0 ? r.chi2 / r.dof : NAN));
  t->keys.emplace_back(prefix + "weighted", r.weighted ? "yes" : "no (errors scaled by sqrt(chi2/dof))");
}

FitOutput fit_saturation_files(const FitOptions& o) {
  FitOutput result;
  if (o.files.empty())
    throw std::invalid_argument("fit saturation takes one or more tables (runs at the same parameters), got none");
  if (o.column.empty()) throw std::invalid_argument("fit saturation needs --column NAME (e.g. W_m, available_area)");
  Table out;
  out.comments.push_back("granseg fit saturation: y(t) = y_sat - (y_sat - y_0) exp(-t / tau), column " + o.column +
                         ", t >= " + number(o.from) + " s");
  std::vector<double> y_sat, y_sat_error;
  double compacity = o.compacity;
  bool failed = false;
  for (std::size_t k = 0; k < o.files.size(); ++k) {
    const Table t = read_table(o.files[k]);
    const auto time = t.column("time_s", o.files[k]);
    const auto y = t.column(o.column, o.files[k]);
    std::vector<double> ts, ys;
    for (std::size_t i = 0; i < time.size(); ++i)
      if (time[i] >= o.from) {
        ts.push_back(time[i]);
        ys.push_back(y[i]);
      }
    const FitResult r = fit_saturation(ts, ys);
    const std::string p = "run_" + std::to_string(k + 1) + ".";
    out.keys.emplace_back(p + "file", o.files[k]);
    out.keys.emplace_back(p + "points", std::to_string(ts.size()));
    add_parameters(&out, p, r);
    if (!r.converged) {
      failed = true;
      continue;
    }
    y_sat.push_back(r.parameter("y_sat").value);
    y_sat_error.push_back(r.parameter("y_sat").error);
    if (std::isnan(o.compacity))
      if (const std::string* cv = t.key("compacity")) {
        const double v = std::stod(*cv);
        if (k > 0 && !(v == compacity)) result.warnings.push_back("the runs have different compacities");
        compacity = v;
      }
  }
  if (failed) {
    result.table = out;
    result.converged = false;
    result.message = "a fit did not converge; no saturated value is given";
    return result;
  }
  // Several runs: their mean and its standard error (two runs: half their difference, Figs. 5
  // and 6); one run: its fit error.
  const RunMean point = y_sat.size() > 1 ? combine_runs(y_sat) : RunMean{y_sat[0], y_sat_error[0]};
  out.keys.emplace_back("error_from", y_sat.size() == 2  ? "half the difference of the two runs"
                                      : y_sat.size() > 2 ? "the standard error of the mean over the runs"
                                                         : "the fit (one run)");
  out.columns = {"C", "y_sat", "error"};
  out.rows.push_back({compacity, point.mean, point.error});
  result.table = out;
  return result;
}

FitOutput fit_transition_table(const FitOptions& o) {
  FitOutput result;
  if (o.files.size() != 1)
    throw std::invalid_argument("fit transition takes one table, got " + std::to_string(o.files.size()));
  const Table t = read_table(o.files[0]);
  const auto c = t.column(o.c_column, o.files[0]);
  const auto w = t.column(o.w_column, o.files[0]);
  const std::vector<double> err =
      t.has_column(o.error_column) ? t.column(o.error_column, o.files[0]) : std::vector<double>{};
  const FitResult sq = fit_sqrt_transition(c, w, err);
  const FitResult sig = fit_sigmoid_transition(c, w, err);
  Table out;
  out.comments.push_back("granseg fit transition of " + o.files[0] + ": columns " + o.c_column + ", " + o.w_column +
                         (err.empty() ? " (no column '" + o.error_column + "': unweighted)" : ", " + o.error_column));
  out.comments.push_back(
      "sqrt: W = B for C < C_t, B + D sqrt(C - C_t) above; sigmoid: W = B + D / (1 + exp(-(C - C_t) / width))");
  add_parameters(&out, "sqrt.", sq);
  add_parameters(&out, "sigmoid.", sig);
  if (!sq.converged || !sig.converged) {
    result.table = out;
    result.converged = false;
    result.message = "a transition fit did not converge; see its status line";
    return result;
  }
  // The fitted curves on a fine grid, for plotting over the data.
  const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
  out.columns = {"C", "W_sqrt", "W_sigmoid"};
  const auto q = [](const FitResult& r, const char* n) { return r.parameter(n).value; };
  for (int k = 0; k <= 200; ++k) {
    const double x = *lo + (*hi - *lo) * k / 200.0;
    const double s = x > q(sq, "C_t") ? std::sqrt(x - q(sq, "C_t")) : 0.0;
    out.rows.push_back({x, q(sq, "B") + q(sq, "D") * s,
                        q(sig, "B") + q(sig, "D") / (1 + std::exp(-(x - q(sig, "C_t")) / q(sig, "width")))});
  }
  result.table = out;
  return result;
}

}  // namespace

FitOutput fit(const FitOptions& o) {
  if (o.form == "saturation") return fit_saturation_files(o);
  if (o.form == "transition") return fit_transition_table(o);
  throw std::invalid_argument("fit: unknown form '" + o.form + "' (allowed: saturation, transition)");
}

std::size_t export_run(const ExportOptions& o) {
  const ExportFormat format = parse_export_format(o.format);
  const LengthUnit unit = parse_length_unit(o.length_unit);
  const RunFile run(o.run_file);
  const FrameRange frames = parse_frame_range(o.frames, run.times().size());
  const std::string temporary = o.output + ".tmp";
  try {
    std::ofstream out(temporary);
    if (!out) throw std::runtime_error("cannot write " + temporary);
    export_frames(run, format, frames, unit, out);
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temporary + " (disk full?)");
  } catch (...) {
    std::filesystem::remove(temporary);
    throw;
  }
  std::filesystem::rename(temporary, o.output);
  return format == ExportFormat::kLammpsData ? 1 : frames.count();
}

}  // namespace granseg::analysis
