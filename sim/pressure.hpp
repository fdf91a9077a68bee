// The pressures of a frame, from what the engine accumulates between frames (observables.hpp):
// the collisional virial and each wall's normal momentum. An observer's computation, not the
// engine's: the engine only sums impulses.
#pragma once
#include <array>

#include "sim/observables.hpp"
#include "sim/scene.hpp"

namespace granseg {

struct Pressures {
  double virial = 0;             // N/m
  std::array<double, 4> wall{};  // left, right, bottom, top, N/m
};

// Zero for a frame with no interval since the previous one (the first).
inline Pressures frame_pressures(const Frame& f, const Scene& scene) {
  Pressures p;
  if (!(f.interval > 0)) return p;
  const double lx = scene.box.length_x, ly = scene.box.length_y;
  double kinetic = 0;
  for (const auto& ke : f.kinetic_energy) kinetic += ke[0] + ke[1];
  // 2D virial theorem: P A = sum(m v^2)/2 + sum(r_ij . J_i)/(2 t) with the kinetic term taken at
  // the frame and the collision sum over the interval.
  p.virial = (kinetic + 0.5 * f.totals->virial / f.interval) / (lx * ly);
  // Wall pressure: momentum flux per unit of the length that disk centres can reach.
  const double r_mean = 0.5 * (scene.species[0].radius + scene.species[1].radius);
  const double lengths[4] = {ly - 2 * r_mean, ly - 2 * r_mean, lx - 2 * r_mean, lx - 2 * r_mean};
  for (int w = 0; w < 4; ++w) p.wall[w] = f.totals->wall_impulse[w] / (f.interval * lengths[w]);
  return p;
}

}  // namespace granseg
