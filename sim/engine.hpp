// The event-driven integrator of the paper's Sec. II B (steps 1-11). Knows nothing of files.
#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/collapse.hpp"  // CollapseError: simulated time stopped advancing (inelastic collapse)
#include "sim/observables.hpp"
#include "sim/scene.hpp"
#include "sim/state.hpp"

namespace granseg {

struct EngineOptions {
  // The slow reference path: all-pairs prediction and a plain sorted event list. Given the
  // same scene, state and seed it produces bit-identical trajectories to the fast path.
  bool reference_path = false;
  // Neighbour skin (twice the radius of each particle's shell), m; 0 picks 0.55 of the smallest
  // radius present with update windows of t_minupdate/2 and 0.9 in adaptive windows (tuned in
  // docs/performance.md). Results do not depend on it.
  double skin = 0;
  // How a scene without Langevin forces (no damping or noise, still walls: velocities change
  // only at collisions) is run. kAdaptiveWindows: update windows whose length follows the
  // collision rate (a power of two times t_minupdate/2, chosen after every window; see
  // docs/model.md); kSceneWindows: windows of t_minupdate/2, as a scene with forces. Scenes with
  // forces always run in windows of t_minupdate/2.
  enum class ForceFreeLoop { kAdaptiveWindows, kSceneWindows };
  ForceFreeLoop force_free_loop = ForceFreeLoop::kAdaptiveWindows;
  // Scans the neighbour rows eight partners at a time where the CPU has AVX-512 (see
  // vector_scan_available); false keeps the scalar loop. The same bits either way.
  bool vector_scan = true;
};

// Whether the scene has no Langevin forces (no damping or noise for any species present) and
// still walls: its velocities change only at collisions, and EngineOptions::force_free_loop
// chooses how it runs.
bool is_force_free(const Scene& scene);

// Whether this build has the AVX-512 partner scan and the CPU runs it.
bool vector_scan_available();

// Everything needed to continue a run bit-identically, taken at an update-window boundary.
struct Checkpoint {
  ParticleState state;
  std::int64_t window = 0;       // index k of the current window start, T_k = k * h
  std::int64_t window_span = 1;  // the current window's length in h (adaptive windows; else 1)
  std::int64_t next_frame = 0;   // index of the next frame to record
  Observables observables;
  std::vector<unsigned char> rng_state;
};

// The checkpoint of a fresh start from `initial` (positions, velocities, species): window 0,
// the clocks at 0, no collision yet, and no random-stream state (the scene's seed gives it).
Checkpoint fresh_start(ParticleState initial);

class EngineImpl;

class Engine {
 public:
  // Starts at t = 0 from `initial`: Engine(scene, fresh_start(initial), options).
  Engine(const Scene& scene, ParticleState initial, EngineOptions options = {});
  // Continues from a checkpoint, bit-identically to the run that took it.
  Engine(const Scene& scene, const Checkpoint& checkpoint, EngineOptions options = {});
  ~Engine();
  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;

  // Advances window by window until the current window starts at or after t_end, handing
  // every frame (each t_takedata, from t = 0) with time <= t_end to `observer`.
  void run_until(double t_end, Observer& observer);
  double time() const;           // start of the current window, s
  double update_window() const;  // t_minupdate / 2, s
  double window_length() const;  // the current window's length, s (update_window() unless adaptive)
  const ParticleState& state() const;
  const Observables& observables() const;
  Checkpoint checkpoint() const;
  // Largest overlap (m, > 0 means overlap) between any two disks or a disk and a wall, at time().
  double max_overlap() const;

 private:
  // The loop for the scene and the options' backend (window_loop.hpp).
  static std::unique_ptr<EngineImpl> make_loop(const Scene& scene, const Checkpoint& from,
                                               const EngineOptions& options);
  std::unique_ptr<EngineImpl> impl_;
};

}  // namespace granseg
