#include "analysis/reference_states.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "analysis/voronoi.hpp"

namespace granseg::analysis {

CDisks close_packed_cluster(int n, double radius, const Box& box) {
  if (n < 0) throw std::invalid_argument("close_packed_cluster: negative count");
  const double d = 2.0 * radius, row = std::sqrt(3.0) * radius;
  const double cx = 0.5 * box.length_x, cy = 0.5 * box.length_y;
  // Enough rings of the triangular lattice to hold n sites.
  const int rings = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))) + 2;
  std::vector<std::pair<double, std::pair<double, double>>> sites;
  for (int j = -rings; j <= rings; ++j)
    for (int i = -rings; i <= rings; ++i) {
      const double x = cx + (i + 0.5 * (j & 1)) * d, y = cy + j * row;
      sites.push_back({std::hypot(x - cx, y - cy), {x, y}});
    }
  // Ties broken by position, so the cluster does not depend on the sort's stability.
  std::sort(sites.begin(), sites.end());
  CDisks c;
  c.radius = radius;
  for (int k = 0; k < n; ++k) {
    const auto [x, y] = sites.at(static_cast<std::size_t>(k)).second;
    if (x < radius || x > box.length_x - radius || y < radius || y > box.length_y - radius)
      throw std::invalid_argument("close_packed_cluster: " + std::to_string(n) +
                                  " c's do not fit the box in one cluster");
    c.x.push_back(x);
    c.y.push_back(y);
  }
  return c;
}

double one_cluster_available_area(int n, double radius_c, double radius_p, const Box& box) {
  return available_area_fraction(close_packed_cluster(n, radius_c, box), box, radius_p);
}

}  // namespace granseg::analysis
