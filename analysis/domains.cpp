#include "analysis/domains.hpp"

#include <boost/pending/disjoint_sets.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "analysis/stripe_width.hpp"

namespace granseg::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Every pair of c's closer than `bond`, found through a grid of cells at least `bond` wide over
// the c's bounding box (c's outside the box included), so each c is compared with its own and
// the eight adjacent cells only.
template <class Visit>
void for_each_bonded_pair(const CDisks& c, double bond, Visit visit) {
  const std::size_t n = c.size();
  const auto [x_lo, x_hi] = std::minmax_element(c.x.begin(), c.x.end());
  const auto [y_lo, y_hi] = std::minmax_element(c.y.begin(), c.y.end());
  const double width = *x_hi - *x_lo, height = *y_hi - *y_lo;
  // Cells no smaller than needed for about one c each, so a tiny bond cannot ask for a huge grid.
  const double nd = static_cast<double>(n);
  const double h = std::max({bond, std::sqrt(width * height / nd), (width + height) / nd});
  if (!(h > 0)) {  // all c's at one point
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) visit(i, j);
    return;
  }
  const int nx = static_cast<int>(width / h) + 1, ny = static_cast<int>(height / h) + 1;
  auto cell_of = [&](std::size_t k) {
    const int i = std::min(nx - 1, static_cast<int>((c.x[k] - *x_lo) / h));
    const int j = std::min(ny - 1, static_cast<int>((c.y[k] - *y_lo) / h));
    return std::pair{i, j};
  };
  // Counting sort of the c's by cell: members of cell q are order[start[q] .. start[q + 1]).
  std::vector<std::size_t> start(static_cast<std::size_t>(nx) * ny + 1, 0), order(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto [i, j] = cell_of(k);
    ++start[static_cast<std::size_t>(j) * nx + i + 1];
  }
  for (std::size_t q = 1; q < start.size(); ++q) start[q] += start[q - 1];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const auto [i, j] = cell_of(k);
    order[fill[static_cast<std::size_t>(j) * nx + i]++] = k;
  }
  const double bond2 = bond * bond;
  for (std::size_t a = 0; a < n; ++a) {
    const auto [i, j] = cell_of(a);
    for (int jj = std::max(0, j - 1); jj <= std::min(ny - 1, j + 1); ++jj)
      for (int ii = std::max(0, i - 1); ii <= std::min(nx - 1, i + 1); ++ii) {
        const std::size_t q = static_cast<std::size_t>(jj) * nx + ii;
        for (std::size_t m = start[q]; m < start[q + 1]; ++m) {
          const std::size_t b = order[m];
          if (b <= a) continue;  // each pair once
          const double ex = c.x[a] - c.x[b], ey = c.y[a] - c.y[b];
          if (ex * ex + ey * ey < bond2) visit(a, b);
        }
      }
  }
}

