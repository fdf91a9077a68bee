// What the engine measures itself, and the interface through which it hands frames out.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "sim/state.hpp"

namespace granseg {

enum CollisionKind : int { kCC = 0, kCP = 1, kPP = 2, kCW = 3, kPW = 4 };
inline constexpr int kCollisionKinds = 5;
inline const char* collision_kind_name(int k) {
  static const char* names[] = {"cc", "cp", "pp", "cw", "pw"};
  return names[k];
}

struct Observables {
  // Cumulative over the run.
  std::array<std::uint64_t, kCollisionKinds> collisions{};  // collisions that happened, per kind
  std::uint64_t events = 0;    // popped valid events (collisions, wall hits and skipped contacts)
  std::uint64_t windows = 0;   // update sweeps
  std::uint64_t rebuilds = 0;  // neighbour-list rebuilds
  // Accumulated since the previous frame (a frame's observer sees them; pressure.hpp turns them
  // into pressures), then reset.
  double virial = 0;                     // sum over pair collisions of r_ij . J_i, kg m^2/s
  std::array<double, 4> wall_impulse{};  // normal momentum given to each wall, kg m/s
  double since = 0;                      // time the accumulators started, s
};

// One recorded instant. Positions are the particles' positions at `time` (drifted, not stored).
struct Frame {
  double time = 0;
  std::int64_t index = 0;
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  const std::vector<double>* vx = nullptr;
  const std::vector<double>* vy = nullptr;
  const std::vector<std::uint8_t>* species = nullptr;
  // Derived at the frame (SI): kinetic energy per species and axis, J.
  std::array<std::array<double, 2>, 2> kinetic_energy{};
  std::array<int, 2> count{};
  double interval = 0;                  // s since the previous frame (0 for the first)
  const Observables* totals = nullptr;  // the run's totals, and the sums over the interval
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_frame(const Frame& frame) = 0;
};

class NullObserver final : public Observer {
 public:
  void on_frame(const Frame&) override {}
};

}  // namespace granseg
