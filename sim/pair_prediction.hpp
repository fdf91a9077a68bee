// What the event loop predicts for a particle: its contact with a partner and with the walls,
// and the cheap tests that rule either out first. Pure functions of the particles' records.
#pragma once
#include <array>
#include <cmath>

#include "sim/always_inline.hpp"
#include "sim/collision.hpp"
#include "sim/particle_record.hpp"
#include "sim/scene.hpp"

namespace granseg {

using Radii = std::array<double, kSpeciesCount>;  // radius per species, m

// Separation and relative velocity of a and b at the later of their two clocks, and the centre
// distance at contact.
struct Relative {
  Vec2 dr, dv;
  double t_ref, contact;
};
GRANSEG_ALWAYS_INLINE Relative relative(const ParticleRecord& a, const ParticleRecord& b, const Radii& radius) {
  const double t_ref = larger(a.t_pos, b.t_pos);
  const double di = t_ref - a.t_pos, dj = t_ref - b.t_pos;
  return {Vec2(a.x + a.vx * di - (b.x + b.vx * dj), a.y + a.vy * di - (b.y + b.vy * dj)),
          Vec2(a.vx - b.vx, a.vy - b.vy), t_ref, radius[a.species] + radius[b.species]};
}

// time_to_contact_within's two cheap rejections, with the same arithmetic, so that a pair
// rejected here predict_contact would reject too.
GRANSEG_ALWAYS_INLINE bool may_touch_within(const Vec2& dr, const Vec2& dv, double contact, double horizon) {
  const double b = dr.dot(dv), c = dr.squaredNorm() - contact * contact;
  return (b < 0.0) & !(c > -2.0 * b * horizon);
}

// Contact time of a and b if before t_end, else kNever. The same to the bit whichever of the
// two is a (the separation and the relative velocity only change sign).
GRANSEG_ALWAYS_INLINE double predict_contact(const ParticleRecord& a, const ParticleRecord& b, const Radii& radius,
                                             double t_end) {
  const Relative r = relative(a, b, radius);
  return r.t_ref + time_to_contact_within(r.dr, r.dv, r.contact, t_end - r.t_ref);
}

// When q next reaches a wall of the box, and which (kNever if it rests).
inline double wall_contact_time(const ParticleRecord& q, double radius, const Box& box, int* wall) {
  int upper_x = 0, upper_y = 0;
  const double tx = time_to_wall(q.x, q.vx, radius, box.length_x, &upper_x);
  const double ty = time_to_wall(q.y, q.vy, radius, box.length_y, &upper_y);
  const bool along_x = tx <= ty;
  *wall = along_x ? (upper_x ? kRightWall : kLeftWall) : (upper_y ? kTopWall : kBottomWall);
  return q.t_pos + (along_x ? tx : ty);
}

// False only if q cannot reach a wall within the horizon. The 1e-9 keeps it a necessary
// condition whatever the rounding of wall_contact_time's divisions.
inline bool may_reach_wall_within(const ParticleRecord& q, double radius, const Box& box, double horizon) {
  const double reach_x = std::abs(q.vx) * horizon * (1 + 1e-9), reach_y = std::abs(q.vy) * horizon * (1 + 1e-9);
  // One test of the nearer wall per axis instead of four short-circuit branches.
  const double gap_x = std::min(q.x, box.length_x - q.x) - radius;
  const double gap_y = std::min(q.y, box.length_y - q.y) - radius;
  return (gap_x <= reach_x) | (gap_y <= reach_y);
}

}  // namespace granseg
