// Physical validation of the engine, each against an exact or a published result. The
// tolerances are a stated number of standard errors of the estimate (computed in the test).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "sim/engine.hpp"
#include "sim/initial.hpp"
#include "sim/langevin.hpp"
#include "sim/pressure.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;
using namespace granseg::testing;

namespace {

// Keeps what the tests need from every frame.
struct Recorder final : Observer {
  const Scene* scene = nullptr;  // set for the wall pressures (pressure.hpp)
  std::vector<double> time;
  std::vector<std::vector<double>> x, y, vx, vy;
  std::vector<Frame> frames;
  std::vector<double> kinetic, wall_pressure_x, wall_pressure_y;
  void on_frame(const Frame& f) override {
    time.push_back(f.time);
    x.push_back(*f.x);
    y.push_back(*f.y);
    vx.push_back(*f.vx);
    vy.push_back(*f.vy);
    double k = 0;
    for (const auto& ke : f.kinetic_energy) k += ke[0] + ke[1];
    kinetic.push_back(k);
    if (!scene) return;
    const Pressures p = frame_pressures(f, *scene);
    wall_pressure_x.push_back(0.5 * (p.wall[0] + p.wall[1]));
    wall_pressure_y.push_back(0.5 * (p.wall[2] + p.wall[3]));
  }
};

// Free particles: tiny disks far apart in a large box, so that nothing collides.
Scene free_particles(int n_c, int n_p, double duration) {
  Scene s = standard_scene(4.0, 4.0, n_c, n_p, duration);
  s.species[kC].radius = 1e-10;
  s.species[kP].radius = 1e-10;
  s.timing.t_takedata = 0.00731;  // incommensurate with the 1/12 s period
  return s;
}

ParticleState centred(const Scene& s) {
  ParticleState st = make_initial_state(s);
  // Start near the middle so that diffusion does not reach the walls in the run.
  for (std::size_t i = 0; i < st.size(); ++i) {
    st.x[i] = 1.5 + 0.25 * st.x[i];
    st.y[i] = 1.5 + 0.25 * st.y[i];
  }
  return st;
}

}  // namespace

namespace {

void expect_stationary_variance(RandomStreamKind stream) {
  Scene s = free_particles(1000, 1000, 4.0);
  s.random_stream = stream;
  Engine engine(s, centred(s));
  Recorder rec;
  engine.run_until(s.timing.duration, rec);
  ASSERT_EQ(engine.observables().collisions[kPP] + engine.observables().collisions[kCP], 0u);
  for (int sp : {kC, kP}) {
    const SpeciesParams& q = s.species[sp];
    const double expected = q.noise_y * q.noise_y / (q.mass * q.damping);
    // Mean of v_y^2 over particles and frames; the started-stationary OU has correlation
    // exp(-|dt|/tau) between frames, so the estimator's variance is
    // (2 expected^2 / N) (1/M^2) sum_kl exp(-2 |t_k - t_l| / tau).
    double sum = 0;
    std::size_t count = 0;
    for (const auto& vy : rec.vy)
      for (std::size_t i = 0; i < vy.size(); ++i)
        if (engine.state().species[i] == sp) {
          sum += vy[i] * vy[i];
          ++count;
        }
    const std::size_t frames = rec.vy.size();
    const double n = static_cast<double>(count) / frames;
    double corr = 0;
    for (std::size_t k = 0; k < frames; ++k)
      for (std::size_t l = 0; l < frames; ++l)
        corr += std::exp(-2 * std::abs(rec.time[k] - rec.time[l]) / q.relaxation_time());
    const double standard_error = expected * std::sqrt(2.0 / n * corr) / frames;
    EXPECT_NEAR(sum / count, expected, 4 * standard_error) << "species " << species_name(sp);
  }
}

}  // namespace

TEST(FreeParticles, StationaryVarianceIsSigmaSquaredOverMGamma) {
  expect_stationary_variance(RandomStreamKind::kGslMt19937);
}

// The faster stream gives the same physics (a different realisation).
TEST(FreeParticles, StationaryVarianceIsSigmaSquaredOverMGammaWithTheBoostStream) {
  expect_stationary_variance(RandomStreamKind::kBoostMt19937_64);
}

