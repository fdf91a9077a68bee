// The parameter set of one simulation ("scene"): Table I of the paper plus each figure's
// variant. Plain data with SI units; scene_io.cpp is the only code that reads TOML.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace granseg {

enum Species : std::uint8_t { kC = 0, kP = 1 };
inline constexpr int kSpeciesCount = 2;
inline const char* species_name(int s) { return s == kC ? "c" : "p"; }

struct SpeciesParams {
  double mass = 0;         // kg
  double radius = 0;       // m
  double damping = 0;      // gamma, kg/s
  double noise_x = 0;      // sigma_x, N s^(1/2): <eta_x(t) eta_x(t')> = 2 sigma_x^2 delta(t - t')
  double noise_y = 0;      // sigma_y, N s^(1/2)
  bool feels_tray = true;  // Figs. 10-12 drive only the p's
  int count = 0;           // number of particles of this species

  double relaxation_time() const { return damping > 0 ? mass / damping : INFINITY; }  // tau = m / gamma, s
};

enum class VelocityUpdate { kExact, kFirstOrder };

struct Restitution {
  // Symmetric pair coefficients and particle-wall coefficients (w = wall).
  double cc = 1, cp = 1, pp = 1, cw = 1, pw = 1;
  double pair(int a, int b) const { return a != b ? cp : (a == kC ? cc : pp); }
  double wall(int a) const { return a == kC ? cw : pw; }
};

struct Tray {
  bool driving = true;                  // base moves with velocity omega A sin(omega t) along x
  double frequency = 12.0;              // f, Hz
  double amplitude = 1.74e-3;           // A, m (displacement amplitude)
  bool end_walls_move = true;           // end walls carry velocity in collisions
  double end_wall_amplitude = 1.74e-4;  // A1, m (paper: A / 10)
  double angular_frequency() const { return 2.0 * M_PI * frequency; }
};

struct Timing {
  double duration = 1.0;    // simulated time, s
  double t_minupdate = 0;   // s; every particle not updated for t_minupdate/2 is updated
  double t_icolmin = 5e-5;  // TC model window, s
  bool tc_model = true;
  double t_takedata = 0.1;  // s between frames (observables, in-situ measurements)
  int position_every = 1;   // positions and velocities stored every this many frames
  VelocityUpdate velocity_update = VelocityUpdate::kExact;
  // Each species updated when not updated within floor(its tau / min tau) windows, instead of
  // every window: the same h / tau for every species (docs/model.md, "Per-species interval").
  bool per_species_interval = false;
  // Safety net against inelastic collapse: more events than this times N in one update
  // window means simulated time has stopped advancing.
  double max_events_per_particle_per_window = 200;
};

struct Box {
  double length_x = 0.18;  // Lx, m
  double length_y = 0.09;  // Ly, m
  double area() const { return length_x * length_y; }
};

enum class InitialGenerator { kPaperReplicas, kRandomRelaxed };

struct Initial {
  InitialGenerator generator = InitialGenerator::kPaperReplicas;
  int replicas_per_side = 5;        // the paper tiles 5 x 5 copies of a reduced system
  double equilibration_time = 1.0;  // s of elastic motion of the reduced system (about 20 tau_p)
  // Initial velocities: each component Gaussian with the species' free-particle variance
  // sigma^2/(m gamma), or this rms value (m/s) where the species has no noise.
  double velocity_rms = 0;
};

// The run's random stream (sim/rng.hpp, docs/model.md). The two give statistically the same
// physics but different realisations; the Boost one draws Gaussians about twice as fast.
enum class RandomStreamKind { kGslMt19937, kBoostMt19937_64 };

struct Scene {
  std::string source;  // file the scene came from (for messages and provenance)
  // The scene file and every file it extends (load_scene): what a run's output must not replace.
  std::vector<std::string> files;
  Box box;
  std::array<SpeciesParams, kSpeciesCount> species;
  Restitution restitution;
  Tray tray;
  Timing timing;
  Initial initial;
  std::uint64_t seed = 1;
  RandomStreamKind random_stream = RandomStreamKind::kBoostMt19937_64;
  double compacity() const;  // C = (N_c pi R_c^2 + N_p pi R_p^2) / (Lx Ly)
  // The number of p's, before rounding, that gives the c's compacity C (negative if the c's
  // alone cover more).
  double p_count_for_compacity(double compacity) const;
  int particle_count() const { return species[kC].count + species[kP].count; }
};

// A scene that violates a rule: the message names the file, the key and the allowed range.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& toml_text, const std::string& source_name);
// The resolved scene (after 'extends' and defaults) as TOML, stored in every output file.
std::string scene_to_toml(const Scene& scene);
// A resolved scene's TOML without its comment lines, which name the file it came from: what
// decides whether two runs are of one scene (the run cache's key, a resume, a cached file).
std::string scene_settings(const std::string& toml_text);
// The most of the tray's period one update interval may span (t_minupdate * frequency): the
// drive is followed at least once a period. (The paper's interval spans 0.6 % of it; the
// stability tests go to 60 %.)
inline constexpr double kMaxTrayPeriodFraction = 1;
// Checks physical consistency of an already filled scene; throws SceneError naming the key, and
// where `place` is given, the file and line it gives for the key.
void validate_scene(const Scene& scene, const std::function<std::string(const std::string& key)>& place = {});

}  // namespace granseg
