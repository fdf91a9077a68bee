#include "neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace granseg {

void VerletList::build(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<std::uint8_t>& species, const DiskGeometry& geometry, double skin) {
  const std::uint32_t n = static_cast<std::uint32_t>(x.size());
  const auto& radius = *geometry.radius_of_species;
  const double r_max = *std::max_element(radius.begin(), radius.end());
  // A cell at least one interaction range wide, so the 3x3 block around a cell holds every
  // partner within the range.
  // Cells are never smaller than needed to keep their number near N (tiny disks in a big box).
  const double range = std::max(2.0 * r_max + skin, std::sqrt(geometry.length_x * geometry.length_y / (2.0 * n + 1)));
  const int nx = std::max(1, static_cast<int>(geometry.length_x / range));
  const int ny = std::max(1, static_cast<int>(geometry.length_y / range));
  const double cx = geometry.length_x / nx, cy = geometry.length_y / ny;

  auto cell_index = [&](double px, double py) {
    const int ix = std::clamp(static_cast<int>(px / cx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(py / cy), 0, ny - 1);
    return static_cast<std::uint32_t>(iy * nx + ix);
  };
  // Counting sort of particles into cells.
  cell_start_.assign(std::size_t(nx) * ny + 1, 0);
  cell_of_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) { cell_of_[i] = cell_index(x[i], y[i]); ++cell_start_[cell_of_[i] + 1]; }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_members_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i) cell_members_[fill[cell_of_[i]]++] = i;
  }

  start_.assign(n + 1, 0);
  first_upper_.assign(n, 0);
  list_.clear();
  list_.reserve(std::size_t(n) * 8);
  for (std::uint32_t i = 0; i < n; ++i) {
    start_[i] = static_cast<std::uint32_t>(list_.size());
    const int ix = static_cast<int>(cell_of_[i] % nx), iy = static_cast<int>(cell_of_[i] / nx);
    for (int dy = -1; dy <= 1; ++dy) {
      const int jy = iy + dy;
      if (jy < 0 || jy >= ny) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx;
        if (jx < 0 || jx >= nx) continue;
        const std::uint32_t c = static_cast<std::uint32_t>(jy * nx + jx);
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const std::uint32_t j = cell_members_[k];
          if (j == i) continue;
          const double reach = radius[species[i]] + radius[species[j]] + skin;
          const double ddx = x[i] - x[j], ddy = y[i] - y[j];
          if (ddx * ddx + ddy * ddy < reach * reach) list_.push_back(j);
        }
      }
    }
    // Partners below i first, then above: for_each_pair takes the upper part. Order inside a
    // part does not matter, since the event queue orders events totally.
    first_upper_[i] = static_cast<std::uint32_t>(
        std::partition(list_.begin() + start_[i], list_.end(), [i](std::uint32_t j) { return j < i; }) - list_.begin());
  }
  start_[n] = static_cast<std::uint32_t>(list_.size());
}

}  // namespace granseg
