// Configurations of c's with known answers for the analysis tests (SI units: m).
#pragma once
#include <cmath>
#include <random>

#include "analysis/disks.hpp"

namespace granseg::testing {

inline constexpr double kRc = 7.5e-4;  // R_c, m (Table I)
inline constexpr double kRp = 5.4e-4;  // R_p, m
inline const Box kTray{0.18, 0.09};    // the experimental tray, m

// Touching disks of radius r in columns along y: column i at x0 + i sqrt(3) r, disks at
// y0 + 2 r j, odd columns shifted up by r. Each disk owns the hexagon 2 sqrt(3) r^2.
inline analysis::CDisks hex_columns(double x0, double y0, int columns, int per_column, double r,
                                    int odd_per_column = -1) {
  analysis::CDisks c;
  c.radius = r;
  for (int i = 0; i < columns; ++i) {
    const int m = (i % 2 && odd_per_column >= 0) ? odd_per_column : per_column;
    for (int j = 0; j < m; ++j) {
      c.x.push_back(x0 + i * std::sqrt(3.0) * r);
      c.y.push_back(y0 + 2 * r * j + (i % 2 ? r : 0.0));
    }
  }
  return c;
}

// The same lattice turned by 90 degrees: rows along x at y0 + i sqrt(3) r, disks at
// x0 + 2 r j, odd rows shifted right by r. Its top and bottom edges are straight.
inline analysis::CDisks hex_rows(double x0, double y0, int rows, int per_row, double r) {
  analysis::CDisks c;
  c.radius = r;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < per_row; ++j) {
      c.x.push_back(x0 + 2 * r * j + (i % 2 ? r : 0.0));
      c.y.push_back(y0 + i * std::sqrt(3.0) * r);
    }
  return c;
}

inline analysis::CDisks square_lattice(double x0, double y0, int nx, int ny, double spacing, double r) {
  analysis::CDisks c;
  c.radius = r;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      c.x.push_back(x0 + i * spacing);
      c.y.push_back(y0 + j * spacing);
    }
  return c;
}

// Random sequential addition of n non-overlapping disks inside the box (walls at the edges).
inline analysis::CDisks random_gas(const Box& box, int n, double r, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(r, box.length_x - r), uy(r, box.length_y - r);
  analysis::CDisks c;
  c.radius = r;
  while (static_cast<int>(c.size()) < n) {
    const double x = ux(rng), y = uy(rng);
    bool free = true;
    for (std::size_t k = 0; k < c.size() && free; ++k)
      free = (c.x[k] - x) * (c.x[k] - x) + (c.y[k] - y) * (c.y[k] - y) >= 4 * r * r;
    if (free) {
      c.x.push_back(x);
      c.y.push_back(y);
    }
  }
  return c;
}

}  // namespace granseg::testing
