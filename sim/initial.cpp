#include "sim/initial.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "sim/engine.hpp"
#include "sim/langevin.hpp"
#include "sim/neighbours.hpp"
#include "sim/rng.hpp"

namespace granseg {
namespace {

// Streams of the generator, independent of the engine's (seeded with scene.seed itself).
constexpr std::uint64_t kPlacementStream = 0x5EEDC0FFEEull;
constexpr std::uint64_t kEquilibrationStream = 0xE9A11B1A7Eull;
constexpr std::uint64_t kTilingStream = 0x711E5ull;
constexpr std::uint64_t kVelocityStream = 0xFE10C17Eull;

// Pairs are pushed apart to a gap of 2 * margin but only need 1 * margin to pass, so the last
// pushes never drown in round-off.
constexpr double kMargin = 1e-6;

// Pushes overlapping disks apart (and inside [0, lx] x [0, ly]) until every gap exceeds
// margin * (R_i + R_j). Returns the largest remaining relative overlap (<= 0 on success).
double relax_overlaps(ParticleState& s, const std::array<double, 2>& radii, double lx, double ly, int max_sweeps) {
  const std::vector<double> radius(radii.begin(), radii.end());
  const std::size_t n = s.size();
  std::vector<double> dx(n), dy(n);
  VerletList pairs;
  double worst = INFINITY;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    for (std::size_t i = 0; i < n; ++i) {
      const double r = radius[s.species[i]] * (1 + 2 * kMargin);
      s.x[i] = std::clamp(s.x[i], r, lx - r);
      s.y[i] = std::clamp(s.y[i], r, ly - r);
    }
    pairs.build(s.x, s.y, s.species, {lx, ly, &radius}, 0.05 * std::min(radius[0], radius[1]));
    std::fill(dx.begin(), dx.end(), 0.0);
    std::fill(dy.begin(), dy.end(), 0.0);
    worst = -INFINITY;
    pairs.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const double contact = (radius[s.species[i]] + radius[s.species[j]]) * (1 + kMargin);
      const double ex = s.x[i] - s.x[j], ey = s.y[i] - s.y[j];
      const double d = std::sqrt(ex * ex + ey * ey);
      worst = std::max(worst, (contact - d) / contact);
      const double overlap = contact * (1 + kMargin) - d;
      if (overlap <= 0) return;
      // Slightly more than half the overlap each, so touching pairs end up apart.
      const double push = 0.55 * overlap / std::max(d, 1e-12 * contact);
      dx[i] += ex * push;
      dy[i] += ey * push;
      dx[j] -= ex * push;
      dy[j] -= ey * push;
    });
    if (worst <= 0) return worst;
    for (std::size_t i = 0; i < n; ++i) {
      s.x[i] += dx[i];
      s.y[i] += dy[i];
    }
  }
  return worst;
}

std::array<double, 2> radii_of(const Scene& scene) { return {scene.species[kC].radius, scene.species[kP].radius}; }

void assign_species(ParticleState& s, int n_c) {
  for (std::size_t i = 0; i < s.size(); ++i)
    s.species[i] = static_cast<std::uint8_t>(static_cast<int>(i) < n_c ? kC : kP);
}

// Start in each free particle's steady state: periodic tray response plus thermal spread
// (or initial.velocity_rms for a species without noise).
void assign_velocities(ParticleState& s, const Scene& scene) {
  RandomStream rng(scene.random_stream, scene.seed ^ kVelocityStream);
  const double omega = scene.tray.angular_frequency();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const SpeciesParams& q = scene.species[s.species[i]];
    const double drive = (scene.tray.driving && q.feels_tray) ? omega * scene.tray.amplitude : 0.0;
    const AxisLangevin ax{q.relaxation_time(), q.noise_x / q.mass, drive, omega};
    const AxisLangevin ay{q.relaxation_time(), q.noise_y / q.mass, 0.0, omega};
    auto spread = [&](const AxisLangevin& a) {
      const double var = stationary_variance(a);
      return std::isfinite(var) && var > 0 ? std::sqrt(var) : scene.initial.velocity_rms;
    };
    s.vx[i] = periodic_response(ax, 0.0) + spread(ax) * rng.gaussian();
    s.vy[i] = spread(ay) * rng.gaussian();
  }
}

ParticleState random_relaxed(const Scene& scene) {
  RandomStream rng(scene.random_stream, scene.seed ^ kPlacementStream);
  ParticleState s;
  s.resize(scene.particle_count());
  assign_species(s, scene.species[kC].count);
  const double lx = scene.box.length_x, ly = scene.box.length_y;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double r = scene.species[s.species[i]].radius;
    s.x[i] = r + (lx - 2 * r) * rng.uniform();
    s.y[i] = r + (ly - 2 * r) * rng.uniform();
  }
  const double worst = relax_overlaps(s, radii_of(scene), lx, ly, 20000);
  if (worst > 0) {
    std::ostringstream m;
    m << scene.source
      << ": the random_relaxed generator could not remove all overlaps at compacity C = " << scene.compacity()
      << " (largest overlap left " << worst
      << " of a contact distance after 20000 sweeps); lower the compacity (key 'composition.compacity' or "
         "'species.p.count')";
    throw SceneError(m.str());
  }
  return s;
}

