// Engine benchmarks (not a test). Each line says what it ran; timings are medians of
// `repeats` runs, and every fast-path figure is paired with the reference path measured in the
// same process, so the ratio is meaningful on a noisy machine.
// Usage: bench_engine [repeats [section...]], sections kernels, elastic, standard, scaling (all by default).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "sim/collision.hpp"

#include "../tests/test_scenes.hpp"
#include "sim/engine.hpp"
#include "sim/initial.hpp"
#include "sim/rng.hpp"

using namespace granseg;
using Clock = std::chrono::steady_clock;

namespace {

struct Measure {
  double wall, simulated, collisions;
};

// Times `duration` simulated seconds after an untimed `warm_up`, which takes the start's
// transient (and the first list build) out of the figure.
Measure run_once(const Scene& s, const ParticleState& initial, const EngineOptions& o, double duration,
                 double warm_up) {
  Engine e(s, initial, o);
  NullObserver none;
  e.run_until(warm_up, none);
  const double t_start = e.time();
  double c0 = 0;
  for (auto k : e.observables().collisions) c0 += static_cast<double>(k);
  const auto t0 = Clock::now();
  e.run_until(t_start + duration, none);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  double c = 0;
  for (auto k : e.observables().collisions) c += static_cast<double>(k);
  return {wall, e.time() - t_start, c - c0};
}

Measure median_of(std::vector<Measure> m) {
  std::sort(m.begin(), m.end(), [](auto& a, auto& b) { return a.wall < b.wall; });
  return m[m.size() / 2];
}

Measure median(const Scene& s, const ParticleState& initial, const EngineOptions& o, double duration, int repeats,
               double warm_up = 0) {
  std::vector<Measure> m;
  for (int r = 0; r < repeats; ++r) m.push_back(run_once(s, initial, o, duration, warm_up));
  return median_of(m);
}

// The engine's variants that the benchmark compares with its default.
EngineOptions fast_path() { return {}; }
EngineOptions reference_path() {
  EngineOptions o;
  o.reference_path = true;
  return o;
}
EngineOptions with_loop(EngineOptions::ForceFreeLoop loop) {
  EngineOptions o;
  o.force_free_loop = loop;
  return o;
}

// The medians of `rounds` runs of each scene (durations[k] simulated s after `warm_up`), the
// scenes taking turns round by round, each round starting one scene later: a spell of the
// machine's load then falls on all of them alike rather than on one scene's runs whole, and
// their ratios are measured in one run.
std::vector<Measure> alternated_medians(const std::vector<Scene>& scenes, const std::vector<double>& durations,
                                        double warm_up, int rounds) {
  std::vector<ParticleState> starts;
  for (const Scene& s : scenes) starts.push_back(make_initial_state(s));
  std::vector<std::vector<Measure>> runs(scenes.size());
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k0 = 0; k0 < scenes.size(); ++k0) {
      const std::size_t k = (k0 + static_cast<std::size_t>(r)) % scenes.size();
      runs[k].push_back(run_once(scenes[k], starts[k], fast_path(), durations[k], warm_up));
    }
  std::vector<Measure> medians;
  for (const auto& of_scene : runs) medians.push_back(median_of(of_scene));
  return medians;
}
EngineOptions scalar_scan() {
  EngineOptions o;
  o.vector_scan = false;
  return o;
}

// Plain-double twins of collision.hpp's time_to_contact_within and collide_pair, written as the
// hot loop would be without Eigen, to check that Vec2 costs nothing there.
double plain_time_to_contact_within(double dx, double dy, double dvx, double dvy, double contact, double horizon) {
  const double b = dx * dvx + dy * dvy;
  if (b >= 0.0) return kNever;
  const double c = dx * dx + dy * dy - contact * contact;
  if (c > -2.0 * b * horizon) return kNever;
  if (c <= 0.0) return 0.0;
  const double disc = b * b - (dvx * dvx + dvy * dvy) * c;
  if (disc < 0.0) return kNever;
  const double t = c / (-b + std::sqrt(disc));
  return t <= horizon ? t : kNever;
}

