// Normalised histograms of the Voronoi densities and their peaks with the full width at 3/4
// maximum (Figs. 7 and 8; the paper follows Ref. [6] in using 3/4 rather than 1/2 maximum).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace granseg::analysis {

struct Histogram {
  double low = 0, high = 1;                          // range of the bins
  std::vector<double> density;                       // counts / (samples in range * bin width): unit area
  std::size_t samples = 0;                           // values inside [low, high]
  std::size_t below = 0, above = 0, not_finite = 0;  // values left out
  double bin_width() const { return (high - low) / static_cast<double>(density.size()); }
  double centre(std::size_t k) const { return low + (static_cast<double>(k) + 0.5) * bin_width(); }
};

// `bins` equal bins over [low, high]; the value `high` itself falls in the last bin.
Histogram normalized_histogram(const std::vector<double>& values, double low, double high, int bins);

// Where a peak's 3/4-maximum width could be measured: kOk, or the histogram stays above 3/4
// of the peak up to the lower (kOpenLow), upper (kOpenHigh) or both ends of the range.
enum class PeakWidthStatus { kOk, kOpenLow, kOpenHigh, kOpenBoth };
const char* to_string(PeakWidthStatus s);

struct Peak {
  std::size_t bin = 0;  // the peak bin
  double position = 0;  // its centre
  double height = 0;    // density at the peak
  PeakWidthStatus status = PeakWidthStatus::kOk;
  double left = 0, right = 0;  // 3/4-maximum crossings (linear between bin centres); valid if kOk
  double width() const { return right - left; }
};

// Peaks: local maxima at least `min_relative_height` times the highest bin, from which the
// histogram falls below 3/4 of the peak on each side (or reaches the range's end) before it
// rises above the peak; a shoulder that never dips to 3/4 is part of the higher peak.
std::vector<Peak> find_peaks(const Histogram& h, double min_relative_height = 0.05);

// How far a peak stands out of its histogram, in standard errors: its height above the key col
// (the higher of the lowest bins reached walking left and right until a higher bin or the range's
// end, beyond which the density is zero: rho lies in [0, 1]), over the combined Poisson error of
// the peak bin and that bin. `variance_inflation` (>= 1) scales the Poisson variance for samples
// that are not independent (the same cells seen in correlated frames).
double peak_prominence_significance(const Histogram& h, const Peak& peak, double variance_inflation);

// The standard error of bin `bin`'s density: Poisson in its count, the variance scaled by
// `variance_inflation` as above.
double density_error(const Histogram& h, std::size_t bin, double variance_inflation);

}  // namespace granseg::analysis
