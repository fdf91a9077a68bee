#include "sim/neighbours.hpp"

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

  // Counting sort of particles into cells.
  cell_start_.assign(std::size_t(nx) * ny + 1, 0);
  cell_of_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const int ix = std::clamp(static_cast<int>(x[i] / cx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(y[i] / cy), 0, ny - 1);
    cell_of_[i] = static_cast<std::uint32_t>(iy * nx + ix);
    ++cell_start_[cell_of_[i] + 1];
  }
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

namespace granseg {

void ShellLists::build(const std::vector<double>& cx, const std::vector<double>& cy,
                       const std::vector<std::uint8_t>& species, const DiskGeometry& geometry, double shell) {
  const std::uint32_t n = static_cast<std::uint32_t>(cx.size());
  const auto& radius = *geometry.radius_of_species;
  shell_ = shell;
  // The margin is far above the round-off of positions (1e-17 m) and far below any shell.
  inner2_ = shell * (1 - 1e-9) * shell * (1 - 1e-9);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double reach = radius[a] + radius[b] + 2.0 * shell;
      reach2_[a][b] = reach * reach;
    }
  cx_ = cx;
  cy_ = cy;
  species_ = species;
  length_x_ = geometry.length_x;
  length_y_ = geometry.length_y;
  radius_ = {radius[0], radius[1]};
  near_wall_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) mark_near_wall(i);
  // Cells at least one reach wide, so the 3x3 block around a centre's cell holds every centre
  // in reach; never smaller than needed to keep their number near N.
  const double r_max = std::max(radius[0], radius[1]);
  const double range =
      std::max(2.0 * r_max + 2.0 * shell, std::sqrt(geometry.length_x * geometry.length_y / (2.0 * n + 1)));
  nx_ = std::max(1, static_cast<int>(geometry.length_x / range));
  ny_ = std::max(1, static_cast<int>(geometry.length_y / range));
  cell_x_ = geometry.length_x / nx_;
  cell_y_ = geometry.length_y / ny_;
  cell_.resize(n);
  std::vector<std::uint32_t> members(std::size_t(nx_) * ny_, 0);
  std::uint32_t fullest = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    cell_[i] = cell_of(cx_[i], cy_[i]);
    fullest = std::max(fullest, ++members[cell_[i]]);
  }
  // Room for one more than the fullest cell holds now; a cell that fills later widens them all.
  cell_stride_ = 4;
  while (cell_stride_ < fullest + 2) cell_stride_ *= 2;
  cell_slots_.assign(members.size() * cell_stride_, 0);
  for (std::uint32_t i = 0; i < n; ++i) add_to_cell(cell_[i], i);
  // Rows start with room for 8 partners (half a cache line), which the standard scene did not
  // outgrow at any compacity up to 0.74; a row that needs more widens them all (grow). Rows of
  // 16 doubled the lists' memory, which at 10^5 particles cost 6-9 % (docs/performance.md).
  capacity_ = std::max<std::uint32_t>(capacity_, 8);
  list_.assign(std::size_t(n) * capacity_, 0);
  lower_.assign(n, 0);
  count_.assign(n, 0);
  mark_.assign(n, 0);
  epoch_ = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t found = gather_in_reach(i);
    for (std::uint32_t k = 0; k < found; ++k) insert(i, in_reach_[k]);
  }
}

void ShellLists::recentre(std::uint32_t i, double cx, double cy) {
  const std::uint32_t c = cell_of(cx, cy);
  if (c != cell_[i]) {
    remove_from_cell(cell_[i], i);
    add_to_cell(c, i);
    cell_[i] = c;
  }
  cx_[i] = cx;
  cy_[i] = cy;
  mark_near_wall(i);
  // The shell moves by less than its radius, so most partners stay in reach: they keep their
  // places in both rows, those now out of reach leave both, and only centres newly in reach
  // join (the same set as clearing the row and listing afresh).
  if (++epoch_ == 0) {  // the marks wrapped around: forget them all
    std::fill(mark_.begin(), mark_.end(), 0);
    epoch_ = 1;
  }
  const std::uint32_t* row = &list_[std::size_t(i) * capacity_];
  for (std::uint32_t k = 0; k < count_[i];) {
    const std::uint32_t j = row[k];
    if (within_reach(i, j)) {
      mark_[j] = epoch_;
      ++k;
    } else {  // erase refills slot k from slots at or after it, which are still to be seen
      erase(j, i);
      erase(i, j);
    }
  }
  const std::uint32_t found = gather_in_reach(i);
  for (std::uint32_t k = 0; k < found; ++k) {
    const std::uint32_t j = in_reach_[k];
    if (mark_[j] != epoch_) {
      insert(i, j);
      insert(j, i);
    }
  }
}

