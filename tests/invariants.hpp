// The engine's invariants, checked at the end of the engine tests: what must hold of any state
// the event loop leaves, whatever the scene.
#pragma once
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "sim/engine.hpp"
#include "sim/scene.hpp"

namespace granseg::testing {

// Kinetic energy of the state, J.
inline double kinetic_energy(const Engine& e, const Scene& s) {
  double k = 0;
  const ParticleState& st = e.state();
  for (std::size_t i = 0; i < st.size(); ++i)
    k += 0.5 * s.species[st.species[i]].mass * (st.vx[i] * st.vx[i] + st.vy[i] * st.vy[i]);
  return k;
}

// No overlap beyond round-off (1e-12 m, a millionth of a radius) between disks or with a wall;
// every particle inside the box, with a finite state; every stored time (position, velocity
// update, last collision) at or before the engine's time; the scene's count of each species.
// Each breach is reported once, with the first particle that shows it.
inline void expect_engine_invariants(const Engine& e, const Scene& s) {
  EXPECT_LE(e.max_overlap(), 1e-12) << "overlap at t = " << e.time();
  const ParticleState& st = e.state();
  std::array<int, kSpeciesCount> count{};
  bool outside = false, not_finite = false, future = false;
  for (std::size_t i = 0; i < st.size(); ++i) {
    ++count[st.species[i]];
    const double r = s.species[st.species[i]].radius;
    if (!not_finite &&
        !(std::isfinite(st.x[i]) && std::isfinite(st.y[i]) && std::isfinite(st.vx[i]) && std::isfinite(st.vy[i]))) {
      ADD_FAILURE() << "particle " << i << " has a state that is not finite";
      not_finite = true;
    }
    if (!outside && (st.x[i] < r - 1e-12 || st.x[i] > s.box.length_x - r + 1e-12 || st.y[i] < r - 1e-12 ||
                     st.y[i] > s.box.length_y - r + 1e-12)) {
      ADD_FAILURE() << "particle " << i << " at (" << st.x[i] << ", " << st.y[i] << ") is outside the box";
      outside = true;
    }
    const double t = e.time() * (1 + 1e-15) + 1e-300;
    if (!future && (st.t_pos[i] > t || st.t_vel[i] > t || st.t_coll[i] > t)) {
      ADD_FAILURE() << "particle " << i << " has a stored time after the engine's t = " << e.time();
      future = true;
    }
  }
  for (int sp = 0; sp < kSpeciesCount; ++sp) EXPECT_EQ(count[sp], s.species[sp].count) << "species " << sp;
}

}  // namespace granseg::testing