TEST(FreeParticles, TrayResponseHasTheExactAmplitudeAndPhase) {
  const Scene s = free_particles(1000, 1000, 3.0);
  Engine engine(s, centred(s));
  Recorder rec;
  engine.run_until(s.timing.duration, rec);
  const double w = s.tray.angular_frequency();
  for (int sp : {kC, kP}) {
    const SpeciesParams& q = s.species[sp];
    const double tau = q.relaxation_time();
    // Project the mean x velocity on sin and cos over whole periods (least squares over frames).
    double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
    const std::size_t frames = rec.vx.size();
    for (std::size_t k = 0; k < frames; ++k) {
      double v = 0;
      int cnt = 0;
      for (std::size_t i = 0; i < rec.vx[k].size(); ++i)
        if (engine.state().species[i] == sp) {
          v += rec.vx[k][i];
          ++cnt;
        }
      v /= cnt;
      const double sn = std::sin(w * rec.time[k]), cs = std::cos(w * rec.time[k]);
      ss += sn * sn;
      sc += sn * cs;
      cc += cs * cs;
      ys += v * sn;
      yc += v * cs;
    }
    const double det = ss * cc - sc * sc;
    const double a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
    // Velocity response omega A/(1 + w^2 tau^2) (sin - w tau cos), i.e. a position amplitude
    // A / sqrt(1 + w^2 tau^2): 6.0e-6 m (c), 4.3e-4 m (p).
    const double wt = w * tau;
    const double amplitude = std::hypot(a, b) / w, expected = s.tray.amplitude / std::sqrt(1 + wt * wt);
    // Noise on the projected mean velocity: sd of the per-frame mean, sqrt(var/N), reduced by
    // the number of independent stretches (duration / 2 tau, at least 1) and by sqrt(frames / 2)
    // where samples decorrelate faster than the drive period. Bounded generously by sqrt(var/N).
    const double noise = std::sqrt(q.noise_x * q.noise_x / (q.mass * q.damping) / 1000.0) / w;
    EXPECT_NEAR(amplitude, expected, 4 * noise + 1e-3 * expected) << species_name(sp);
    const double phase = std::atan2(b, a), expected_phase = std::atan2(-wt, 1.0);
    EXPECT_NEAR(phase, expected_phase, 4 * noise / expected + 2e-3) << species_name(sp);
  }
  EXPECT_NEAR(s.tray.amplitude / std::sqrt(1 + std::pow(w * s.species[kC].relaxation_time(), 2)), 6.0e-6, 0.05e-6);
}

TEST(FreeParticles, LongTimeDiffusionMatchesTheExactOrnsteinUhlenbeckResult) {
  Scene s = free_particles(0, 2000, 2.0);
  s.timing.t_takedata = 0.5;
  Engine engine(s, centred(s));
  Recorder rec;
  engine.run_until(s.timing.duration, rec);
  const SpeciesParams& q = s.species[kP];
  const double tau = q.relaxation_time();
  const double d = q.noise_y * q.noise_y / (q.damping * q.damping);  // D = sigma^2 / gamma^2
  for (std::size_t k = 1; k < rec.time.size(); ++k) {
    const double t = rec.time[k];
    double msd = 0;
    for (std::size_t i = 0; i < rec.y[k].size(); ++i) msd += std::pow(rec.y[k][i] - rec.y[0][i], 2);
    msd /= rec.y[k].size();
    const double expected = 2 * d * (t - tau * (1 - std::exp(-t / tau)));
    // Gaussian displacements: the MSD over N particles has relative error sqrt(2/N).
    EXPECT_NEAR(msd, expected, 4 * std::sqrt(2.0 / rec.y[k].size()) * expected) << "t = " << t;
  }
}

TEST(ElasticDisks, EnergyConservedToRoundOffOverAMillionCollisions) {
  Scene s = elastic_gas(1000, 0.5, 400.0);
  s.timing.t_takedata = 50;
  Engine engine(s, make_initial_state(s));
  Recorder rec;
  engine.run_until(s.timing.duration, rec);
  std::uint64_t collisions = 0;
  for (auto c : engine.observables().collisions) collisions += c;
  ASSERT_GE(collisions, 1'000'000u);
  for (double k : rec.kinetic) EXPECT_NEAR(k / rec.kinetic.front(), 1.0, 1e-11);
  EXPECT_LE(engine.max_overlap(), 1e-12);
}

// Henderson's equation of state for hard disks, Mol. Phys. 30, 971 (1975):
// Z = P/(n kT) = (1 + eta^2/8) / (1 - eta)^2, accurate to better than 1% for the fluid.
double henderson(double eta) { return (1 + eta * eta / 8) / ((1 - eta) * (1 - eta)); }

class HardDiskPressure : public ::testing::TestWithParam<double> {};