double plain_normal_impulse(double dx, double dy, double dvx, double dvy, double m_i, double m_j, double r) {
  const double norm = std::sqrt(dx * dx + dy * dy);
  const double vn = dvx * (dx / norm) + dvy * (dy / norm);
  return -(1.0 + r) * (m_i * m_j / (m_i + m_j)) * vn;
}

// Pairs as the window-start prediction sees them: gaps of up to a skin, random relative
// velocities, so that some approach within the horizon and most do not.
struct PairSample {
  double dx, dy, dvx, dvy;
};
std::vector<PairSample> pair_samples(std::size_t n) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> gap(0.0, 0.5), angle(0.0, 2 * M_PI), speed(-1.0, 1.0);
  std::vector<PairSample> p(n);
  for (auto& q : p) {
    const double d = 1.0 + gap(gen), a = angle(gen);
    q = {d * std::cos(a), d * std::sin(a), speed(gen), speed(gen)};
  }
  return p;
}

// Wall time of `kernel` over all samples, best of `repeats`; `sum` keeps the work observable.
template <class Kernel>
double time_kernel(const std::vector<PairSample>& p, int repeats, double* sum, Kernel kernel) {
  double best = INFINITY;
  for (int r = 0; r < repeats; ++r) {
    double acc = 0;
    const auto t0 = Clock::now();
    for (const auto& q : p) acc += kernel(q);
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    *sum = acc;
  }
  return best;
}

void eigen_cost(int repeats) {
  const std::vector<PairSample> p = pair_samples(2000000);
  const double horizon = 0.1, contact = 1.0;
  double sum_eigen = 0, sum_plain = 0, imp_eigen = 0, imp_plain = 0;
  const double predict_eigen = time_kernel(p, repeats, &sum_eigen, [&](const PairSample& q) {
    const double t = time_to_contact_within(Vec2(q.dx, q.dy), Vec2(q.dvx, q.dvy), contact, horizon);
    return t < kNever ? t : 0.0;
  });
  const double predict_plain = time_kernel(p, repeats, &sum_plain, [&](const PairSample& q) {
    const double t = plain_time_to_contact_within(q.dx, q.dy, q.dvx, q.dvy, contact, horizon);
    return t < kNever ? t : 0.0;
  });
  const double collide_eigen = time_kernel(p, repeats, &imp_eigen, [&](const PairSample& q) {
    return collide_pair(Vec2(q.dx, q.dy), Vec2(q.dvx, q.dvy), 1.0, 2.0, 0.5).normal_impulse;
  });
  const double collide_plain = time_kernel(p, repeats, &imp_plain, [&](const PairSample& q) {
    return plain_normal_impulse(q.dx, q.dy, q.dvx, q.dvy, 1.0, 2.0, 0.5);
  });
  std::printf(
      "Eigen::Vector2d vs plain doubles, wall time ratio (1 = free): contact prediction %.3f, "
      "pair collision %.3f; results %s\n",
      predict_eigen / predict_plain, collide_eigen / collide_plain,
      sum_eigen == sum_plain && imp_eigen == imp_plain ? "bit-identical" : "DIFFER");
}

