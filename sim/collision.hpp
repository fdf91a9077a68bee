// Hard-disk contact prediction and collision rules: pure functions of the two bodies' states.
#pragma once
#include <Eigen/Core>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <cmath>
#include <limits>

#include "sim/always_inline.hpp"

namespace granseg {

using Vec2 = Eigen::Vector2d;

// The larger of two numbers as one max instruction: std::max returns a reference, and GCC then
// picks the address with a branch, which for two particles' clocks goes either way at random.
GRANSEG_ALWAYS_INLINE double larger(double a, double b) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(a), _mm_set_sd(b)));
#else
  return a > b ? a : b;
#endif
}
inline constexpr double kNever = std::numeric_limits<double>::infinity();

// Time from now until two disks at separation dr = r_i - r_j with relative velocity
// dv = v_i - v_j first touch at centre distance `contact`, moving in straight lines; kNever if
// they do not approach. Disks that already overlap by round-off and approach touch now (0).
GRANSEG_ALWAYS_INLINE double time_to_contact(const Vec2& dr, const Vec2& dv, double contact) {
  const double b = dr.dot(dv);
  if (b >= 0.0) return kNever;
  const double c = dr.squaredNorm() - contact * contact;
  if (c <= 0.0) return 0.0;
  const double a = dv.squaredNorm();
  const double disc = b * b - a * c;
  if (disc < 0.0) return kNever;
  // c / (-b + sqrt(disc)) is the smaller root without cancellation.
  return c / (-b + std::sqrt(disc));
}

// As time_to_contact, but kNever for contacts later than `horizon`; most pairs are rejected by
// a necessary condition (|dr + dv t|^2 >= c + 2 b t must reach 0 by the horizon) before any
// square root or division.
GRANSEG_ALWAYS_INLINE double time_to_contact_within(const Vec2& dr, const Vec2& dv, double contact, double horizon) {
  const double b = dr.dot(dv);
  if (b >= 0.0) return kNever;
  const double c = dr.squaredNorm() - contact * contact;
  if (c > -2.0 * b * horizon) return kNever;
  const double t = time_to_contact(dr, dv, contact);
  return t <= horizon ? t : kNever;
}

struct PairImpulse {
  Vec2 dv_i, dv_j;        // velocity changes
  double normal_impulse;  // |J| along the line of centres, kg m/s (>= 0)
};

// Smooth inelastic disks: in the centre-of-mass frame the normal relative velocity
// v_n -> -r v_n, the tangential one is kept. dr = r_i - r_j at contact, dv = v_i - v_j.
inline PairImpulse collide_pair(const Vec2& dr, const Vec2& dv, double m_i, double m_j, double restitution) {
  const Vec2 n = dr.normalized();
  const double vn = dv.dot(n);  // < 0 when approaching
  const double reduced_mass = m_i * m_j / (m_i + m_j);
  const double j = -(1.0 + restitution) * reduced_mass * vn;
  return {n * (j / m_i), -n * (j / m_j), j};
}

// The walls of the box: x = 0 (left end), x = Lx (right end), y = 0, y = Ly (sides).
enum Wall : int { kLeftWall = 0, kRightWall = 1, kBottomWall = 2, kTopWall = 3 };
inline constexpr int kWallCount = 4;

// Time until a disk at coordinate q (along the wall normal) with velocity u touches a wall
// at 0 (lower) or at `length` (upper), whichever it approaches.
inline double time_to_wall(double q, double u, double radius, double length, int* which_upper) {
  if (u < 0.0) {
    *which_upper = 0;
    return q <= radius ? 0.0 : (q - radius) / -u;
  }
  if (u > 0.0) {
    *which_upper = 1;
    const double gap = length - radius - q;
    return gap <= 0.0 ? 0.0 : gap / u;
  }
  return kNever;
}

// Velocity an end wall has in a collision at time t: the left one pushes only inwards
// (max(omega A1 sin(omega t), 0)), the right one too (min(..., 0)); side walls are at rest.
inline bool end_wall_moves(int wall, double end_amplitude) { return wall <= kRightWall && end_amplitude != 0.0; }
// sin_wt = sin(omega t), which the engine may have at hand.
inline double wall_velocity_at_phase(int wall, double omega, double end_amplitude, double sin_wt) {
  if (!end_wall_moves(wall, end_amplitude)) return 0.0;
  const double u = omega * end_amplitude * sin_wt;
  return wall == kLeftWall ? std::max(u, 0.0) : std::min(u, 0.0);
}
inline double wall_velocity(int wall, double omega, double end_amplitude, double t) {
  return end_wall_moves(wall, end_amplitude) ? wall_velocity_at_phase(wall, omega, end_amplitude, std::sin(omega * t))
                                             : 0.0;
}

// Normal velocity after bouncing off a wall moving with velocity w along the normal:
// (u' - w) = -r (u - w).
inline double bounce_off_wall(double u, double w, double restitution) { return w - restitution * (u - w); }

}  // namespace granseg
