#include "figures/pipeline/drift.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "analysis/tables.hpp"
#include "figures/pipeline/figure_tables.hpp"
#include "figures/pipeline/plan.hpp"

namespace granseg::figures {
namespace {

namespace fs = std::filesystem;
using analysis::Table;

// A value's error is named K_error in the data tables and K_err among the fits' parameters.
const std::vector<std::string> kErrorSuffixes = {"_error", "_err"};

// K for an error's name K_error or K_err, else "".
std::string error_of(const std::string& name) {
  for (const auto& suffix : kErrorSuffixes)
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return name.substr(0, name.size() - suffix.size());
  return "";
}

std::string fmt(double v) { return analysis::significant(v, 4); }

double as_number(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    return used == text.size() ? v : NAN;
  } catch (const std::exception&) { return NAN; }
}

// "series:main/C=0.4010": what the block holds, and the keys that tell its blocks apart.
std::string block_label(const Table& t) {
  const std::string* holds = t.key(layout::kBlock);
  std::string label = holds ? *holds : "block";
  if (const std::string* s = t.key(layout::kSeries)) label += ":" + *s;
  if (const std::string* c = t.key(layout::kC)) label += "/C=" + fmt(as_number(*c));
  std::replace(label.begin(), label.end(), ' ', '_');  // a measures file's names have no spaces
  return label;
}

void key_measures(const Table& t, const std::string& label, std::vector<Measure>& out) {
  for (const auto& [name, text] : t.keys) {
    const std::string base = error_of(name);
    const std::string* value = base.empty() ? nullptr : t.key(base);
    if (!value) continue;
    out.push_back({label + "/" + base, as_number(*value), as_number(text), false});
  }
}

void column_measures(const Table& t, const std::string& label, const std::string& source, std::vector<Measure>& out) {
  if (t.columns.empty()) return;
  const std::vector<double> row_key = t.column(t.columns.front(), source);
  for (const auto& name : t.columns) {
    const std::string base = error_of(name);
    if (base.empty() || !t.has_column(base)) continue;
    const auto values = t.column(base, source), errors = t.column(name, source);
    for (std::size_t i = 0; i < values.size(); ++i)
      out.push_back(
          {label + "/" + t.columns.front() + "=" + fmt(row_key[i]) + "/" + base, values[i], errors[i], false});
  }
}

// Where a peak's top could have been: the run of bins around its top bin whose density is within
// two combined errors (sqrt 2 times the top's error, the bins' errors being alike) of the top's.
// The farthest of them, at least one bin away, is the position's resolution: which bin of a
// plateau is highest is chance.
double position_resolution(const std::vector<double>& rho, const std::vector<double>& density, double position,
                           double height_error, double bin) {
  std::size_t top = 0;
  for (std::size_t i = 0; i < rho.size(); ++i)
    if (std::abs(rho[i] - position) < std::abs(rho[top] - position)) top = i;
  if (rho.empty() || !(height_error > 0) || !(std::abs(rho[top] - position) < 0.5 * bin)) return bin;
  const double floor = density[top] - 2 * std::sqrt(2.0) * height_error;
  double farthest = bin;
  for (int step : {-1, 1})
    for (long i = static_cast<long>(top) + step; i >= 0 && i < static_cast<long>(rho.size()) && density[i] >= floor;
         i += step)
      farthest = std::max(farthest, std::abs(rho[i] - position));
  return farthest;
}

// Each significant peak of each compacity and peak rule, in order of position: its position,
// judged to its resolution, and its height with its standard error; and their number. Not only
// the highest: where two peaks have near-equal heights, which is highest is chance.
void peak_measures(const std::vector<Table>& tables, const std::string& source, std::vector<Measure>& out) {
  double bin = NAN;
  std::vector<const Table*> histograms;
  for (const auto& t : tables)
    if (const std::string* h = t.key(layout::kBlock); h && *h == layout::kHistogramBlock && t.rows.size() > 1) {
      const auto rho = t.column("rho", source);
      bin = rho[1] - rho[0];
      histograms.push_back(&t);
    }
  // The histogram of compacity c (its key holds c to 6 digits) and rule: rho and density.
  const auto histogram_of = [&](double c, double rule) -> std::pair<std::vector<double>, std::vector<double>> {
    for (const Table* t : histograms)
      if (const std::string* k = t->key(layout::kC); k && std::abs(as_number(*k) - c) < 1e-5 * std::abs(c))
        return {t->column("rho", source), t->column(rule == 0 ? "density" : "density_clipped", source)};
    return {};
  };
  for (const auto& t : tables) {
    const std::string* h = t.key(layout::kBlock);
    if (!h || *h != layout::kPeaksBlock) continue;
    const auto c = t.column("C", source), rule = t.column("rule", source), position = t.column("position", source),
               height = t.column("height", source), significance = t.column("significance", source);
    const std::vector<double> height_error =
        t.has_column("height_error") ? t.column("height_error", source) : std::vector<double>(c.size(), NAN);
    std::map<std::pair<double, double>, std::vector<std::size_t>> peaks;  // rows by (C, rule), in position order
    for (std::size_t i = 0; i < c.size(); ++i) {
      auto& rows = peaks[{c[i], rule[i]}];
      if (significance[i] >= layout::kPeakSignificance) rows.push_back(i);
    }
    for (auto& [k, rows] : peaks) {
      std::sort(rows.begin(), rows.end(), [&](std::size_t x, std::size_t y) { return position[x] < position[y]; });
      const auto [rho, density] = histogram_of(k.first, k.second);
      const std::string label = "peaks/C=" + fmt(k.first) + "/rule=" + fmt(k.second);
      out.push_back({label + "/count", static_cast<double>(rows.size()), 0, true});
      for (std::size_t n = 0; n < rows.size(); ++n) {
        const std::size_t i = rows[n];
        const std::string peak = label + "/peak=" + std::to_string(n + 1);
        out.push_back({peak + "/position", position[i],
                       position_resolution(rho, density, position[i], height_error[i], bin), true});
        out.push_back({peak + "/height", height[i], height_error[i], false});
      }
    }
    return;
  }
}

bool usable(const Measure& m) { return std::isfinite(m.value) && std::isfinite(m.error) && m.error > 0; }

std::map<std::string, const Measure*> by_name(const std::vector<Measure>& measures) {
  std::map<std::string, const Measure*> out;
  for (const auto& m : measures) out[m.name] = &m;
  return out;
}

// A resolution measure agrees with the reference's when within its resolution (rounding spared).
bool within_resolution(const Measure& now, const Measure& reference) {
  return std::abs(now.value - reference.value) <= reference.error * (1 + 1e-9);
}

}  // namespace

