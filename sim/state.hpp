// Particle state as a structure of arrays: the update sweep streams through x, y, vx, vy and
// the two clocks, and the prediction loop through positions and velocities only, so each
// loop touches contiguous doubles and nothing else.
#pragma once
#include <cstdint>
#include <vector>

namespace granseg {

struct ParticleState {
  std::vector<double> x, y;      // position at time t_pos, m
  std::vector<double> vx, vy;    // velocity, m/s
  std::vector<double> t_pos;     // time the stored position refers to, s
  std::vector<double> t_vel;     // time of the last Langevin update, s
  std::vector<double> t_coll;    // time of the last collision (TC model), s
  std::vector<std::uint32_t> counter;  // bumped at every velocity change inside a window
  std::vector<std::uint8_t> species;   // kC or kP

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    for (auto* v : {&x, &y, &vx, &vy, &t_pos, &t_vel}) v->assign(n, 0.0);
    t_coll.assign(n, -1e300);
    counter.assign(n, 0);
    species.assign(n, 0);
  }
};

}  // namespace granseg