// Uniform random integer in [0, n).
std::size_t pick(RandomStream& rng, std::size_t n) {
  return std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
}

template <class T>
void shuffle(std::vector<T>& v, RandomStream& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[pick(rng, i)]);
}

}  // namespace

namespace replicas {

ParticleState compress_reduced(const Scene& scene, std::uint64_t seed) {
  const int n_side = scene.initial.replicas_per_side;
  const int tiles = n_side * n_side;
  const int n_c = (scene.species[kC].count + tiles - 1) / tiles;
  const int n_p = (scene.species[kP].count + tiles - 1) / tiles;
  const double width = scene.box.length_x / n_side, height = scene.box.length_y / n_side;
  ParticleState s;
  s.resize(static_cast<std::size_t>(n_c + n_p));
  assign_species(s, n_c);
  // Twice the aspect ratio: the box starts twice as long along x (the driving direction).
  double length = 2 * width;
  const std::size_t n = s.size();
  const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(n * height / length))));
  const int columns = static_cast<int>((n + rows - 1) / rows);
  std::vector<std::size_t> site(static_cast<std::size_t>(rows) * columns);
  std::iota(site.begin(), site.end(), 0);
  RandomStream rng(scene.random_stream, seed ^ kPlacementStream);
  shuffle(site, rng);
  const auto radii = radii_of(scene);
  // A perfect lattice compressed along x jams row by row (the pushes are exactly horizontal and
  // the rows never buckle), so each disk is displaced at random within its site.
  const double spacing = std::min(length / columns, height / rows);
  const double jitter = std::max(0.5 * (spacing - 2 * std::max(radii[kC], radii[kP])), 0.05 * spacing);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = (static_cast<double>(site[i] % columns) + 0.5) * length / columns + jitter * (rng.uniform() - 0.5);
    s.y[i] = (static_cast<double>(site[i] / columns) + 0.5) * height / rows + jitter * (rng.uniform() - 0.5);
  }
  const double covered = n_c * M_PI * radii[kC] * radii[kC] + n_p * M_PI * radii[kP] * radii[kP];
  // The end wall advances by `stride`; after each advance the overdamped disks are relaxed
  // until no overlap is left. A step that jams is retried with half the stride, so the
  // compression only gives up where the packing itself is jammed.
  const double travel = length - width;
  double stride = travel / 200;
  double reached = covered / (length * height);
  if (relax_overlaps(s, radii, length, height, 20000) > 0) {
    std::ostringstream m;
    m << scene.source << ": key 'composition.compacity' (or 'species.p.count'): compacity C = " << scene.compacity()
      << " cannot be packed by the paper_replicas generator: even its starting box (twice the area) holds "
         "overlaps at C = "
      << reached;
    throw SceneError(m.str());
  }
  while (length > width) {
    const double next = std::max(width, length - stride);
    ParticleState trial = s;
    // The force is carried through the packing (affine compression along x), so the density
    // stays uniform and the relaxation never has to push a compression front across the box.
    for (double& x : trial.x) x *= next / length;
    if (relax_overlaps(trial, radii, next, height, 10000) > 0) {
      stride *= 0.5;
      if (stride > 1e-4 * travel) continue;
      std::ostringstream m;
      // The reduced system holds each species' count over the tiles rounded up, so its own
      // compacity (the target) lies a little above the scene's.
      m << scene.source << ": key 'composition.compacity' (or 'species.p.count'): compacity C = " << scene.compacity()
        << " cannot be packed by the paper_replicas generator: its reduced system (counts per tile "
        << "rounded up) needs C = " << covered / (width * height) << " and its compression jammed at C = " << reached
        << "; lower the compacity, or use generator 'random_relaxed', which may reach a little more";
      throw SceneError(m.str());
    }
    s = std::move(trial);
    length = next;
    reached = covered / (length * height);
  }
  return s;
}

// The reduced system's update interval: the p's, whose mass, damping and noise both species take.
static double equilibration_update_interval(const Scene& scene) {
  const double tau = scene.species[kP].relaxation_time();
  return std::isfinite(tau) ? 0.01 * tau : scene.timing.t_minupdate;
}

