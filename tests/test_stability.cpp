// Where the methods fail, each against an exact result: the first-order scheme's variance and
// drive response as the update interval grows, the straight flights' diffusion between
// updates, the TC model as t_icolmin -> 0, and the settings the scene reader refuses.
// (Inelastic collapse without the TC model and jammed packings are covered in test_engine.cpp
// and test_initial.cpp.) Label `stability`.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <fstream>
#include <string>

#include "sim/engine.hpp"
#include "sim/initial.hpp"
#include "sim/langevin.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;

namespace {

// A free component without drive: tau = 1 s, stationary variance (sigma/m)^2 tau = 1 m^2/s^2.
const AxisLangevin kFree{1.0, 1.0, 0.0, 0.0};

struct Moments {
  double variance = 0;
  double max_abs = 0;
};

// Iterates one update `steps` times from the stationary state and returns the sample variance.
template <class Update>
Moments iterate(Update update, int steps, std::uint64_t seed) {
  RandomStream rng(RandomStreamKind::kGslMt19937, seed);
  double v = rng.gaussian(), sum = 0, sum2 = 0, max_abs = 0;
  for (int n = 0; n < steps; ++n) {
    v = update(v, rng.gaussian());
    sum += v;
    sum2 += v * v;
    max_abs = std::max(max_abs, std::abs(v));
  }
  const double mean = sum / steps;
  return {sum2 / steps - mean * mean, max_abs};
}

// Standard error of the sample variance of an AR(1) series v' = phi v + noise with stationary
// variance s2 (Bartlett): sqrt(2 s2^2 / n * (1 + phi^2) / (1 - phi^2)).
double variance_error(double s2, double phi, int n) {
  return std::sqrt(2.0 * s2 * s2 / n * (1 + phi * phi) / (1 - phi * phi));
}

}  // namespace

// The first-order update v' = (1 - a) v + sqrt(2 a) xi (a = dt / tau) is an AR(1) map whose
// stationary variance is 2 / (2 - a) times the true one: 0.25 % too high at the paper's interval
// (t_minupdate / 2 = 0.005 tau_p), 33 % at a = 0.5, infinite at a = 2.
// The exact update has the true variance at every interval.
TEST(UpdateInterval, FirstOrderVarianceBiasIsTheExactArOneValue) {
  const int steps = 400000;
  for (double a : {0.01, 0.2, 0.5, 1.0}) {
    const double dt = a * kFree.tau;
    const Moments first =
        iterate([&](double v, double xi) { return first_order_update(kFree, v, 0.0, dt, xi); }, steps, 11);
    const double expected = 2.0 / (2.0 - a);
    EXPECT_NEAR(first.variance, expected, 4 * variance_error(expected, 1 - a, steps)) << "a = " << a;

    const double decay = decay_factor(kFree, dt), sd = exact_noise_sd(kFree, dt);
    const Moments exact =
        iterate([&](double v, double xi) { return exact_update(v, 0.0, 0.0, decay, sd, xi); }, steps, 12);
    EXPECT_NEAR(exact.variance, 1.0, 4 * variance_error(1.0, decay, steps)) << "a = " << a;
  }
}

TEST(UpdateInterval, FirstOrderDivergesBeyondTwoTauWhileExactStaysBounded) {
  // |1 - a| > 1 for a = 2.5: each step multiplies the velocity by 1.5 on average.
  const double dt = 2.5 * kFree.tau;
  const Moments first = iterate([&](double v, double xi) { return first_order_update(kFree, v, 0.0, dt, xi); }, 200, 3);
  EXPECT_GT(first.max_abs, 1e20);
  const double decay = decay_factor(kFree, dt), sd = exact_noise_sd(kFree, dt);
  const Moments exact = iterate([&](double v, double xi) { return exact_update(v, 0.0, 0.0, decay, sd, xi); }, 200, 4);
  EXPECT_LT(exact.max_abs, 6.0);  // 200 draws of a unit Gaussian stay below 6 sd (p ~ 4e-7)
}

