// Who can collide with whom within the current update window.
//  - VerletList: pairs whose gap was below `skin` when the list was built, found with a cell
//    grid; valid while no particle has moved more than skin/2 from where it was at the build.
//  - AllPairs: every pair, always valid; the slow reference that tests compare against.
#pragma once
#include <cstdint>
#include <vector>

namespace granseg {

struct DiskGeometry {
  double length_x, length_y;   // box, m
  const std::vector<double>* radius_of_species;  // radius per species id, m
};

class VerletList {
 public:
  static constexpr bool kAlwaysValid = false;
  // Builds the list from positions (x, y) and species; skin in m.
  void build(const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<std::uint8_t>& species, const DiskGeometry& geometry, double skin);
  template <class F> void for_each_neighbour(std::uint32_t i, F&& f) const {
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) f(list_[k]);
  }
  // Each unordered pair once, as (i, j) with i < j.
  template <class F> void for_each_pair(F&& f) const {
    const std::uint32_t n = static_cast<std::uint32_t>(start_.size()) - 1;
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t k = first_upper_[i]; k < start_[i + 1]; ++k) f(i, list_[k]);
  }

 private:
  std::vector<std::uint32_t> start_, first_upper_, list_;  // CSR rows: partners < i, then > i
  std::vector<std::uint32_t> cell_start_, cell_members_, cell_of_;
};

class AllPairs {
 public:
  static constexpr bool kAlwaysValid = true;
  void build(const std::vector<double>& x, const std::vector<double>&, const std::vector<std::uint8_t>&,
             const DiskGeometry&, double) { n_ = static_cast<std::uint32_t>(x.size()); }
  template <class F> void for_each_neighbour(std::uint32_t i, F&& f) const {
    for (std::uint32_t j = 0; j < n_; ++j) if (j != i) f(j);
  }
  template <class F> void for_each_pair(F&& f) const {
    for (std::uint32_t i = 0; i < n_; ++i) for (std::uint32_t j = i + 1; j < n_; ++j) f(i, j);
  }

 private:
  std::uint32_t n_ = 0;
};

}  // namespace granseg