std::vector<Measure> figure_measures(const std::string& id, const std::string& data_dir) {
  std::vector<Measure> out;
  const std::string data = data_dir + "/" + id + ".dat";
  if (!fs::exists(data)) throw std::runtime_error("no data table " + data + " (run `make " + id + "` first)");
  for (const std::string& path : {data, data_dir + "/" + id + ".summary.dat"}) {
    if (!fs::exists(path)) continue;
    const std::vector<Table> tables = analysis::read_tables(path);
    std::map<std::string, int> seen;  // blocks with the same label (a point's runs) numbered in order
    for (const auto& t : tables) {
      std::string label = block_label(t);
      if (const int n = seen[label]++; n > 0) label.append(1, '#').append(std::to_string(n + 1));
      key_measures(t, label, out);
      const std::string* holds = t.key(layout::kBlock);
      if (!holds || *holds != layout::kPeaksBlock) column_measures(t, label, path, out);  // peaks: peak_measures
    }
    peak_measures(tables, path, out);
  }
  return out;
}

std::string measure_group(const std::string& name) {
  std::string group;
  std::istringstream parts(name);
  for (std::string part; std::getline(parts, part, '/');) {
    if (part.rfind("C=", 0) == 0 || part.rfind("x=", 0) == 0 || part.rfind("peak=", 0) == 0) continue;
    group += (group.empty() ? "" : "/") + part;
  }
  return group;
}

