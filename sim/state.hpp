// Particle state as the interface hands it around (initial conditions, frames, checkpoints,
// output): a structure of arrays, one array per field, as H5MD stores them. The event loop
// works on its own copy, one record per particle (particle_record.hpp), and writes it back here
// when asked.
#pragma once
#include <cstdint>
#include <vector>

namespace granseg {

struct ParticleState {
  std::vector<double> x, y;            // position at time t_pos, m
  std::vector<double> vx, vy;          // velocity, m/s
  std::vector<double> t_pos;           // time the stored position refers to, s
  std::vector<double> t_vel;           // time of the last Langevin update, s
  std::vector<double> t_coll;          // time of the last collision (TC model), s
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
