// Engine time per particle and update window on the standard scene (C = 0.60, the paper's
// replicas) with N particles, timed after a 0.02 s warm-up: the figure by which two builds with
// the same bits were compared in docs/performance.md, run for each at the same time on the two
// cores (the set-up is not timed). Under callgrind with --instr-atstart=no only the timed part is
// counted (bench/scaling_instructions.sh).
//   bench_window_cost N WINDOWS     e.g. bench_window_cost 2300 3000 (the quarter tray)
#include <chrono>
#include <cstdio>
#include <cstdlib>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>  // its macros do nothing outside valgrind
#else
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

#include "sim/engine.hpp"
#include "sim/initial.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s N WINDOWS\n", argv[0]);
    return 2;
  }
  const int n = std::atoi(argv[1]);
  const double windows = std::atof(argv[2]);
  if (n < 100 || !(windows >= 1)) {
    std::fprintf(stderr, "%s: N must be at least 100 and WINDOWS at least 1\n", argv[0]);
    return 2;
  }
  const Scene scene = testing::standard_scene_holding(n);
  Engine engine(scene, make_initial_state(scene));
  NullObserver none;
  engine.run_until(0.02, none);
  const double t_end = engine.time() + windows * engine.update_window();
  const auto start = std::chrono::steady_clock::now();
  CALLGRIND_START_INSTRUMENTATION;
  engine.run_until(t_end, none);
  CALLGRIND_STOP_INSTRUMENTATION;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("N=%d windows=%g %.4g ns per particle and window\n", scene.particle_count(), windows,
              1e9 * wall / (scene.particle_count() * windows));
}
