// Scenes built in code for the tests: each states the physics it isolates.
#pragma once
#include <cmath>
#include <string>

#include "sim/scene.hpp"

#ifndef GRANSEG_SOURCE_DIR
#error "GRANSEG_SOURCE_DIR (the source tree, for paper_params/table1.toml) must be defined"
#endif

namespace granseg::testing {

// Table I (the paper's standard parameters), as paper_params/table1.toml states it, on a tray of
// lx x ly with n_c and n_p particles, for `duration` seconds.
inline Scene standard_scene(double lx, double ly, int n_c, int n_p, double duration) {
  Scene s = load_scene(std::string(GRANSEG_SOURCE_DIR) + "/paper_params/table1.toml");
  s.source = "test:standard";
  s.box = {lx, ly};
  s.species[kC].count = n_c;
  s.species[kP].count = n_p;
  s.timing.duration = duration;
  // The engine tests want a cheap, protocol-free start; test_initial covers the paper's.
  s.initial.generator = InitialGenerator::kRandomRelaxed;
  return s;
}

// The standard scene on a tray of lx x ly at compacity C, started as the figure runs are (the
// paper's replicas): the benchmarks' scenes.
inline Scene standard_scene_at(double lx, double ly, int n_c, double compacity) {
  Scene s = standard_scene(lx, ly, n_c, 0, 1.0);
  s.initial.generator = InitialGenerator::kPaperReplicas;
  s.species[kP].count = static_cast<int>(std::lround(s.p_count_for_compacity(compacity)));
  return s;
}

// The full tray at C = 0.60 (N_c = 1600, 9200 particles) scaled in both directions to hold
// about n particles: the benchmarks' scenes of growing size.
inline Scene standard_scene_holding(int n) {
  const double scale = std::sqrt(n / 9200.0);
  return standard_scene_at(0.18 * scale, 0.09 * scale, static_cast<int>(std::lround(1600 * scale * scale)), 0.6043);
}

// Elastic hard disks of diameter 1 and mass 1 (all in SI units: m, kg) at area fraction phi
// in a square box: no damping, noise or driving, elastic walls. `horizon` is the prediction
// window (the update interval, which has nothing to update here).
inline Scene elastic_gas(int n, double phi, double duration, double horizon = 0.05) {
  Scene s;
  s.source = "test:elastic";
  const double radius = 0.5;
  const double side = std::sqrt(n * M_PI * radius * radius / phi);
  s.box = {side, side};
  s.species[kC] = {1.0, radius, 0.0, 0.0, 0.0, false, 0};
  s.species[kP] = {1.0, radius, 0.0, 0.0, 0.0, false, n};
  s.restitution = {1, 1, 1, 1, 1};
  s.tray.driving = false;
  s.tray.end_walls_move = false;
  s.timing.duration = duration;
  s.timing.t_minupdate = 2 * horizon;
  s.timing.t_takedata = 1.0;
  s.timing.tc_model = false;
  s.initial.velocity_rms = 1.0;
  s.initial.generator = InitialGenerator::kRandomRelaxed;
  return s;
}

}  // namespace granseg::testing
