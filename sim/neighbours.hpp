// Who can collide with whom within the current update window.
//  - VerletList: pairs whose gap was below `skin` when the list was built, found with a cell
//    grid; valid while no particle has moved more than skin/2 from where it was at the build.
//  - ShellLists: per-particle lists (the engine's fast path). Each particle owns a shell, a
//    circle of radius `shell` around a centre; i and j are listed while their centres are closer
//    than R_i + R_j + 2 shell, so no pair left out can touch while both stay in their shells.
//    A particle about to leave its shell gets a new centre and a new list, alone: the cost
//    follows the particles that move, not the fastest one.
//  - AllPairs: every pair, always valid; the slow reference that tests compare against.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sim/always_inline.hpp"

namespace granseg {

struct DiskGeometry {
  double length_x, length_y;                     // box, m
  const std::vector<double>* radius_of_species;  // radius per species id, m
};

class VerletList {
 public:
  // Builds the list from positions (x, y) and species; skin in m.
  void build(const std::vector<double>& x, const std::vector<double>& y, const std::vector<std::uint8_t>& species,
             const DiskGeometry& geometry, double skin);
  template <class F>
  void for_each_neighbour(std::uint32_t i, F&& f) const {
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) f(list_[k]);
  }
  // Each unordered pair once, as (i, j) with i < j.
  template <class F>
  void for_each_pair(F&& f) const {
    const std::uint32_t n = static_cast<std::uint32_t>(start_.size()) - 1;
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t k = first_upper_[i]; k < start_[i + 1]; ++k) f(i, list_[k]);
  }

 private:
  std::vector<std::uint32_t> start_, first_upper_, list_;  // CSR rows: partners < i, then > i
  std::vector<std::uint32_t> cell_start_, cell_members_, cell_of_;
};

class ShellLists {
 public:
  // Centres every shell at (cx, cy), shell radius `shell` in m.
  void build(const std::vector<double>& cx, const std::vector<double>& cy, const std::vector<std::uint8_t>& species,
             const DiskGeometry& geometry, double shell);
  double shell() const { return shell_; }
  // False if no point of i's shell lets i touch a wall: then i cannot reach one while inside.
  bool shell_near_wall(std::uint32_t i) const { return near_wall_[i] != 0; }
  // The most partners a row can hold (a bound for buffers of partners).
  std::uint32_t row_capacity() const { return capacity_; }
  // Whether (px, py) lies outside i's shell, with a margin that absorbs round-off in the list test.
  GRANSEG_ALWAYS_INLINE bool outside_shell(std::uint32_t i, double px, double py) const {
    const double dx = px - cx_[i], dy = py - cy_[i];
    return dx * dx + dy * dy > inner2_;
  }
  // Moves i's shell to (cx, cy) and rebuilds i's list and its place in its partners' lists.
  void recentre(std::uint32_t i, double cx, double cy);
  template <class F>
  void for_each_neighbour(std::uint32_t i, F&& f) const {
    const std::uint32_t* row = &list_[std::size_t(i) * capacity_];
    for (std::uint32_t k = 0; k < count_[i]; ++k) f(row[k]);
  }
  // Row i as an array (what for_each_neighbour walks), for the vector scan.
  const std::uint32_t* row(std::uint32_t i) const { return &list_[std::size_t(i) * capacity_]; }
  std::uint32_t row_size(std::uint32_t i) const { return count_[i]; }
  // The partners j > i: over all i, each pair once.
  template <class F>
  void for_each_upper_neighbour(std::uint32_t i, F&& f) const {
    const std::uint32_t* row = &list_[std::size_t(i) * capacity_];
    for (std::uint32_t k = lower_[i]; k < count_[i]; ++k) f(row[k]);
  }

 private:
  std::uint32_t cell_of(double px, double py) const;
  GRANSEG_ALWAYS_INLINE bool within_reach(std::uint32_t i, std::uint32_t j) const {
    const double dx = cx_[i] - cx_[j], dy = cy_[i] - cy_[j];
    return dx * dx + dy * dy < reach2_[species_[i]][species_[j]];
  }
  // Gathers the centres in reach of i's into in_reach_ and returns their number.
  std::uint32_t gather_in_reach(std::uint32_t i);
  void mark_near_wall(std::uint32_t i);
  std::uint32_t* cell_block(std::uint32_t c) { return &cell_slots_[std::size_t(c) * cell_stride_]; }
  const std::uint32_t* cell_block(std::uint32_t c) const { return &cell_slots_[std::size_t(c) * cell_stride_]; }
  void add_to_cell(std::uint32_t c, std::uint32_t i);
  void remove_from_cell(std::uint32_t c, std::uint32_t i);
  void grow_cells();
  void insert(std::uint32_t i, std::uint32_t j);
  void erase(std::uint32_t i, std::uint32_t j);
  void grow();

  double shell_ = 0, inner2_ = 0;
  std::array<std::array<double, 2>, 2> reach2_{};
  std::vector<double> cx_, cy_;
  std::vector<std::uint8_t> species_, near_wall_;
  double length_x_ = 0, length_y_ = 0;
  std::array<double, 2> radius_{};
  // Row i of list_ (capacity_ slots) holds i's partners below i in [0, lower_[i]), then those
  // above up to count_[i], so for_each_upper_neighbour reads its part without a test per partner.
  std::uint32_t capacity_ = 0;
  std::vector<std::uint32_t> list_, lower_, count_;
  // recentre marks the partners that stay with the current epoch (no clearing between calls).
  std::vector<std::uint32_t> mark_;
  std::uint32_t epoch_ = 0;
  int nx_ = 1, ny_ = 1;
  double cell_x_ = 1, cell_y_ = 1;
  // Cell c's members in one block of cell_stride_ slots, its count first. The blocks of cells
  // side by side in x lie side by side in memory, so the 3 x 3 cells around a centre are three
  // short runs of memory; a vector per cell made each of the nine a lookup of its own, which was
  // the costliest load of a shell move (docs/performance.md).
  std::vector<std::uint32_t> cell_slots_;
  std::uint32_t cell_stride_ = 4;
  std::vector<std::uint32_t> cell_;      // the cell of each centre
  std::vector<std::uint32_t> in_reach_;  // gather_in_reach's partners
};

class AllPairs {
 public:
  void build(const std::vector<double>& x, const std::vector<double>&, const std::vector<std::uint8_t>&,
             const DiskGeometry&, double) {
    n_ = static_cast<std::uint32_t>(x.size());
  }
  template <class F>
  void for_each_neighbour(std::uint32_t i, F&& f) const {
    for (std::uint32_t j = 0; j < n_; ++j)
      if (j != i) f(j);
  }
  std::uint32_t row_capacity() const { return n_; }
  template <class F>
  void for_each_pair(F&& f) const {
    for (std::uint32_t i = 0; i < n_; ++i)
      for (std::uint32_t j = i + 1; j < n_; ++j) f(i, j);
  }

 private:
  std::uint32_t n_ = 0;
};

}  // namespace granseg
