// The training run of the profile-guided build (CMake option GRANSEG_PGO; docs/performance.md).
// GCC lays out, inlines and unrolls the engine after what this run executes, and treats a path
// it never takes as cold, so the run takes every path a user's run or a benchmark can: update
// windows with the exact and the first-order update and with both random streams, walls and
// the TC model (the standard scene), adaptive windows (elastic disks), and the reference path. Each
// part is short: the whole run takes seconds. Its only output is the profile.
//   granseg_pgo_training <paper_params/quarter_c060.toml>
#include <cstdio>
#include <exception>

#include "sim/engine.hpp"
#include "sim/initial.hpp"
#include "sim/scene.hpp"
#include "tests/test_scenes.hpp"

namespace {

using namespace granseg;

void run(const Scene& scene, const ParticleState& start, double duration, EngineOptions options = {}) {
  Engine engine(scene, start, options);
  NullObserver none;
  engine.run_until(duration, none);
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENE.toml (the standard scene at quarter tray size)\n", argv[0]);
    return 2;
  }
  // The standard scene from the paper's replicas, as the figure runs start.
  const Scene quarter = load_scene(argv[1]);
  const ParticleState start = make_initial_state(quarter);
  run(quarter, start, 0.2);
  Scene first_order = quarter;
  first_order.timing.velocity_update = VelocityUpdate::kFirstOrder;
  run(first_order, start, 0.02);
  Scene gsl_stream = quarter;
  gsl_stream.random_stream = RandomStreamKind::kGslMt19937;
  run(gsl_stream, start, 0.02);
  // Elastic disks (the benchmark's gas, smaller): adaptive windows.
  const Scene gas = testing::elastic_gas(3000, 0.6, 1.0);
  const ParticleState gas_start = make_initial_state(gas);
  run(gas, gas_start, 1.0);
  // The reference path, which the tests and the benchmark compare the fast path against.
  const Scene small = testing::standard_scene(0.015, 0.0075, 11, 53, 0.005);
  EngineOptions reference;
  reference.reference_path = true;
  run(small, make_initial_state(small), 0.005, reference);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "granseg_pgo_training: %s\n", e.what());
  return 1;
}
