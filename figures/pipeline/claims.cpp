#include "claims.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

namespace granseg::figures {
namespace {

// A data table as written by figure_data.cpp: blocks of numeric rows (non-numeric tokens NaN).
struct Block {
  std::string title;
  std::vector<std::vector<double>> rows;
  std::vector<double> column(std::size_t c) const {
    std::vector<double> out;
    for (const auto& r : rows) out.push_back(c < r.size() ? r[c] : NAN);
    return out;
  }
};

struct TableError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<Block> read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TableError("no data table " + path + " (run `make " + std::filesystem::path(path).stem().string() + "` first)");
  std::vector<Block> blocks;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# block", 0) == 0) { blocks.push_back({line.substr(line.find(':') + 2), {}}); continue; }
    if (line.empty() || line[0] == '#') continue;
    if (blocks.empty()) blocks.push_back({"", {}});
    std::istringstream s(line);
    std::vector<double> row;
    std::string tok;
    while (s >> tok) {
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      row.push_back(end && *end == 0 ? v : NAN);
    }
    blocks.back().rows.push_back(row);
  }
  return blocks;
}

std::map<std::string, double> read_fits(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, double> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) out[line.substr(0, eq)] = std::strtod(line.c_str() + eq + 3, nullptr);
  }
  return out;
}

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += v[i];
  return s / static_cast<double>(to - from);
}