void ShellLists::mark_near_wall(std::uint32_t i) {
  // Inside the shell i's centre stays within `shell` of the shell's centre (the 1e-6 covers the
  // round-off of both); touching a wall needs the centre within a radius of it.
  const double gap = std::min({cx_[i], length_x_ - cx_[i], cy_[i], length_y_ - cy_[i]});
  near_wall_[i] = gap <= radius_[species_[i]] + shell_ * (1 + 1e-6);
}

std::uint32_t ShellLists::cell_of(double px, double py) const {
  const int ix = std::clamp(static_cast<int>(px / cell_x_), 0, nx_ - 1);
  const int iy = std::clamp(static_cast<int>(py / cell_y_), 0, ny_ - 1);
  return static_cast<std::uint32_t>(iy * nx_ + ix);
}

// Whether a centre in the 3 x 3 cells is in reach is a coin toss: the ones that are get gathered
// without a branch (the slot is always written, and kept if it passes) into in_reach_. As a
// branch per centre it was a fifth of an elastic run's mispredictions.
std::uint32_t ShellLists::gather_in_reach(std::uint32_t i) {
  const int ix = static_cast<int>(cell_[i] % nx_), iy = static_cast<int>(cell_[i] / nx_);
  std::uint32_t found = 0;
  for (int jy = std::max(0, iy - 1); jy <= std::min(ny_ - 1, iy + 1); ++jy)
    for (int jx = std::max(0, ix - 1); jx <= std::min(nx_ - 1, ix + 1); ++jx) {
      const std::uint32_t* cell = cell_block(static_cast<std::uint32_t>(jy * nx_ + jx));
      const std::uint32_t size = cell[0];
      if (in_reach_.size() < found + size) in_reach_.resize(2 * (found + size));
      for (std::uint32_t k = 1; k <= size; ++k) {
        const std::uint32_t j = cell[k];
        in_reach_[found] = j;
        found += static_cast<std::uint32_t>((j != i) & within_reach(i, j));
      }
    }
  return found;
}

void ShellLists::add_to_cell(std::uint32_t c, std::uint32_t i) {
  if (cell_block(c)[0] + 1 == cell_stride_) grow_cells();
  std::uint32_t* cell = cell_block(c);
  cell[++cell[0]] = i;
}

// The last member takes i's slot, as a vector's swap and pop would.
void ShellLists::remove_from_cell(std::uint32_t c, std::uint32_t i) {
  std::uint32_t* cell = cell_block(c);
  std::uint32_t* members = cell + 1;
  *std::find(members, members + cell[0], i) = members[cell[0] - 1];
  --cell[0];
}

void ShellLists::grow_cells() {
  const std::uint32_t wider = 2 * cell_stride_;
  const std::size_t cells = cell_slots_.size() / cell_stride_;
  std::vector<std::uint32_t> slots(cells * wider, 0);
  for (std::size_t c = 0; c < cells; ++c)
    std::copy_n(&cell_slots_[c * cell_stride_], cell_slots_[c * cell_stride_] + 1, &slots[c * wider]);
  cell_slots_.swap(slots);
  cell_stride_ = wider;
}

void ShellLists::insert(std::uint32_t i, std::uint32_t j) {
  if (count_[i] == capacity_) grow();
  std::uint32_t* row = &list_[std::size_t(i) * capacity_];
  if (j < i) {
    row[count_[i]] = row[lower_[i]];
    row[lower_[i]++] = j;
  } else {
    row[count_[i]] = j;
  }
  ++count_[i];
}

void ShellLists::erase(std::uint32_t i, std::uint32_t j) {
  std::uint32_t* row = &list_[std::size_t(i) * capacity_];
  const std::uint32_t k = static_cast<std::uint32_t>(std::find(row, row + count_[i], j) - row);
  const std::uint32_t last = --count_[i];
  if (k < lower_[i]) {
    const std::uint32_t last_lower = --lower_[i];
    row[k] = row[last_lower];
    row[last_lower] = row[last];
  } else {
    row[k] = row[last];
  }
}

void ShellLists::grow() {
  const std::uint32_t wider = 2 * capacity_;
  std::vector<std::uint32_t> list(count_.size() * std::size_t(wider));
  for (std::size_t i = 0; i < count_.size(); ++i) std::copy_n(&list_[i * capacity_], count_[i], &list[i * wider]);
  list_.swap(list);
  capacity_ = wider;
}

}  // namespace granseg
