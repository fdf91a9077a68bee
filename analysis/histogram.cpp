#include "analysis/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granseg::analysis {

Histogram normalized_histogram(const std::vector<double>& values, double low, double high, int bins) {
  if (bins < 1) throw std::invalid_argument("histogram needs at least 1 bin, got " + std::to_string(bins));
  if (!(high > low)) throw std::invalid_argument("histogram range needs high > low");
  Histogram h;
  h.low = low;
  h.high = high;
  h.density.assign(static_cast<std::size_t>(bins), 0.0);
  for (double v : values) {
    if (!std::isfinite(v)) {
      ++h.not_finite;
      continue;
    }
    if (v < low) {
      ++h.below;
      continue;
    }
    if (v > high) {
      ++h.above;
      continue;
    }
    const auto k = std::min(static_cast<std::size_t>((v - low) / h.bin_width()), h.density.size() - 1);
    h.density[k] += 1;
    ++h.samples;
  }
  if (h.samples > 0)
    for (double& d : h.density) d /= static_cast<double>(h.samples) * h.bin_width();
  return h;
}

const char* to_string(PeakWidthStatus s) {
  switch (s) {
    case PeakWidthStatus::kOk: return "ok";
    case PeakWidthStatus::kOpenLow: return "no_width_open_at_low_end";
    case PeakWidthStatus::kOpenHigh: return "no_width_open_at_high_end";
    case PeakWidthStatus::kOpenBoth: return "no_width_open_at_both_ends";
  }
  return "?";
}

namespace {

enum class Walk { kCrossed, kOpen, kHigher };

// Walks from the peak bin in direction `step` until the density falls below `level`;
// `crossing` gets the linear interpolation between the last two bin centres.
Walk walk(const Histogram& h, std::size_t peak, int step, double level, double* crossing) {
  const auto n = static_cast<long>(h.density.size());
  const double top = h.density[peak];
  for (long k = static_cast<long>(peak) + step;; k += step) {
    if (k < 0 || k >= n) return Walk::kOpen;
    const double d = h.density[k];
    // Ties to the left belong to the plateau's first bin, which is the one reported.
    if (d > top || (step < 0 && d == top)) return Walk::kHigher;
    if (d < level) {
      const double d_in = h.density[k - step];
      const double frac = (d_in - level) / (d_in - d);
      *crossing = h.centre(static_cast<std::size_t>(k - step)) + step * frac * h.bin_width();
      return Walk::kCrossed;
    }
  }
}

}  // namespace

std::vector<Peak> find_peaks(const Histogram& h, double min_relative_height) {
  std::vector<Peak> peaks;
  if (h.density.empty()) return peaks;
  const double highest = *std::max_element(h.density.begin(), h.density.end());
  if (!(highest > 0)) return peaks;
  for (std::size_t k = 0; k < h.density.size(); ++k) {
    const double d = h.density[k];
    if (d < min_relative_height * highest || d <= 0) continue;
    Peak p;
    p.bin = k;
    p.position = h.centre(k);
    p.height = d;
    const Walk l = walk(h, k, -1, 0.75 * d, &p.left);
    const Walk r = walk(h, k, +1, 0.75 * d, &p.right);
    if (l == Walk::kHigher || r == Walk::kHigher) continue;
    if (l == Walk::kOpen && r == Walk::kOpen)
      p.status = PeakWidthStatus::kOpenBoth;
    else if (l == Walk::kOpen)
      p.status = PeakWidthStatus::kOpenLow;
    else if (r == Walk::kOpen)
      p.status = PeakWidthStatus::kOpenHigh;
    peaks.push_back(p);
  }
  return peaks;
}

double peak_prominence_significance(const Histogram& h, const Peak& peak, double variance_inflation) {
  const auto& d = h.density;
  if (d.empty() || h.samples == 0) return 0;
  const std::size_t k = std::min(peak.bin, d.size() - 1);
  auto lowest_towards = [&](int step) {
    double lowest = d[k];
    for (long i = static_cast<long>(k) + step;; i += step) {
      if (i < 0 || i >= static_cast<long>(d.size())) return 0.0;  // past the range's end
      if (d[i] > d[k]) return lowest;
      lowest = std::min(lowest, d[i]);
    }
  };
  const double col = std::max(lowest_towards(-1), lowest_towards(+1));
  const double error = std::sqrt(variance_inflation * (d[k] + col) / (static_cast<double>(h.samples) * h.bin_width()));
  return error > 0 ? (d[k] - col) / error : 0.0;
}

double density_error(const Histogram& h, std::size_t bin, double variance_inflation) {
  if (bin >= h.density.size() || h.samples == 0) return NAN;
  // density = count / (samples * bin width), so var(density) = density / (samples * bin width).
  return std::sqrt(variance_inflation * h.density[bin] / (static_cast<double>(h.samples) * h.bin_width()));
}

}  // namespace granseg::analysis