// Standard error of the mean of v[from, to) from its scatter, counting blocks of `corr`
// consecutive samples as one independent sample (the series are time-correlated).
double standard_error(const std::vector<double>& v, std::size_t from, std::size_t to, std::size_t corr) {
  const double m = mean(v, from, to);
  double var = 0;
  for (std::size_t i = from; i < to; ++i) var += (v[i] - m) * (v[i] - m);
  var /= static_cast<double>(to - from - 1);
  const double independent = std::max(1.0, static_cast<double>(to - from) / static_cast<double>(corr));
  return std::sqrt(var / independent);
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

struct Late {
  double early, late, late_error;
};

// Early: 5-15 % of the run, after the first relaxation from the replica initial condition
// (the tiles' wall layering dissolves within about a second); late: the last 25 %. The error
// of the late mean treats 1 s of series as one independent sample (W and the area relax over
// seconds). A block of several runs (columns 2... after their mean in column 1) adds the
// standard error of the runs' late means: at 1/16 of the tray the pattern a run ends in
// scatters its late value by more than its own time series shows.
Late early_and_late(const Block& b) {
  const auto t = b.column(0), y = b.column(1);
  const std::size_t n = y.size();
  const std::size_t e0 = n / 20, e1 = std::max(e0 + 1, 3 * n / 20), l = n - std::max<std::size_t>(2, n / 4);
  const double dt = n > 1 ? (t.back() - t.front()) / static_cast<double>(n - 1) : 1.0;
  const auto corr = static_cast<std::size_t>(std::max(1.0, 1.0 / dt));
  Late out{mean(y, e0, e1), mean(y, l, n), standard_error(y, l, n, corr)};
  const std::size_t columns = b.rows.empty() ? 0 : b.rows.front().size();
  if (columns >= 4) {
    std::vector<double> lates;
    for (std::size_t c = 2; c < columns; ++c) lates.push_back(mean(b.column(c), l, n));
    out.late_error = std::hypot(out.late_error, standard_error(lates, 0, lates.size(), 1));  // s / sqrt(runs)
  }
  return out;
}

using Check = std::function<ClaimResult(const std::string& dir)>;

// Saturation table rows: x, mean, error, initial, per-run values.
struct SatRow {
  double x, sat, error, initial;
};
std::vector<SatRow> saturation_rows(const Block& b) {
  std::vector<SatRow> out;
  for (const auto& r : b.rows) out.push_back({r[0], r[1], r[2], r[3]});
  return out;
}

// A rise counts as segregation when it exceeds three error bars of the late-time value.
bool segregated(const SatRow& r) { return r.sat - r.initial > 3 * r.error; }

ClaimResult claim_coarsening(const std::string& dir, const std::string& id) {
  const auto blocks = read_table(dir + "/" + id + ".summary.dat");
  // The snapshots' own W is one frame each, set by chance contacts of a few c's (the first
  // ranged over 1.0-1.8 mm between realisations at 1/16 of the tray): the claim reads the
  // whole run's series of W (in situ) and of the available area instead.
  const Late area = early_and_late(blocks.at(1)), w = early_and_late(blocks.at(2));
  ClaimResult r;
  r.claim = "the c's coarsen into domains: W and the available area grow (late means above their values at 5-15 % "
            "of the run by 3 errors)";
  r.passed = w.late > w.early + 3 * w.late_error && area.late > area.early + 3 * area.late_error;
  r.measured = "W " + fmt(w.early) + " -> " + fmt(w.late) + " +- " + fmt(w.late_error) + " m, available area " +
               fmt(area.early) + " -> " + fmt(area.late) + " +- " + fmt(area.late_error);
  return r;
}

ClaimResult claim_fig2(const std::string& dir) {
  const auto blocks = read_table(dir + "/fig2.summary.dat");
  const auto& p = blocks.at(0).rows;
  ClaimResult r;
  r.claim = "gas (C = 0.446), liquid (0.582), stripes (0.717): W and the available area rise in that order";
  r.passed = p.at(0)[3] < p.at(2)[3] && p.at(0)[4] < p.at(1)[4] && p.at(1)[4] < p.at(2)[4];
  r.measured = "W " + fmt(p[0][3]) + ", " + fmt(p[1][3]) + ", " + fmt(p[2][3]) + " m; area " + fmt(p[0][4]) + ", " +
               fmt(p[1][4]) + ", " + fmt(p[2][4]);
  return r;
}

ClaimResult claim_flat_then_rise(const std::string& dir, const std::string& id, const std::string& what) {
  const auto blocks = read_table(dir + "/" + id + ".dat");
  const Late low = early_and_late(blocks.front()), high = early_and_late(blocks.back());
  ClaimResult r;
  r.claim = what + " stays flat at the lowest C (late - early within 3 errors or 20 %) and rises at the highest "
            "(late > early + 3 errors)";
  const bool flat = std::abs(low.late - low.early) < std::max(3 * low.late_error, 0.2 * low.early);
  const bool rises = high.late > high.early + 3 * high.late_error;
  r.passed = flat && rises;
  r.measured = "lowest C: " + fmt(low.early) + " -> " + fmt(low.late) + " +- " + fmt(low.late_error) +
               "; highest C: " + fmt(high.early) + " -> " + fmt(high.late) + " +- " + fmt(high.late_error);
  return r;
}

ClaimResult claim_fig4(const std::string& dir) {
  ClaimResult r = claim_flat_then_rise(dir, "fig4", "the available area");
  const auto blocks = read_table(dir + "/fig4.dat");
  // Order: each curve's late mean above the next lower C's, allowing 3 combined errors (seven
  // comparisons, several of them between gas states of nearly equal area: at 2 errors one of
  // the seven would fail by chance about once in seven realisations).
  int inversions = 0;
  std::string lates;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Late li = early_and_late(blocks[i]);
    lates += (i ? ", " : "") + fmt(li.late);
    if (i == 0) continue;
    const Late lp = early_and_late(blocks[i - 1]);
    if (li.late < lp.late - 3 * std::hypot(li.late_error, lp.late_error)) ++inversions;
  }
  r.claim += "; the late-time curves keep the order of C";
  r.passed = r.passed && inversions == 0;
  r.measured += "; late values by C: " + lates + " (" + std::to_string(inversions) + " inversions)";
  return r;
}