namespace {

// p's only, far apart on a square grid in a big box (no collision, no wall within reach), with
// tau = 1 s and per-component stationary variance s2 = sigma^2 / (m gamma): free Langevin
// particles, so that the engine's update and flight rules are all there is.
Scene free_particles(int n, double h_over_tau, double s2, bool driven, VelocityUpdate update) {
  Scene s = granseg::testing::standard_scene(10.0, 10.0, 0, n, 1.0);
  const double mass = 1e-3, tau = 1.0;
  s.species[kP] = {mass,   1e-6, mass / tau, std::sqrt(s2 * mass * mass / tau), std::sqrt(s2 * mass * mass / tau),
                   driven, n};
  s.tray.driving = driven;
  s.tray.end_walls_move = false;
  s.timing.tc_model = false;
  s.timing.t_minupdate = 2 * h_over_tau * tau;  // windows of h = t_minupdate / 2
  s.timing.velocity_update = update;
  return s;
}

// The scene's c's, then its p's, on a square grid in the middle of the box, each with velocities
// drawn from its species' stationary distribution (per-component variance s2[species]).
ParticleState grid_start(const Scene& s, std::array<double, kSpeciesCount> s2, std::uint64_t seed) {
  const int n_c = s.species[kC].count, n = n_c + s.species[kP].count;
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  ParticleState st;
  st.resize(n);
  RandomStream rng(RandomStreamKind::kGslMt19937, seed);
  for (int i = 0; i < n; ++i) {
    st.species[i] = i < n_c ? kC : kP;
    st.x[i] = 2.0 + 6.0 * (i % side + 0.5) / side;
    st.y[i] = 2.0 + 6.0 * (i / side + 0.5) / side;
    const double sd = std::sqrt(s2[st.species[i]]);  // stationary from the start
    st.vx[i] = sd * rng.gaussian();
    st.vy[i] = sd * rng.gaussian();
  }
  return st;
}

// Position of particle i at the engine's current time (straight flight from its stored position).
double x_now(const Engine& e, int i) { return e.state().x[i] + e.state().vx[i] * (e.time() - e.state().t_pos[i]); }
double y_now(const Engine& e, int i) { return e.state().y[i] + e.state().vy[i] * (e.time() - e.state().t_pos[i]); }

}  // namespace

// Between updates the engine flies each particle straight at the velocity its last update gave,
// so over a time T = N h a free particle's displacement is h (v_1 + ... + v_N), a sum of a
// stationary AR(1) sequence (phi = exp(-h / tau), variance s2). Its variance is exactly
//   h^2 s2 [N (1 + phi) / (1 - phi) - 2 phi (1 - phi^N) / (1 - phi)^2],
// against the Ornstein-Uhlenbeck position's 2 s2 tau [T - tau (1 - exp(-T / tau))]: for long T
// the straight flights' diffusion coefficient is (h / 2 tau) coth(h / 2 tau) times the exact one,
// 1 + (h / tau)^2 / 12 + ...: 8e-6 too high at the paper's h / tau = 0.01 (t_minupdate / 2 at
// 0.01 tau_p is h = 0.005 tau_p, less still), 0.3 % at 0.2, 1.7 % at 0.45, the longest window the
// engine allows (t_minupdate < tau; docs/model.md). Error model: the mean of K squared Gaussian
// displacements has relative standard error sqrt(2 / K); K = 400 particles x 2 axes x 100 blocks
// of 20 tau: 0.35 %, so the 1.7 % is 4.8 errors from OU (the blocks' correlation through the
// velocity at their ends is of order tau / 20 tau, neglected).
TEST(UpdateInterval, StraightFlightDiffusionIsTheExactArOneSumAndExceedsOrnsteinUhlenbeck) {
  const int n = 400, blocks = 100;
  const double s2 = 1e-6, tau = 1.0, block = 20.0;
  for (double a : {0.01, 0.2, 0.45}) {
    SCOPED_TRACE("h / tau = " + std::to_string(a));
    const Scene s = free_particles(n, a, s2, false, VelocityUpdate::kExact);
    Engine engine(s, grid_start(s, {0.0, s2}, 5));
    NullObserver none;
    double sum_squares = 0;
    int samples = 0;
    std::vector<double> x0(n), y0(n);
    for (int i = 0; i < n; ++i) {
      x0[i] = x_now(engine, i);
      y0[i] = y_now(engine, i);
    }
    for (int b = 1; b <= blocks; ++b) {
      engine.run_until(b * block, none);
      for (int i = 0; i < n; ++i) {
        const double dx = x_now(engine, i) - x0[i], dy = y_now(engine, i) - y0[i];
        sum_squares += dx * dx + dy * dy;
        samples += 2;
        x0[i] = x_now(engine, i);
        y0[i] = y_now(engine, i);
      }
    }
    const double h = a * tau, phi = std::exp(-h / tau), windows = std::round(block / h);
    const double straight =
        h * h * s2 *
        (windows * (1 + phi) / (1 - phi) - 2 * phi * (1 - std::pow(phi, windows)) / ((1 - phi) * (1 - phi)));
    const double ou = 2 * s2 * tau * (block - tau * (1 - std::exp(-block / tau)));
    const double measured = sum_squares / samples, error = measured * std::sqrt(2.0 / samples);
    EXPECT_NEAR(measured, straight, 4 * error) << "OU " << ou;
    if (a >= 0.45) {
      EXPECT_GT(measured - ou, 4 * error)
          << "straight flights should diffuse faster than OU: " << measured << " vs " << ou;
    }
  }
}

