// Initial conditions. This file holds the simple generator ("random_relaxed"): uniform random
// positions, then overlaps pushed apart until none is left (a soft-disk relaxation), and
// velocities drawn from each species' free-particle steady state.
#pragma once
#include "scene.hpp"
#include "state.hpp"

namespace granseg {

// Deterministic in scene.seed; uses its own random stream, independent of the engine's.
// Throws SceneError naming the compacity when the relaxation cannot remove all overlaps.
ParticleState make_initial_state(const Scene& scene);

}  // namespace granseg