ClaimResult claim_fig5(const std::string& dir) {
  const auto rows = saturation_rows(read_table(dir + "/fig5.dat").at(0));
  const auto fits = read_fits(dir + "/fig5.fits");
  ClaimResult r;
  r.claim = "W_sat(C) rises sigmoidally, steepest between C = 0.52 and 0.66 (sigmoid C_t within 2 errors of that range)";
  const bool ok = fits.count("sigmoid_ok") && fits.at("sigmoid_ok") == 1;
  const double ct = ok ? fits.at("sigmoid_C_t") : NAN, err = ok ? fits.at("sigmoid_C_t_err") : NAN;
  const bool rises = rows.back().sat > rows.front().sat + 3 * std::hypot(rows.back().error, rows.front().error);
  r.passed = ok && rises && ct > 0.52 - 2 * err && ct < 0.66 + 2 * err;
  r.measured = "W_sat " + fmt(rows.front().sat) + " +- " + fmt(rows.front().error) + " m (C = " + fmt(rows.front().x) +
               ") -> " + fmt(rows.back().sat) + " +- " + fmt(rows.back().error) + " m (C = " + fmt(rows.back().x) +
               "); sigmoid C_t = " + (ok ? fmt(ct) + " +- " + fmt(err) : "fit failed") +
               (fits.count("sqrt_C_t") ? "; sqrt-form C_t = " + fmt(fits.at("sqrt_C_t")) + " +- " + fmt(fits.at("sqrt_C_t_err")) : "");
  return r;
}

ClaimResult claim_fig6(const std::string& dir) {
  const auto blocks = read_table(dir + "/fig6.dat");
  const auto rows = saturation_rows(blocks.at(0));
  const auto still = saturation_rows(blocks.at(1)).at(0);
  const auto& same_c = rows.back();
  ClaimResult r;
  r.claim = "the late-time available area rises with C (highest above lowest by 3 errors); without oscillatory "
            "driving it stays mixed: below the driven value by 3 errors, rising less than half as much";
  // A hard-disk mixture clusters its large disks a little even without the drive (depletion,
  // and the species' different bath temperatures), so "no segregation" is a rise small against
  // the driven one, not zero. At 1/16 of the tray that rise scatters between realisations: 0.06
  // to 0.37 of the driven one over six of them (docs/profiles.md), so the limit is a half.
  const bool rises = same_c.sat > rows.front().sat + 3 * std::hypot(same_c.error, rows.front().error);
  const double still_rise = still.sat - still.initial, driven_rise = same_c.sat - same_c.initial;
  const bool still_mixed = still.sat < same_c.sat - 3 * std::hypot(still.error, same_c.error) &&
                           still_rise < 0.5 * driven_rise;
  r.passed = rises && still_mixed;
  r.measured = "area_sat " + fmt(rows.front().sat) + " (C = " + fmt(rows.front().x) + ") -> " + fmt(same_c.sat) +
               " +- " + fmt(same_c.error) + " (C = " + fmt(same_c.x) + ", rise " + fmt(driven_rise) +
               "); no oscillation: " + fmt(still.initial) + " -> " + fmt(still.sat) + " +- " + fmt(still.error) +
               " (rise " + fmt(still_rise) + ")";
  return r;
}

// Peaks are listed in the histogram block's comment line; read them from the .dat header.
std::vector<std::pair<double, double>> peaks_of_block(const std::string& path, int block) {
  std::ifstream in(path);
  std::string line;
  int current = -1;
  std::vector<std::pair<double, double>> out;  // position, height
  while (std::getline(in, line)) {
    if (line.rfind("# block", 0) == 0) ++current;
    if (current != block || line.rfind("# samples", 0) != 0) continue;
    std::size_t at = 0;
    while ((at = line.find("[position ", at)) != std::string::npos) {
      const double pos = std::strtod(line.c_str() + at + 10, nullptr);
      const auto h = line.find("height ", at);
      out.emplace_back(pos, std::strtod(line.c_str() + h + 7, nullptr));
      ++at;
    }
  }
  return out;
}

