#include "initial.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "langevin.hpp"
#include "neighbours.hpp"
#include "rng.hpp"

namespace granseg {
namespace {

// Pushes overlapping disks apart until every gap exceeds margin * (R_i + R_j). Returns the
// largest remaining relative overlap (<= 0 on success).
double relax_overlaps(ParticleState& s, const Scene& scene, int max_sweeps) {
  const std::vector<double> radius = {scene.species[kC].radius, scene.species[kP].radius};
  // Pairs are pushed apart to a gap of 2 * margin but only need 1 * margin to pass, so the
  // last pushes never drown in round-off.
  const double margin = 1e-6;
  const double lx = scene.box.length_x, ly = scene.box.length_y;
  const std::size_t n = s.size();
  std::vector<double> dx(n), dy(n);
  VerletList pairs;
  double worst = INFINITY;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    pairs.build(s.x, s.y, s.species, {lx, ly, &radius}, 0.05 * std::min(radius[0], radius[1]));
    std::fill(dx.begin(), dx.end(), 0.0);
    std::fill(dy.begin(), dy.end(), 0.0);
    worst = -INFINITY;
    pairs.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const double contact = (radius[s.species[i]] + radius[s.species[j]]) * (1 + margin);
      const double ex = s.x[i] - s.x[j], ey = s.y[i] - s.y[j];
      const double d = std::sqrt(ex * ex + ey * ey);
      worst = std::max(worst, (contact - d) / contact);
      const double overlap = contact * (1 + margin) - d;
      if (overlap <= 0) return;
      // Slightly more than half the overlap each, so touching pairs end up apart.
      const double push = 0.55 * overlap / std::max(d, 1e-12 * contact);
      dx[i] += ex * push; dy[i] += ey * push;
      dx[j] -= ex * push; dy[j] -= ey * push;
    });
    for (std::size_t i = 0; i < n; ++i) {
      const double r = radius[s.species[i]] * (1 + 2 * margin);
      s.x[i] = std::clamp(s.x[i] + dx[i], r, lx - r);
      s.y[i] = std::clamp(s.y[i] + dy[i], r, ly - r);
    }
    if (worst <= 0) return worst;
  }
  return worst;
}

}  // namespace

ParticleState make_initial_state(const Scene& scene) {
  validate_scene(scene);
  // Independent of the engine's stream (seeded with scene.seed) by a fixed offset.
  RandomStream rng(scene.seed ^ 0x5EEDC0FFEEull);
  const int n = scene.particle_count();
  ParticleState s;
  s.resize(n);
  const double lx = scene.box.length_x, ly = scene.box.length_y;
  for (int i = 0; i < n; ++i) {
    const int sp = i < scene.species[kC].count ? kC : kP;
    const double r = scene.species[sp].radius;
    s.species[i] = static_cast<std::uint8_t>(sp);
    s.x[i] = r + (lx - 2 * r) * rng.uniform();
    s.y[i] = r + (ly - 2 * r) * rng.uniform();
  }
  const double worst = relax_overlaps(s, scene, 20000);
  if (worst > 0) {
    std::ostringstream m;
    m << scene.source << ": the random_relaxed generator could not remove all overlaps at compacity C = "
      << scene.compacity() << " (largest overlap left " << worst
      << " of a contact distance after 20000 sweeps); lower the compacity (key 'composition.compacity' or "
         "'species.p.count')";
    throw SceneError(m.str());
  }
  const double omega = scene.tray.angular_frequency();
  for (int i = 0; i < n; ++i) {
    const SpeciesParams& q = scene.species[s.species[i]];
    const double drive = (scene.tray.driving && q.feels_tray) ? omega * scene.tray.amplitude : 0.0;
    const AxisLangevin ax{q.relaxation_time(), q.noise_x / q.mass, drive, omega};
    const AxisLangevin ay{q.relaxation_time(), q.noise_y / q.mass, 0.0, omega};
    // Start in the free particle's steady state: periodic response plus thermal spread.
    auto spread = [&](const AxisLangevin& a) {
      const double var = stationary_variance(a);
      return std::isfinite(var) && var > 0 ? std::sqrt(var) : scene.initial.velocity_rms;
    };
    s.vx[i] = periodic_response(ax, 0.0) + spread(ax) * rng.gaussian();
    s.vy[i] = spread(ay) * rng.gaussian();
  }
  return s;
}

}  // namespace granseg
