// The event loop's own copy of a particle, one cache line each: an event reads and writes nearly
// every field of its particles at once, where a structure of arrays fetched a line per field
// for each of them. ParticleState (state.hpp) stays the layout of the interface.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/always_inline.hpp"

namespace granseg {

struct alignas(64) ParticleRecord {
  double x, y;                  // position at t_pos, m
  double vx, vy;                // velocity, m/s
  double t_pos, t_vel, t_coll;  // s, as in ParticleState
  std::uint32_t counter;        // bumped at every velocity change inside a window
  std::uint8_t species;         // kC or kP
};
static_assert(sizeof(ParticleRecord) == 64, "one cache line per particle");

using Particles = std::vector<ParticleRecord>;

// Straight flight from q's position clock to t (step 2 of Sec. II B for one particle).
GRANSEG_ALWAYS_INLINE void drift(ParticleRecord& q, double t) {
  q.x += q.vx * (t - q.t_pos);
  q.y += q.vy * (t - q.t_pos);
  q.t_pos = t;
}

}  // namespace granseg