// The peak that holds most c's: each peak owns the histogram between the lowest bins that
// separate it from its neighbours. Height alone would pick the narrow peak of the few isolated
// c's at high C (the paper's "small fraction of isolated c's"), which at 1/16 of the tray is
// taller than the broad peak of the clustered ones in about half the realisations.
struct MainPeak {
  double position = NAN, share = NAN;  // share: fraction of the histogram's weight
};
MainPeak main_peak(const Block& histogram, std::vector<std::pair<double, double>> peaks) {
  const auto rho = histogram.column(0), density = histogram.column(1);
  if (peaks.empty() || rho.size() < 2) return {};
  std::sort(peaks.begin(), peaks.end());
  auto bin_of = [&](double x) {
    return static_cast<std::size_t>(std::min_element(rho.begin(), rho.end(), [x](double a, double b) {
                                      return std::abs(a - x) < std::abs(b - x);
                                    }) - rho.begin());
  };
  std::vector<std::size_t> edges{0};  // first bin of each peak's basin
  for (std::size_t k = 1; k < peaks.size(); ++k) {
    const std::size_t a = bin_of(peaks[k - 1].first), b = bin_of(peaks[k].first);
    edges.push_back(static_cast<std::size_t>(std::min_element(density.begin() + a, density.begin() + b + 1) - density.begin()));
  }
  edges.push_back(density.size());
  double total = 0;
  for (double d : density) total += d;
  MainPeak best;
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    double weight = 0;
    for (std::size_t i = edges[k]; i < edges[k + 1]; ++i) weight += density[i];
    if (!(weight / total <= best.share)) best = {peaks[k].first, weight / total};
  }
  return best;
}

ClaimResult claim_fig7(const std::string& dir) {
  const std::string path = dir + "/fig7.dat";
  const auto blocks = read_table(path);
  const int last = static_cast<int>(blocks.size()) - 1;
  const MainPeak low = main_peak(blocks.front(), peaks_of_block(path, 0));
  const MainPeak high = main_peak(blocks.back(), peaks_of_block(path, last));
  ClaimResult r;
  r.claim = "crossover: the histogram peaks at low density for the lowest C and at high density for the highest "
            "(the peak holding most c's moves up by more than 0.2 in rho, 5 bins)";
  r.passed = std::isfinite(low.position) && std::isfinite(high.position) && high.position > low.position + 0.2;
  auto text = [](const MainPeak& p) {
    return std::isfinite(p.position) ? "rho = " + fmt(p.position) + " (" + fmt(100 * p.share) + " % of the c's)" : std::string("none");
  };
  r.measured = "main peak at " + text(low) + " for the lowest C, " + text(high) + " for the highest";
  return r;
}

ClaimResult claim_fig8(const std::string& dir) {
  const auto rows = read_table(dir + "/fig8.dat").at(0).rows;
  // Rows: C, index, position, height, width. Rightmost peak position per C.
  std::map<double, double> rightmost, leftmost;
  for (const auto& row : rows) {
    rightmost[row[0]] = std::max(rightmost.count(row[0]) ? rightmost[row[0]] : -1.0, row[2]);
    leftmost[row[0]] = std::min(leftmost.count(row[0]) ? leftmost[row[0]] : 2.0, row[2]);
  }
  ClaimResult r;
  r.claim = "the most probable density moves from the low-density peak to a high-density peak as C rises "
            "(rightmost peak at the highest C above the leftmost at the lowest by > 0.2)";
  r.passed = !rows.empty() && rightmost.rbegin()->second > leftmost.begin()->second + 0.2;
  r.measured = "leftmost peak " + fmt(leftmost.begin()->second) + " at C = " + fmt(leftmost.begin()->first) +
               ", rightmost " + fmt(rightmost.rbegin()->second) + " at C = " + fmt(rightmost.rbegin()->first);
  return r;
}

std::string rises_text(const std::vector<SatRow>& rows) {
  std::string s;
  for (const auto& r : rows) s += (s.empty() ? "" : ", ") + fmt(r.x) + ": " + fmt(r.initial) + " -> " + fmt(r.sat) + " +- " + fmt(r.error);
  return s;
}

