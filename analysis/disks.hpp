// The c's of one frame as the Sec. III measures see them: centres and one radius.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/scene.hpp"

namespace granseg::analysis {

struct CDisks {
  std::vector<double> x, y;  // centres, m
  double radius = 0;         // R_c, m
  std::size_t size() const { return x.size(); }
};

// The particles of species kC, in index order (so in-situ and offline see the same order).
inline CDisks select_c(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<std::uint8_t>& species, double radius_c) {
  CDisks c;
  c.radius = radius_c;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (species[i] == kC) {
      c.x.push_back(x[i]);
      c.y.push_back(y[i]);
    }
  return c;
}

}  // namespace granseg::analysis