void equilibrate_reduced(const Scene& scene, ParticleState& reduced, std::uint64_t seed) {
  if (!(scene.initial.equilibration_time > 0)) return;
  const int n_side = scene.initial.replicas_per_side;
  Scene box = scene;
  box.source = scene.source + " (reduced system of the paper_replicas generator)";
  box.box = {scene.box.length_x / n_side, scene.box.length_y / n_side};
  box.initial.generator = InitialGenerator::kRandomRelaxed;  // the reduced system is not tiled again
  // Identical species apart from their radii: both take the p's mass, damping and noise.
  const SpeciesParams p = scene.species[kP];
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    const double radius = scene.species[sp].radius;
    box.species[sp] = p;
    box.species[sp].radius = radius;
  }
  box.species[kC].count = static_cast<int>(std::count(reduced.species.begin(), reduced.species.end(), kC));
  box.species[kP].count = static_cast<int>(reduced.size()) - box.species[kC].count;
  box.restitution = {1, 1, 1, 1, 1};
  box.tray.driving = false;
  box.tray.end_walls_move = false;
  box.timing.duration = scene.initial.equilibration_time;
  box.timing.t_takedata = scene.initial.equilibration_time;
  box.timing.t_minupdate = equilibration_update_interval(scene);
  box.seed = seed ^ kEquilibrationStream;
  ParticleState start = reduced;
  assign_velocities(start, box);
  Engine engine(box, std::move(start));
  NullObserver none;
  engine.run_until(box.timing.duration, none);
  const ParticleState& end = engine.state();
  const double t = engine.time();
  for (std::size_t i = 0; i < reduced.size(); ++i) {
    reduced.x[i] = end.x[i] + end.vx[i] * (t - end.t_pos[i]);
    reduced.y[i] = end.y[i] + end.vy[i] * (t - end.t_pos[i]);
  }
}

ParticleState tile(const Scene& scene, const ParticleState& reduced, std::uint64_t seed) {
  const int n_side = scene.initial.replicas_per_side;
  const int tiles = n_side * n_side;
  const double width = scene.box.length_x / n_side, height = scene.box.length_y / n_side;
  RandomStream rng(scene.random_stream, seed ^ kTilingStream);
  // Which particle of the reduced system each tile leaves out: the surplus of rounding N_s/25
  // up is removed one particle per tile, from tiles and particles drawn at random.
  std::vector<std::vector<bool>> dropped(tiles, std::vector<bool>(reduced.size(), false));
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < reduced.size(); ++i)
      if (reduced.species[i] == sp) members.push_back(i);
    const int surplus = static_cast<int>(members.size()) * tiles - scene.species[sp].count;
    std::vector<int> order(tiles);
    std::iota(order.begin(), order.end(), 0);
    shuffle(order, rng);
    for (int k = 0; k < surplus; ++k) dropped[order[k]][members[pick(rng, members.size())]] = true;
  }
  ParticleState s;
  s.resize(static_cast<std::size_t>(scene.particle_count()));
  std::size_t next[2] = {0, static_cast<std::size_t>(scene.species[kC].count)};  // c's first, then p's
  for (int t = 0; t < tiles; ++t) {
    const bool flip_x = rng.uniform() < 0.5, flip_y = rng.uniform() < 0.5;
    const double x0 = (t % n_side) * width, y0 = (t / n_side) * height;
    for (std::size_t i = 0; i < reduced.size(); ++i) {
      if (dropped[t][i]) continue;
      const std::size_t k = next[reduced.species[i]]++;
      s.species[k] = reduced.species[i];
      s.x[k] = x0 + (flip_x ? width - reduced.x[i] : reduced.x[i]);
      s.y[k] = y0 + (flip_y ? height - reduced.y[i] : reduced.y[i]);
    }
  }
  return s;
}

}  // namespace replicas

double initial_condition_windows(const Scene& scene) {
  if (scene.initial.generator != InitialGenerator::kPaperReplicas) return 0;
  return scene.initial.equilibration_time / (0.5 * replicas::equilibration_update_interval(scene));
}

ParticleState make_initial_state(const Scene& scene) {
  validate_scene(scene);
  ParticleState s;
  switch (scene.initial.generator) {
    case InitialGenerator::kRandomRelaxed: s = random_relaxed(scene); break;
    case InitialGenerator::kPaperReplicas: {
      ParticleState reduced = replicas::compress_reduced(scene, scene.seed);
      replicas::equilibrate_reduced(scene, reduced, scene.seed);
      s = replicas::tile(scene, reduced, scene.seed);
      // Pairs that touched in the equilibration run, or across tile edges, are eased apart by
      // the generator's margin so that no round-off overlap survives the mirroring.
      if (relax_overlaps(s, radii_of(scene), scene.box.length_x, scene.box.length_y, 1000) > 0)
        throw SceneError(scene.source + ": the paper_replicas generator left overlaps after tiling");
      break;
    }
  }
  assign_velocities(s, scene);
  return s;
}

}  // namespace granseg