TEST_P(HardDiskPressure, WallPressureFollowsTheHendersonEquationOfState) {
  const double phi = GetParam();
  Scene s = elastic_gas(2500, phi, 120.0);
  s.timing.t_takedata = 2.0;
  Engine engine(s, make_initial_state(s));
  Recorder rec;
  rec.scene = &s;
  engine.run_until(s.timing.duration, rec);
  const double side = s.box.length_x, r = 0.5, kt = rec.kinetic.back() / 2500.0;  // 2D: KE = N kT
  // The bulk number density is measured away from the wall layers, which hold more or fewer
  // disks than the bulk; the wall pressure equals the bulk pressure at mechanical equilibrium.
  const double margin = 6.0;
  double inside = 0, pressure = 0;
  int used = 0;
  for (std::size_t k = 10; k < rec.time.size(); ++k, ++used) {  // after 20 time units of equilibration
    for (std::size_t i = 0; i < rec.x[k].size(); ++i)
      if (rec.x[k][i] > margin && rec.x[k][i] < side - margin && rec.y[k][i] > margin && rec.y[k][i] < side - margin)
        inside += 1;
    pressure += 0.5 * (rec.wall_pressure_x[k] + rec.wall_pressure_y[k]);
  }
  const double n_bulk = inside / used / ((side - 2 * margin) * (side - 2 * margin));
  const double eta = n_bulk * M_PI * r * r;
  const double z = pressure / used / (n_bulk * kt);
  // 2%: above the 1% accuracy of Henderson's form and the statistical error of these frames.
  EXPECT_NEAR(z / henderson(eta), 1.0, 0.02) << "eta_bulk = " << eta << ", Z = " << z;
}
INSTANTIATE_TEST_SUITE_P(AreaFractions, HardDiskPressure, ::testing::Values(0.3, 0.5));

TEST(ElasticDisks, VelocitiesRelaxToMaxwellBoltzmann) {
  Scene s = elastic_gas(2000, 0.3, 30.0);
  s.timing.t_takedata = 3.0;
  ParticleState st = make_initial_state(s);
  // Start far from Gaussian: every disk at speed 1 in a random direction (kurtosis of v_x 1.5).
  for (std::size_t i = 0; i < st.size(); ++i) {
    const double a = 2 * M_PI * (i * 0.6180339887498949 - std::floor(i * 0.6180339887498949));
    st.vx[i] = std::cos(a);
    st.vy[i] = std::sin(a);
  }
  Engine engine(s, st);
  Recorder rec;
  engine.run_until(s.timing.duration, rec);
  const auto& vx = rec.vx.back();
  double m2 = 0, m4 = 0;
  for (double v : vx) {
    m2 += v * v;
    m4 += v * v * v * v;
  }
  m2 /= vx.size();
  m4 /= vx.size();
  // Kurtosis of a Gaussian is 3, with standard error sqrt(24/N) for N samples.
  EXPECT_NEAR(m4 / (m2 * m2), 3.0, 4 * std::sqrt(24.0 / vx.size()));
  EXPECT_NEAR(m2, 0.5, 4 * 0.5 * std::sqrt(2.0 / vx.size()));  // equipartition: <v_x^2> = |v|^2/2
}

TEST(InelasticCooling, HaffsLawWithTheEnskogCoolingRate) {
  const double phi = 0.1, r = 0.9;
  // About 15 collisions per disk while T falls fourfold: well before clustering sets in.
  Scene s = elastic_gas(3000, phi, 60.0, 0.2);
  s.restitution.pp = r;
  s.timing.t_takedata = 2.0;
  Engine engine(s, make_initial_state(s));
  Recorder rec;
  engine.run_until(s.timing.duration, rec);
  // dT/dt = -(1 - r^2) n chi sigma sqrt(pi/m) T^(3/2) (2D Enskog, T = KE/N), so T^(-1/2)
  // grows linearly with slope B/2; chi is Henderson's contact value (1 - 7 eta/16)/(1 - eta)^2.
  const double n = 3000 / s.box.area(), chi = (1 - 7 * phi / 16) / ((1 - phi) * (1 - phi));
  const double slope_expected = 0.5 * (1 - r * r) * n * chi * 1.0 * std::sqrt(M_PI);
  // Least-squares slope of T^(-1/2) after a short transient from the Maxwellian start.
  double st = 0, sy = 0, stt = 0, sty = 0;
  int m = 0;
  for (std::size_t k = 2; k < rec.time.size(); ++k, ++m) {
    const double t = rec.time[k], yk = 1 / std::sqrt(rec.kinetic[k] / 3000);
    st += t;
    sy += yk;
    stt += t * t;
    sty += t * yk;
  }
  const double slope = (m * sty - st * sy) / (m * stt - st * st);
  ASSERT_LT(rec.kinetic.back(), 0.3 * rec.kinetic.front());  // it really cooled
  // 5%: the Sonine correction to the cooling rate at r = 0.9 is < 1%, the density of a
  // 3000-disk sample near walls shifts chi n by ~2%.
  EXPECT_NEAR(slope / slope_expected, 1.0, 0.05);
}