// The paper's first-order update v' = v - (v - v_tray(t_from)) h / tau, noise-free, is a linear
// map whose periodic solution is u_n = Im(U exp(i omega t_n)) with U = a V / (exp(i omega h) - 1 + a),
// a = h / tau, V = omega A; the exact update keeps the true response U_c = V / (1 + i omega tau)
// at every interval. The engine's noise-free p's, after the transient, must sit on these to
// round-off, and the first-order response's error in amplitude and phase grows with h as the
// formula says.
TEST(UpdateInterval, FirstOrderDriveResponseIsTheMapsPeriodicSolutionAndExactIsTrue) {
  for (double a : {0.005, 0.05, 0.2, 0.45}) {
    for (VelocityUpdate update : {VelocityUpdate::kFirstOrder, VelocityUpdate::kExact}) {
      SCOPED_TRACE("h / tau = " + std::to_string(a) + (update == VelocityUpdate::kExact ? ", exact" : ", first order"));
      Scene s = free_particles(4, a, 0.0, true, update);
      const double omega = 2 * M_PI * s.tray.frequency;
      s.species[kP].damping = s.species[kP].mass / (3.92 / omega);  // omega tau = 3.92, as the p's
      const double tau_p = s.species[kP].mass / s.species[kP].damping, h = a * tau_p;
      s.timing.t_minupdate = 2 * h;
      const double v_drive = omega * s.tray.amplitude;
      const std::complex<double> i(0, 1);
      const std::complex<double> u_true = v_drive / (1.0 + i * omega * tau_p);
      const std::complex<double> u_map = a * v_drive / (std::exp(i * omega * h) - 1.0 + a);
      const std::complex<double> expected = update == VelocityUpdate::kExact ? u_true : u_map;
      Engine engine(s, grid_start(s, {0.0, 0.0}, 1));
      NullObserver none;
      double worst = 0, worst_against_true = 0;
      for (int k = 0; k < 40; ++k) {
        engine.run_until(40 * tau_p + k * 0.0173, none);  // after 40 tau the transient is below 1e-17
        const double t = engine.state().t_vel[0], v = engine.state().vx[0];
        worst = std::max(worst, std::abs(v - std::imag(expected * std::exp(i * omega * t))));
        worst_against_true = std::max(worst_against_true, std::abs(v - std::imag(u_true * std::exp(i * omega * t))));
      }
      EXPECT_LT(worst, 1e-9 * v_drive);
      // The check can tell the schemes apart: the first-order response misses the true one by
      // |U - U_c| = 0.0024 V at h / tau = 0.005 (amplitude +0.24 %, phase -0.009 rad), 0.29 V at 0.45.
      if (update == VelocityUpdate::kFirstOrder) { EXPECT_GT(worst_against_true, 1e-3 * v_drive); }
    }
  }
}

// The TC model (Sec. II B) makes a collision elastic when a particle collided less than
// t_icolmin before: with the paper's 5e-5 s the dense inelastic scene runs through; as
// t_icolmin -> 0 it is the plain inelastic model again, which collapses, and the engine must
// stop with a CollapseError (not hang).
TEST(TcModel, VanishingTIcolminCollapsesWithAnErrorThePapersValueRuns) {
  Scene s = granseg::testing::standard_scene(0.02, 0.02, 0, 0, 0.3);
  s.species[kP].count = static_cast<int>(0.78 * 0.02 * 0.02 / (M_PI * 5.4e-4 * 5.4e-4));
  s.tray.driving = false;
  s.timing.t_takedata = 0.1;
  s.timing.tc_model = true;
  NullObserver none;
  for (double t_icolmin : {1e-15, 0.0}) {
    s.timing.t_icolmin = t_icolmin;
    Engine engine(s, make_initial_state(s));
    EXPECT_THROW(engine.run_until(s.timing.duration, none), CollapseError) << "t_icolmin = " << t_icolmin;
  }
  s.timing.t_icolmin = 5e-5;
  Engine paper(s, make_initial_state(s));
  EXPECT_NO_THROW(paper.run_until(s.timing.duration, none));
  EXPECT_LE(paper.max_overlap(), 1e-12);
}

