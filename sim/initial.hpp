// Initial conditions, chosen by the scene's initial.generator:
//  - "paper_replicas" (default): the paper's protocol (Sec. II B, docs/model.md): a reduced
//    system of N/25 particles placed at random on a square lattice in a box of twice the
//    aspect ratio, compressed by a piston into Lx/5 x Ly/5, equilibrated there with identical
//    elastic species (radii apart), then tiled 5 x 5 with random inversions in x and y.
//  - "random_relaxed": uniform random positions with overlaps pushed apart; for scenes the
//    protocol does not suit (tiny boxes, a single species, tests).
// Velocities are then drawn from each species' free-particle steady state.
#pragma once
#include "sim/scene.hpp"
#include "sim/state.hpp"

namespace granseg {

// Deterministic in scene.seed; uses its own random stream, independent of the engine's.
// Throws SceneError when the requested compacity cannot be packed, stating the highest
// compacity the generator reached.
ParticleState make_initial_state(const Scene& scene);

// Update windows the initial condition runs before t = 0 (the paper_replicas equilibration;
// none for random_relaxed): what bounds the cost of making it.
double initial_condition_windows(const Scene& scene);

// The stages of the paper's protocol, exposed for the tests.
namespace replicas {
// Reduced system: N_s/n^2 rounded up per species, lattice placement, piston compression along
// x from 2 Lx/n to Lx/n; returns positions in [0, Lx/n] x [0, Ly/n].
ParticleState compress_reduced(const Scene& scene, std::uint64_t seed);
// Elastic, undriven run of the reduced system with both species given the p's mass, damping and
// noise, for initial.equilibration_time.
void equilibrate_reduced(const Scene& scene, ParticleState& reduced, std::uint64_t seed);
// n x n copies, each inverted at random in x and y, less randomly chosen particles so that the
// counts are exactly N_c and N_p.
ParticleState tile(const Scene& scene, const ParticleState& reduced, std::uint64_t seed);
}  // namespace replicas

}  // namespace granseg