RealisationScales realisation_scales(const std::vector<Measure>& first, const std::vector<Measure>& second) {
  const auto named = by_name(second);
  struct Sum {
    double chi2 = 0;
    int n = 0;
  };
  std::map<std::string, Sum> groups;
  for (const auto& a : first) {
    const auto it = named.find(a.name);
    if (a.resolution || it == named.end() || !usable(a) || !usable(*it->second)) continue;
    const Measure& b = *it->second;
    if (a.value == b.value && a.error == b.error) continue;
    Sum& g = groups[measure_group(a.name)];
    g.chi2 += (a.value - b.value) * (a.value - b.value) / (a.error * a.error + b.error * b.error);
    ++g.n;
  }
  Sum pooled;
  RealisationScales scales;
  const auto scale = [](const Sum& s) { return RealisationScale{std::max(1.0, std::sqrt(s.chi2 / s.n)), s.n}; };
  for (const auto& [group, sum] : groups) {
    if (sum.n >= kMinGroup) {
      scales[group] = scale(sum);
    } else {
      pooled.chi2 += sum.chi2;
      pooled.n += sum.n;
    }
  }
  if (pooled.n > 0) scales[kPooledGroup] = scale(pooled);
  return scales;
}

RealisationScale scale_of(const RealisationScales& scales, const std::string& name) {
  if (const auto it = scales.find(measure_group(name)); it != scales.end()) return it->second;
  if (const auto it = scales.find(kPooledGroup); it != scales.end()) return it->second;
  return {};
}

std::vector<std::string> realisation_dependent(const std::vector<Measure>& first, const std::vector<Measure>& second) {
  const auto named = by_name(second);
  std::vector<std::string> out;
  for (const auto& a : first) {
    if (!a.resolution) continue;
    const auto it = named.find(a.name);
    if (it == named.end() || !within_resolution(*it->second, a)) out.push_back(a.name);
  }
  return out;
}

namespace {
constexpr const char* kScaleRow = "realisation_scale";
}

void write_measures(const std::string& path, const std::vector<Measure>& measures,
                    const std::vector<std::string>& provenance, const RealisationScales& scales) {
  std::ostringstream text;
  for (const auto& line : provenance) text << "# " << line << "\n";
  char b[64];
  if (!scales.empty())
    text << "# " << kScaleRow << " GROUP FACTOR DOF: the errors' multiplier for a quantity (\"" << kPooledGroup
         << "\": those at fewer than " << kMinGroup << " points), from DOF measures of two realisations\n";
  for (const auto& [group, scale] : scales) {
    std::snprintf(b, sizeof b, " %.6g %d\n", scale.factor, scale.dof);
    text << kScaleRow << " " << group << b;
  }
  text << "# name value error kind (error: standard error, or for kind resolution the bin width)\n";
  for (const auto& m : measures) {
    text << m.name;
    for (double v : {m.value, m.error}) {
      std::snprintf(b, sizeof b, " %.17g", v);
      text << b;
    }
    text << (m.resolution ? " resolution\n" : " statistical\n");
  }
  write_atomically(path, text.str());
}