// First distance (m) at which the normalised autocorrelation corr(k) / corr(0), k the lag in
// pixels of side `pixel`, falls below 1/e, interpolated linearly; +infinity when it does not
// up to lag max_lag. Lags are evaluated one at a time, so a short length costs few passes.
double one_over_e_length(const std::function<double(int)>& corr, int max_lag, double pixel) {
  const double threshold = std::exp(-1.0), c0 = corr(0);
  double previous = 1.0;
  for (int k = 1; k <= max_lag; ++k) {
    const double now = corr(k) / c0;
    if (now < threshold) return pixel * ((k - 1) + (previous - threshold) / (previous - now));
    previous = now;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

ClusterStats c_clusters(const CDisks& c, const Box& box, double bond_m, int min_size, double touch_m) {
  if (!(bond_m > 0) || !std::isfinite(bond_m))
    throw std::invalid_argument("cluster bond must be a finite length > 0, got " + std::to_string(bond_m));
  ClusterStats s;
  const std::size_t n = c.size();
  if (n == 0) {
    s.mean_size_per_c = s.largest_fraction = s.wall_attached_fraction = kNaN;
    return s;
  }
  boost::disjoint_sets_with_storage<> sets(n);
  for_each_bonded_pair(c, bond_m, [&](std::size_t a, std::size_t b) { sets.union_set(a, b); });

  std::vector<int> members(n, 0);
  std::vector<char> at_wall(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t root = sets.find_set(k);
    ++members[root];
    const double gap = std::min({c.x[k], box.length_x - c.x[k], c.y[k], box.length_y - c.y[k]}) - c.radius;
    if (gap <= touch_m) at_wall[root] = 1;
  }
  long long sum_sq = 0, attached = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (members[r] == 0) continue;
    s.sizes.push_back(members[r]);
    sum_sq += static_cast<long long>(members[r]) * members[r];
    if (at_wall[r] && members[r] >= min_size) attached += members[r];
  }
  std::sort(s.sizes.begin(), s.sizes.end(), std::greater<>());
  const double nd = static_cast<double>(n);
  s.mean_size_per_c = static_cast<double>(sum_sq) / nd;
  s.largest_fraction = s.sizes.front() / nd;
  s.wall_attached_fraction = static_cast<double>(attached) / nd;
  return s;
}

WallDensity wall_density(const CDisks& c, const Box& box, double strip_m) {
  if (!(strip_m > 0) || !(2 * strip_m < std::min(box.length_x, box.length_y)))
    throw std::invalid_argument("wall strip must be > 0 and below half the shorter box side, got " +
                                std::to_string(strip_m));
  const double lx = box.length_x, ly = box.length_y;
  long long in_x = 0, in_y = 0, bulk = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const bool x_strip = c.x[k] < strip_m || c.x[k] > lx - strip_m;
    const bool y_strip = c.y[k] < strip_m || c.y[k] > ly - strip_m;
    in_x += x_strip;
    in_y += y_strip;
    bulk += !x_strip && !y_strip;
  }
  if (bulk == 0) return {kNaN, kNaN};
  const double bulk_density = static_cast<double>(bulk) / ((lx - 2 * strip_m) * (ly - 2 * strip_m));
  return {static_cast<double>(in_x) / (2 * strip_m * ly) / bulk_density,
          static_cast<double>(in_y) / (2 * strip_m * lx) / bulk_density};
}

DomainAnisotropy domain_anisotropy(const CDisks& c, const Box& box, double pixel_m) {
  return image_anisotropy(pixellate(c, box, pixel_m));
}

DomainAnisotropy domain_anisotropy(const CDisks& c, const Box& box, const StripeWidthParams& params) {
  PixelImage im = pixellate(c, box, params.pixel * c.radius);
  gaussian_blur(im, params.blur * c.radius);
  for (double& v : im.value) v = v > params.threshold ? 1.0 : 0.0;
  return image_anisotropy(std::move(im));
}

DomainAnisotropy image_anisotropy(PixelImage im) {
  const int nx = im.nx, ny = im.ny;
  double mean = 0;
  for (double v : im.value) mean += v;
  mean /= static_cast<double>(im.value.size());
  for (double& v : im.value) v -= mean;
  double variance = 0;
  for (double v : im.value) variance += v * v;
  if (!(variance > 0)) return {kNaN, kNaN};  // uniform image: no domains to measure

  // Mean over all rows (columns) of the products of pixels k apart along x (y), without wrap.
  auto corr_x = [&](int k) {
    double sum = 0;
    for (int j = 0; j < ny; ++j) {
      const double* row = &im.value[static_cast<std::size_t>(j) * nx];
      for (int i = 0; i + k < nx; ++i) sum += row[i] * row[i + k];
    }
    return sum / (static_cast<double>(ny) * (nx - k));
  };
  auto corr_y = [&](int k) {
    double sum = 0;
    for (int j = 0; j + k < ny; ++j) {
      const double* row = &im.value[static_cast<std::size_t>(j) * nx];
      const double* other = &im.value[static_cast<std::size_t>(j + k) * nx];
      for (int i = 0; i < nx; ++i) sum += row[i] * other[i];
    }
    return sum / (static_cast<double>(nx) * (ny - k));
  };
  return {one_over_e_length(corr_x, nx / 2, im.dx), one_over_e_length(corr_y, ny / 2, im.dy)};
}

}  // namespace granseg::analysis
