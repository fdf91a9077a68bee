#include "sim/engine.hpp"

#include <algorithm>
#include <cmath>

#include "sim/window_loop.hpp"

namespace granseg {

std::unique_ptr<EngineImpl> Engine::make_loop(const Scene& scene, const Checkpoint& from,
                                              const EngineOptions& options) {
  validate_scene(scene);
  if (from.state.size() != static_cast<std::size_t>(scene.particle_count()))
    throw std::invalid_argument("engine: the state holds " + std::to_string(from.state.size()) +
                                " particles but the scene asks for " + std::to_string(scene.particle_count()));
  if (options.reference_path) return std::make_unique<WindowLoop<ReferenceBackend>>(scene, from, options);
  return std::make_unique<WindowLoop<FastBackend>>(scene, from, options);
}

Checkpoint fresh_start(ParticleState initial) {
  initial.t_pos.assign(initial.size(), 0.0);
  initial.t_vel.assign(initial.size(), 0.0);
  initial.t_coll.assign(initial.size(), -1e300);
  initial.counter.assign(initial.size(), 0);
  Checkpoint c;
  c.state = std::move(initial);
  return c;
}

// Scenes without Langevin forces (no damping, no noise) and with still walls change velocities
// only at collisions: nothing fixes their windows.
bool is_force_free(const Scene& scene) {
  for (const SpeciesParams& p : scene.species)
    if (p.count > 0 && (std::isfinite(p.relaxation_time()) || p.noise_x > 0 || p.noise_y > 0)) return false;
  return !(scene.tray.end_walls_move && scene.tray.end_wall_amplitude != 0 && scene.tray.angular_frequency() != 0);
}

bool vector_scan_available() {
#if defined(GRANSEG_VECTOR_SCAN) && (defined(__x86_64__) || defined(_M_X64))
  static const bool available = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return available;
#else
  return false;
#endif
}

Engine::Engine(const Scene& scene, ParticleState initial, EngineOptions options)
    : impl_(make_loop(scene, fresh_start(std::move(initial)), options)) {}

Engine::Engine(const Scene& scene, const Checkpoint& cp, EngineOptions options)
    : impl_(make_loop(scene, cp, options)) {}

Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

void Engine::run_until(double t_end, Observer& observer) { impl_->run_until(t_end, observer); }
double Engine::time() const { return impl_->time(); }
double Engine::update_window() const { return impl_->update_window(); }
double Engine::window_length() const { return impl_->window_length(); }
const ParticleState& Engine::state() const { return impl_->state(); }
const Observables& Engine::observables() const { return impl_->observables(); }
Checkpoint Engine::checkpoint() const { return impl_->checkpoint(); }

double Engine::max_overlap() const {
  // Brute force on purpose: the checker must not share the neighbour code it checks.
  const ParticleState& s = impl_->state();
  const Scene& sc = impl_->scene();
  const double t = impl_->time();
  const std::size_t n = s.size();
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = s.x[i] + s.vx[i] * (t - s.t_pos[i]);
    y[i] = s.y[i] + s.vy[i] * (t - s.t_pos[i]);
  }
  double worst = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = sc.species[s.species[i]].radius;
    worst = std::max({worst, ri - x[i], x[i] + ri - sc.box.length_x, ri - y[i], y[i] + ri - sc.box.length_y});
    for (std::size_t j = i + 1; j < n; ++j) {
      const double rj = sc.species[s.species[j]].radius;
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      const double reach = ri + rj;
      if (std::abs(dx) > reach || std::abs(dy) > reach) continue;
      worst = std::max(worst, reach - std::sqrt(dx * dx + dy * dy));
    }
  }
  return worst;
}

}  // namespace granseg