// A scene file cannot ask for an update interval the rules were not built for: t_minupdate at
// or beyond min tau (the first-order decay 1 - dt / tau would reach 0 within an interval), or none.
TEST(UpdateInterval, SceneFilesRefuseAnIntervalBeyondTauWithTheKeyAndRange) {
  const std::string path = ::testing::TempDir() + "/interval.toml";
  for (const char* fraction : {"1.5", "1", "0", "-0.1"}) {
    {
      std::ofstream f(path);
      f << "extends = \"" << GRANSEG_SOURCE_DIR
        << "/paper_params/table1.toml\"\n[timing]\nt_minupdate_tau_fraction = " << fraction << "\n";
    }
    try {
      (void)load_scene(path);
      FAIL() << "accepted t_minupdate_tau_fraction = " << fraction;
    } catch (const SceneError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("interval.toml"), std::string::npos) << msg;
      EXPECT_NE(msg.find("timing.t_minupdate_tau_fraction"), std::string::npos) << msg;
      EXPECT_NE(msg.find("allowed (0, 1)"), std::string::npos) << msg;
      EXPECT_NE(msg.find(":3:"), std::string::npos) << msg;  // the line that sets it
    }
  }
}

// Per-species intervals (timing.per_species_interval): the c's, whose tau is 73 times the p's,
// are updated every floor(tau_c / tau_p) = 73 windows instead of every window; the exact
// update keeps their velocity distribution exact at any interval. Free c's and p's (tiny, far
// apart): each c's last update sits on a multiple of 73 windows, each p's on the last window,
// and the c's per-component velocity variance is sigma_c^2 / (m_c gamma_c). Error model: the
// variance of K Gaussian samples has relative standard error sqrt(2 / K_eff), with K_eff =
// 200 c's x 2 axes x 20 samples 5 s apart (tau_c = 3.8 s: neighbouring samples correlate by
// e^(-5/3.8) = 0.27, counted as independent with the tolerance at 5 errors).
TEST(UpdateInterval, PerSpeciesIntervalsUpdateTheCsEvery73WindowsAndKeepTheirVariance) {
  Scene s = granseg::testing::standard_scene(10.0, 10.0, 200, 200, 1.0);
  for (auto& q : s.species) q.radius = 1e-6;
  s.tray.driving = false;
  s.tray.end_walls_move = false;
  s.timing.tc_model = false;
  s.timing.per_species_interval = true;
  const double s2_c = std::pow(s.species[kC].noise_x / s.species[kC].mass, 2) * s.species[kC].relaxation_time();
  const double s2_p = std::pow(s.species[kP].noise_x / s.species[kP].mass, 2) * s.species[kP].relaxation_time();
  Engine engine(s, grid_start(s, {s2_c, s2_p}, 9));
  const double h = engine.update_window();
  const auto windows_between =
      static_cast<std::int64_t>(std::floor(s.species[kC].relaxation_time() / s.species[kP].relaxation_time()));
  ASSERT_EQ(windows_between, 73);
  NullObserver none;
  double sum2 = 0;
  int samples = 0;
  for (int k = 1; k <= 20; ++k) {
    engine.run_until(5.0 * k, none);
    const std::int64_t now = std::llround(engine.time() / h);
    for (int i = 0; i < 400; ++i) {
      const std::int64_t last = std::llround(engine.state().t_vel[i] / h);
      if (i < 200) {
        ASSERT_EQ(last % windows_between, 0) << "c #" << i << " updated at window " << last;
        ASSERT_LT(now - last, windows_between + 1);
        sum2 += engine.state().vx[i] * engine.state().vx[i] + engine.state().vy[i] * engine.state().vy[i];
        samples += 2;
      } else {
        ASSERT_LE(now - last, 1) << "p #" << i;
      }
    }
  }
  EXPECT_NEAR(sum2 / samples, s2_c, 5 * s2_c * std::sqrt(2.0 / samples));
}

// The option is read from a scene file and written to the resolved scene only when set, so
// that every scene without it keeps its resolved text (and its runs' cache keys).
TEST(UpdateInterval, PerSpeciesIntervalIsASceneOptionResolvedOnlyWhenSet) {
  const std::string path = ::testing::TempDir() + "/per_species.toml";
  for (const bool set : {false, true}) {
    {
      std::ofstream f(path);
      f << "extends = \"" << GRANSEG_SOURCE_DIR << "/paper_params/table1.toml\"\n";
      if (set) f << "[timing]\nper_species_interval = true\n";
    }
    const Scene s = load_scene(path);
    EXPECT_EQ(s.timing.per_species_interval, set);
    EXPECT_EQ(scene_to_toml(s).find("per_species_interval") != std::string::npos, set);
  }
}
