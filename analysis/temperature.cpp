#include "analysis/temperature.hpp"

namespace granseg::analysis {

std::array<SpeciesTemperature, 2> granular_temperature(const std::vector<double>& vx, const std::vector<double>& vy,
                                                       const std::vector<std::uint8_t>& species,
                                                       const std::array<double, 2>& mass) {
  // Two passes (mean, then squared deviations): the drift can be far larger than the spread.
  std::array<double, 2> mx{}, my{};
  std::array<SpeciesTemperature, 2> t{};
  for (std::size_t i = 0; i < vx.size(); ++i) {
    mx[species[i]] += vx[i];
    my[species[i]] += vy[i];
    ++t[species[i]].count;
  }
  for (int s = 0; s < 2; ++s)
    if (t[s].count > 0) {
      mx[s] /= t[s].count;
      my[s] /= t[s].count;
    }
  for (std::size_t i = 0; i < vx.size(); ++i) {
    const int s = species[i];
    t[s].x += (vx[i] - mx[s]) * (vx[i] - mx[s]);
    t[s].y += (vy[i] - my[s]) * (vy[i] - my[s]);
  }
  for (int s = 0; s < 2; ++s)
    if (t[s].count > 0) {
      t[s].x *= mass[s] / t[s].count;
      t[s].y *= mass[s] / t[s].count;
    }
  return t;
}

}  // namespace granseg::analysis