Reference read_measures(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  Reference out;
  std::string line;
  for (int number = 1; std::getline(f, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::string name, value, error, kind, rest;
    row >> name >> value >> error;
    const auto where = [&] { return path + ":" + std::to_string(number) + ": "; };
    row >> kind;
    if (name == kScaleRow) {  // realisation_scale GROUP FACTOR DOF
      const double factor = as_number(error), dof = as_number(kind);
      if (value.empty() || !(factor >= 1) || !(dof >= 1 && dof == std::floor(dof) && dof < 1e9) || (row >> rest))
        throw std::runtime_error(where() + "expected \"" + kScaleRow +
                                 " GROUP FACTOR DOF\" (FACTOR >= 1, DOF an integer >= 1), got \"" + line + "\"");
      out.scales[value] = {factor, static_cast<int>(dof)};
      continue;
    }
    Measure m{name, as_number(value), as_number(error), kind == "resolution"};
    if (m.name.empty() || (kind != "statistical" && kind != "resolution") || (row >> rest))
      throw std::runtime_error(where() + "expected \"name value error statistical|resolution\", got \"" + line + "\"");
    out.measures.push_back(m);
  }
  return out;
}

double bonferroni_z(int n, double false_alarm, int dof) {
  const double tail = false_alarm / (2.0 * std::max(n, 1));
  return dof > 0 ? gsl_cdf_tdist_Qinv(tail, dof) : gsl_cdf_ugaussian_Qinv(tail);
}

std::string DriftResult::text() const {
  std::string s = std::to_string(compared) + " measures compared";
  if (scaled > 0) s += ", " + std::to_string(scaled) + " with errors scaled by the scatter between realisations";
  if (statistical > 0)
    s += "; nearest its threshold: " + fmt(worst_z) + " combined errors (" + worst + "), threshold " +
         fmt(worst_threshold);
  for (const auto& d : drifted) s += "; DRIFT " + d;
  return s;
}

DriftResult compare_measures(const std::vector<Measure>& now, const Reference& reference, double false_alarm) {
  const auto named = by_name(now);
  struct Pair {
    const Measure *ref, *now;
  };
  std::vector<Pair> statistical, resolution;
  DriftResult r;
  for (const auto& ref : reference.measures) {
    const auto it = named.find(ref.name);
    if (it == named.end()) {
      ++r.missing;
      r.drifted.push_back(ref.name + " is missing");
      continue;
    }
    const Measure& m = *it->second;
    if (!std::isfinite(ref.value) && !std::isfinite(m.value)) continue;  // both undefined: nothing to judge
    if (ref.resolution) {
      resolution.push_back({&ref, &m});
      continue;
    }
    // A value without an error (a single run's) is not judged: no tolerance can be stated for it.
    const double e = std::hypot(ref.error, m.error);
    if (std::isfinite(e) && e > 0) statistical.push_back({&ref, &m});
  }
  r.compared = static_cast<int>(statistical.size() + resolution.size());
  r.statistical = static_cast<int>(statistical.size());
  for (const auto& [ref, m] : statistical) {
    const RealisationScale scale = scale_of(reference.scales, ref->name);
    r.scaled += scale.dof > 0 ? 1 : 0;
    const double threshold = bonferroni_z(r.statistical, false_alarm, scale.dof);
    const double e = scale.factor * std::hypot(ref->error, m->error), z = std::abs(m->value - ref->value) / e;
    const std::string numbers = ref->name + ": " + fmt(m->value) + " against " + fmt(ref->value) + " +- " + fmt(e);
    if (r.worst.empty() || !(z / threshold <= r.worst_z / r.worst_threshold)) {  // a NaN value is the worst there is
      r.worst_z = std::isfinite(z) ? z : INFINITY;
      r.worst_threshold = threshold;
      r.worst = numbers;
    }
    if (!(z <= threshold))
      r.drifted.push_back(numbers + " (" + fmt(z) + " combined errors, threshold " + fmt(threshold) + ")");
  }
  for (const auto& [ref, m] : resolution) {
    if (!within_resolution(*m, *ref))
      r.drifted.push_back(ref->name + ": " + fmt(m->value) + " against " + fmt(ref->value) + " (bin " +
                          fmt(ref->error) + ")");
  }
  return r;
}

}  // namespace granseg::figures