// Cost of one Gaussian draw from each random stream (sim/rng.hpp), best of `repeats`.
void gaussian_cost(int repeats) {
  const int draws = 20000000;
  double ns[2] = {INFINITY, INFINITY}, sum[2] = {0, 0};
  const RandomStreamKind kinds[2] = {RandomStreamKind::kGslMt19937, RandomStreamKind::kBoostMt19937_64};
  for (int r = 0; r < repeats; ++r)
    for (int k = 0; k < 2; ++k) {
      RandomStream rng(kinds[k], 1);
      double acc = 0;
      const auto t0 = Clock::now();
      for (int i = 0; i < draws; ++i) acc += rng.gaussian();
      ns[k] = std::min(ns[k], 1e9 * std::chrono::duration<double>(Clock::now() - t0).count() / draws);
      sum[k] = acc;
    }
  std::printf("Gaussian draw: gsl_mt19937 %.2f ns, boost_mt19937_64 %.2f ns, ratio %.2f (sums %.4g, %.4g)\n", ns[0],
              ns[1], ns[0] / ns[1], sum[0], sum[1]);
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  const std::set<std::string> sections(argv + std::min(argc, 2), argv + argc);
  auto wanted = [&](const char* name) { return sections.empty() || sections.count(name) > 0; };
  std::printf("# granseg engine benchmark, medians of %d runs, one core\n", repeats);
  if (wanted("kernels")) {
    eigen_cost(std::max(5, repeats));
    gaussian_cost(std::max(3, repeats));
  }
  if (wanted("elastic")) {  // Elastic hard disks, area fraction 0.6.
    // 20 simulated s, about 1.5 million collisions and 0.7 s of wall time: long enough that a
    // burst of the machine's load is averaged over, not caught or missed whole.
    const double elastic_duration = 20.0;
    const Scene big = testing::elastic_gas(10000, 0.6, elastic_duration, 0.05);
    const ParticleState ib = make_initial_state(big);
    // The engine's two loops for a scene without forces, and the scalar partner scan,
    // interleaved run by run so that the machine's load falls on all alike; the first is the
    // default, the figure bench/targets.sh reads.
    struct Variant {
      const char* name;
      EngineOptions options;
      std::vector<Measure> runs;
    };
    std::vector<Variant> variants = {
        {"adaptive windows", fast_path(), {}},
        {"windows of t_minupdate/2 = 0.05 s", with_loop(EngineOptions::ForceFreeLoop::kSceneWindows), {}}};
    if (vector_scan_available()) variants.push_back({"adaptive windows, scalar partner scan", scalar_scan(), {}});
    for (int r = 0; r < std::max(3, repeats); ++r)
      for (Variant& v : variants) v.runs.push_back(run_once(big, ib, v.options, elastic_duration, 0));
    const Measure base = median_of(variants[0].runs);
    std::printf("elastic disks N=10000 phi=0.6, fast path (adaptive windows): %.3g collisions per wall s\n",
                base.collisions / base.wall);
    for (std::size_t k = 1; k < variants.size(); ++k) {
      const Variant& v = variants[k];
      const Measure m = median_of(v.runs);
      std::printf("  %s: %.3g collisions per wall s, adaptive windows %.2fx (interleaved)\n", v.name,
                  m.collisions / m.wall, (base.collisions / base.wall) / (m.collisions / m.wall));
    }
    const Scene small = testing::elastic_gas(1000, 0.6, 1.0, 0.05);
    const ParticleState is = make_initial_state(small);
    const Measure fs = median(small, is, fast_path(), 1.0, repeats),
                  rs = median(small, is, reference_path(), 1.0, repeats);
    std::printf("elastic disks N=1000 phi=0.6: fast %.3g, reference %.3g collisions per wall s, ratio %.1f\n",
                fs.collisions / fs.wall, rs.collisions / rs.wall,
                (fs.collisions / fs.wall) / (rs.collisions / rs.wall));
  }
  if (wanted("standard")) {  // The standard scene at C = 0.60.
    const Scene quarter = testing::standard_scene_at(0.09, 0.045, 400, 0.6043);
    const ParticleState iq = make_initial_state(quarter);
    const Measure q = median(quarter, iq, fast_path(), 1.0, repeats, 0.02);
    std::printf("standard scene, quarter tray, C=0.60 (N_c=400, N_p=%d): %.3g simulated s per wall s\n",
                quarter.species[kP].count, q.simulated / q.wall);
    // The same scene with the slower GSL stream (another realisation, so its own start).
    auto with_gsl_stream = [&](Scene s, double duration) {
      s.random_stream = RandomStreamKind::kGslMt19937;
      const Measure m = median(s, make_initial_state(s), fast_path(), duration, repeats, 0.02);
      std::printf(
          "  the same with random_stream = gsl_mt19937 (the default up to model version 3): %.3g simulated s per wall "
          "s\n",
          m.simulated / m.wall);
    };
    with_gsl_stream(quarter, 1.0);
    const Scene full = testing::standard_scene_at(0.18, 0.09, 1600, 0.6043);
    const ParticleState iff = make_initial_state(full);
    const Measure fu = median(full, iff, fast_path(), 0.5, repeats, 0.02);
    std::printf("standard scene, full tray, C=0.60 (N_c=1600, N_p=%d): %.3g simulated s per wall s\n",
                full.species[kP].count, fu.simulated / fu.wall);
    with_gsl_stream(full, 0.5);
    const Scene tiny = testing::standard_scene_at(0.03, 0.015, 44, 0.6043);
    const ParticleState it = make_initial_state(tiny);
    const Measure tf = median(tiny, it, fast_path(), 0.2, repeats),
                  tr = median(tiny, it, reference_path(), 0.2, repeats);
    std::printf("standard scene, 1/36 tray (N=%d): fast/reference speed ratio %.1f\n", tiny.particle_count(),
                tr.wall / tf.wall);
  }
  if (wanted("scaling")) {
    const int rounds = std::max(3, repeats);
    std::printf(
        "# cost per particle: standard scene at C=0.60, tray scaled to hold N particles, timed after 0.02 s,"
        " sizes alternated over %d rounds\n",
        rounds);
    std::vector<Scene> scenes;
    std::vector<double> durations;
    for (int n : {1000, 3000, 10000, 30000, 100000}) {
      scenes.push_back(testing::standard_scene_holding(n));
      durations.push_back(std::max(0.04, 0.3 * 1000.0 / n));
    }
    const std::vector<Measure> medians = alternated_medians(scenes, durations, 0.02, rounds);
    std::vector<double> cost;
    for (std::size_t k = 0; k < scenes.size(); ++k)
      cost.push_back(1e6 * medians[k].wall / (scenes[k].particle_count() * medians[k].simulated * 1e3));
    const double at_10k = cost[2];
    for (std::size_t k = 0; k < scenes.size(); ++k)
      std::printf("N=%6d: %.3g microseconds of wall time per particle per simulated ms, %.2fx N=10^4\n",
                  scenes[k].particle_count(), cost[k], cost[k] / at_10k);
    // Elastic disks at 10^4 and 10^5, alternated: the figure to set beside another event-driven
    // code's at the two sizes (docs/performance.md compares EDMD's), whose ratio shows what the
    // memory, not the work, costs at 10^5. Timed after 0.5 simulated s, for about 1.3 million
    // collisions at each size.
    const double elastic_warm_up = 0.5;
    const std::vector<double> elastic_durations = {20.0, 2.0};
    const std::vector<Scene> elastic = {
        testing::elastic_gas(10000, 0.6, elastic_warm_up + elastic_durations[0], 0.05),
        testing::elastic_gas(100000, 0.6, elastic_warm_up + elastic_durations[1], 0.05)};
    const std::vector<Measure> elastic_medians =
        alternated_medians(elastic, elastic_durations, elastic_warm_up, rounds);
    const double at_10k_per_s = elastic_medians[0].collisions / elastic_medians[0].wall;
    const double at_100k_per_s = elastic_medians[1].collisions / elastic_medians[1].wall;
    std::printf(
        "elastic disks phi=0.6, alternated over %d rounds: N=10^4 %.3g, N=10^5 %.3g collisions per wall s; "
        "time per collision at 10^5 %.2fx 10^4\n",
        rounds, at_10k_per_s, at_100k_per_s, at_10k_per_s / at_100k_per_s);
  }
  return 0;
}