ClaimResult claim_fig9(const std::string& dir) {
  const auto blocks = read_table(dir + "/fig9.dat");
  const auto low = saturation_rows(blocks.at(0)), standard = saturation_rows(blocks.at(1));
  ClaimResult r;
  r.claim = "with sigma -> 0.1 sigma every compacity segregates (late available area above the homogeneous start "
            "by 3 errors)";
  r.passed = std::all_of(low.begin(), low.end(), segregated);
  r.measured = "low noise " + rises_text(low) + "; standard " + rises_text(standard);
  return r;
}

ClaimResult claim_mixed_then_segregated(const std::string& dir, const std::string& id) {
  const auto rows = saturation_rows(read_table(dir + "/" + id + ".dat").at(0));
  ClaimResult r;
  r.claim = "mixed at the lowest C, segregated at the highest: the rise of the available area over the start is "
            "larger at the highest C by 3 errors, and significant there";
  const double low = rows.front().sat - rows.front().initial, high = rows.back().sat - rows.back().initial;
  r.passed = segregated(rows.back()) && high > low + 3 * std::hypot(rows.front().error, rows.back().error);
  r.measured = rises_text(rows);
  return r;
}

ClaimResult claim_fig11(const std::string& dir) {
  const auto rows = saturation_rows(read_table(dir + "/fig11.dat").at(0));
  ClaimResult r;
  r.claim = "the late-time available area falls with the noise strength (lowest sigma above highest by 3 errors)";
  r.passed = rows.front().sat > rows.back().sat + 3 * std::hypot(rows.front().error, rows.back().error);
  r.measured = rises_text(rows);
  return r;
}

ClaimResult claim_snapshot_segregates(const std::string& dir, const std::string& id, const std::string& what) {
  const auto blocks = read_table(dir + "/" + id + ".summary.dat");
  const Block& series = blocks.at(1);
  const Late l = early_and_late(series);
  ClaimResult r;
  r.claim = what + ": the available area rises (late mean above its value at 5-15 % of the run by 3 errors)";
  r.passed = l.late > l.early + 3 * l.late_error;
  r.measured = "available area " + fmt(l.early) + " -> " + fmt(l.late) + " +- " + fmt(l.late_error);
  return r;
}

}  // namespace

ClaimResult check_claim(const std::string& id, const std::string& dir) {
  static const std::map<std::string, Check> checks = {
      {"fig1", [](const std::string& d) { return claim_coarsening(d, "fig1"); }},
      {"fig2", claim_fig2},
      {"fig3", [](const std::string& d) { return claim_flat_then_rise(d, "fig3", "W"); }},
      {"fig4", claim_fig4},
      {"fig5", claim_fig5},
      {"fig6", claim_fig6},
      {"fig7", claim_fig7},
      {"fig8", claim_fig8},
      {"fig9", claim_fig9},
      {"fig10", [](const std::string& d) { return claim_mixed_then_segregated(d, "fig10"); }},
      {"fig11", claim_fig11},
      {"fig12", [](const std::string& d) { return claim_mixed_then_segregated(d, "fig12"); }},
      {"fig13", [](const std::string& d) { return claim_snapshot_segregates(d, "fig13", "the cold c's segregate without driving"); }},
      {"fig14", [](const std::string& d) { return claim_snapshot_segregates(d, "fig14", "asymmetric noise segregates the c's"); }},
      {"fig15", [](const std::string& d) { return claim_snapshot_segregates(d, "fig15", "T_p = 1600 T_c coagulates the c's"); }},
  };
  const auto it = checks.find(id);
  if (it == checks.end()) return {false, "no claim defined for " + id, ""};
  try {
    return it->second(dir);
  } catch (const std::exception& e) {
    return {false, "data table unreadable", e.what()};
  }
}

}  // namespace granseg::figures
