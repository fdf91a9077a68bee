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

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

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

// The highest peak of each compacity and peak rule, its position judged to the histogram's bin.
void peak_measures(const std::vector<Table>& tables, const std::string& source, std::vector<Measure>& out) {
  double bin = NAN;
  for (const auto& t : tables)
    if (const std::string* h = t.key(layout::kBlock); h && *h == layout::kHistogramBlock && t.rows.size() > 1) {
      const auto rho = t.column("rho", source);
      bin = rho[1] - rho[0];
      break;
    }
  for (const auto& t : tables) {
    const std::string* h = t.key(layout::kBlock);
    if (!h || *h != layout::kPeaksBlock) continue;
    const auto c = t.column("C", source), rule = t.column("rule", source), position = t.column("position", source),
               height = t.column("height", source);
    std::map<std::pair<double, double>, std::size_t> main;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const auto k = std::make_pair(c[i], rule[i]);
      if (!main.count(k) || height[i] > height[main[k]]) main[k] = i;
    }
    for (const auto& [k, i] : main)
      out.push_back({"peaks/C=" + fmt(k.first) + "/rule=" + fmt(k.second) + "/main_position", position[i], bin, true});
    return;
  }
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
      column_measures(t, label, path, out);
    }
    peak_measures(tables, path, out);
  }
  return out;
}

void write_measures(const std::string& path, const std::vector<Measure>& measures,
                    const std::vector<std::string>& provenance) {
  std::ostringstream text;
  for (const auto& line : provenance) text << "# " << line << "\n";
  text << "# name value error kind (error: standard error, or for kind resolution the bin width)\n";
  char b[64];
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

std::vector<Measure> read_measures(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::vector<Measure> out;
  std::string line;
  for (int number = 1; std::getline(f, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    Measure m;
    std::string value, error, kind, rest;
    row >> m.name >> value >> error >> kind;
    m.value = as_number(value);
    m.error = as_number(error);
    if (m.name.empty() || (kind != "statistical" && kind != "resolution") || (row >> rest))
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": expected \"name value error statistical|resolution\", got \"" + line + "\"");
    m.resolution = kind == "resolution";
    out.push_back(m);
  }
  return out;
}

double bonferroni_z(int n, double false_alarm) { return gsl_cdf_ugaussian_Qinv(false_alarm / (2.0 * std::max(n, 1))); }

std::string DriftResult::text() const {
  std::string s = std::to_string(compared) + " measures compared";
  if (statistical > 0)
    s += "; the largest difference " + fmt(worst_z) + " combined errors (" + worst + "), the threshold " +
         fmt(z_threshold);
  if (missing > 0) s += "; " + std::to_string(missing) + " missing from the new tables";
  for (const auto& d : drifted) s += "; DRIFT " + d;
  return s;
}

DriftResult compare_measures(const std::vector<Measure>& now, const std::vector<Measure>& reference,
                             double false_alarm) {
  std::map<std::string, const Measure*> by_name;
  for (const auto& m : now) by_name[m.name] = &m;
  struct Pair {
    const Measure *ref, *now;
  };
  std::vector<Pair> statistical, resolution;
  DriftResult r;
  for (const auto& ref : reference) {
    const auto it = by_name.find(ref.name);
    if (it == by_name.end()) {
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
  r.z_threshold = bonferroni_z(static_cast<int>(statistical.size()), false_alarm);
  for (const auto& [ref, m] : statistical) {
    const double e = std::hypot(ref->error, m->error), z = std::abs(m->value - ref->value) / e;
    const std::string numbers = ref->name + ": " + fmt(m->value) + " against " + fmt(ref->value) + " +- " + fmt(e);
    if (r.worst.empty() || !(z <= r.worst_z)) {  // a NaN value is the worst there is
      r.worst_z = std::isfinite(z) ? z : INFINITY;
      r.worst = numbers;
    }
    if (!(z <= r.z_threshold)) r.drifted.push_back(numbers + " (" + fmt(z) + " combined errors)");
  }
  for (const auto& [ref, m] : resolution) {
    if (!(std::abs(m->value - ref->value) <= ref->error * (1 + 1e-9)))
      r.drifted.push_back(ref->name + ": " + fmt(m->value) + " against " + fmt(ref->value) + " (bin " +
                          fmt(ref->error) + ")");
  }
  return r;
}

}  // namespace granseg::figures
