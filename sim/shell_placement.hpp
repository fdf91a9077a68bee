// Where a particle's neighbour shell goes (neighbours.hpp's ShellLists hold the shells): ahead of
// it along its flight, so that a particle flying on enters at the back and its shell lasts up to
// twice as long. Pure functions of the particles' records.
#pragma once
#include <algorithm>
#include <cmath>

#include "sim/particle_record.hpp"

namespace granseg {

// How far ahead of a particle its new shell is centred, in shells (docs/performance.md).
inline constexpr double kShellLead = 0.5;

// The centre of q's new shell of radius `shell` for its flight to t_end. The centre must keep
// both the present position and the one at t_end inside: lead in [flight - shell, shell] (with
// 1 % to spare). False if the flight to t_end is longer than the shell's diameter.
inline bool shell_centre(const ParticleRecord& q, double t_end, double shell, double* cx, double* cy) {
  const double speed = std::sqrt(q.vx * q.vx + q.vy * q.vy);  // hypot is a libm call
  const double flight = speed * (t_end - q.t_pos);
  if (flight - 0.99 * shell > 0.99 * shell) return false;
  const double lead = std::clamp(kShellLead * shell, flight - 0.99 * shell, 0.99 * shell);
  const double along = speed > 0 ? lead / speed : 0.0;
  *cx = q.x + q.vx * along;
  *cy = q.y + q.vy * along;
  return true;
}

// The shell radius for building every shell anew: shell_base, widened if the longest flight to
// t_end needs it. 0.75: every flight then stays below the 1.98 shells that shell_centre places.
inline double shell_for_flights(const Particles& p, double t_end, double shell_base) {
  double flight2 = 0;
  for (const ParticleRecord& q : p)
    flight2 = std::max(flight2, (q.vx * q.vx + q.vy * q.vy) * (t_end - q.t_pos) * (t_end - q.t_pos));
  return std::max(shell_base, 0.75 * std::sqrt(flight2));
}

}  // namespace granseg
