// Initial conditions: the paper's replica protocol (Sec. II B) and the simple generator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sim/initial.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;
using namespace granseg::testing;

namespace {

Scene paper_scene(double lx, double ly, int n_c, int n_p, std::uint64_t seed = 1) {
  Scene s = standard_scene(lx, ly, n_c, n_p, 1.0);
  s.initial.generator = InitialGenerator::kPaperReplicas;
  s.seed = seed;
  return s;
}

// Largest overlap (m) between two disks, or between a disk and the box [0, lx] x [0, ly];
// brute force over all pairs so that it shares nothing with the generator's cell grid.
double largest_overlap(const ParticleState& s, const Scene& scene, double lx, double ly) {
  double worst = -INFINITY;
  auto r = [&](std::size_t i) { return scene.species[s.species[i]].radius; };
  for (std::size_t i = 0; i < s.size(); ++i) {
    worst = std::max({worst, r(i) - s.x[i], s.x[i] + r(i) - lx, r(i) - s.y[i], s.y[i] + r(i) - ly});
    for (std::size_t j = i + 1; j < s.size(); ++j)
      worst = std::max(worst, r(i) + r(j) - std::hypot(s.x[i] - s.x[j], s.y[i] - s.y[j]));
  }
  return worst;
}

int count_species(const ParticleState& s, int sp) {
  return static_cast<int>(std::count(s.species.begin(), s.species.end(), sp));
}

// Sample variance of the number of c's over a grid of cells, divided by the binomial variance
// N_c p (1 - p) of independently placed c's (p = 1 / cells).
double c_count_variance_ratio(const ParticleState& s, double lx, double ly, int nx, int ny) {
  std::vector<double> counts(static_cast<std::size_t>(nx * ny), 0.0);
  int n_c = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.species[i] != kC) continue;
    const int cx = std::min(nx - 1, static_cast<int>(s.x[i] / lx * nx));
    const int cy = std::min(ny - 1, static_cast<int>(s.y[i] / ly * ny));
    counts[cy * nx + cx] += 1;
    ++n_c;
  }
  const double mean = static_cast<double>(n_c) / counts.size();
  double var = 0;
  for (double c : counts) var += (c - mean) * (c - mean);
  var /= counts.size() - 1;
  const double p = 1.0 / counts.size();
  return var / (n_c * p * (1 - p));
}

}  // namespace

TEST(PaperReplicas, CompressionGivesTheReducedSystemWithoutOverlaps) {
  // Full tray at the standard compacity: 1600 / 25 = 64 c's and 7600 / 25 = 304 p's.
  const Scene s = paper_scene(0.18, 0.09, 1600, 7600);
  const ParticleState reduced = replicas::compress_reduced(s, s.seed);
  EXPECT_EQ(count_species(reduced, kC), 64);
  EXPECT_EQ(count_species(reduced, kP), 304);
  EXPECT_LT(largest_overlap(reduced, s, 0.18 / 5, 0.09 / 5), 0.0);
}

TEST(PaperReplicas, FullSystemHasExactCountsAndNoOverlapsAtC074) {
  // Counts that 25 does not divide: the surplus of rounding up is removed tile by tile.
  Scene s = paper_scene(0.09, 0.045, 403, 2497);
  ASSERT_NEAR(s.compacity(), 0.740, 0.002);
  const ParticleState st = make_initial_state(s);
  EXPECT_EQ(count_species(st, kC), 403);
  EXPECT_EQ(count_species(st, kP), 2497);
  EXPECT_LT(largest_overlap(st, s, 0.09, 0.045), 0.0);
}

TEST(PaperReplicas, CDensityIsHomogeneous) {
  // Statistic: the variance of the c count over a 20 x 20 grid (each replica split 4 x 4, so
  // every seed gives 16 independent cells of the reduced system, nu = 15 degrees of freedom)
  // against the binomial variance of independently placed c's. Hard-core exclusion makes a
  // homogeneous mixture fluctuate less than binomial (ratio < 1); clusters make it larger.
  // Pooled over 4 seeds (nu = 60) the ratio's standard error is sqrt(2/60) = 0.18, so a
  // homogeneous start stays below 1 + 3 * 0.18.
  double pooled = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Scene s = paper_scene(0.18, 0.09, 1600, 7600, seed);
    pooled += c_count_variance_ratio(make_initial_state(s), 0.18, 0.09, 20, 20) / seeds;
  }
  EXPECT_LT(pooled, 1 + 3 * std::sqrt(2.0 / 60));

  // The statistic can fail: the same c's packed into the left half double the variance ratio.
  const Scene s = paper_scene(0.18, 0.09, 1600, 7600, 1);
  ParticleState clustered = make_initial_state(s);
  for (std::size_t i = 0; i < clustered.size(); ++i)
    if (clustered.species[i] == kC) clustered.x[i] *= 0.5;
  EXPECT_GT(c_count_variance_ratio(clustered, 0.18, 0.09, 20, 20), 1 + 3 * std::sqrt(2.0 / 60));
}

TEST(PaperReplicas, RefusesAnUnpackableCompacityNamingTheHighestReached) {
  const Scene s = paper_scene(0.09, 0.045, 400, 2850);  // C = 0.82
  ASSERT_GT(s.compacity(), 0.81);
  try {
    make_initial_state(s);
    FAIL() << "C = 0.82 was packed";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("composition.compacity"), std::string::npos) << m;
    const auto at = m.find("jammed at C = ");
    ASSERT_NE(at, std::string::npos) << m;
    const double reached = std::stod(m.substr(at + 14));
    EXPECT_GT(reached, 0.74) << m;  // the paper's densest scene must stay reachable
    EXPECT_LT(reached, s.compacity()) << m;
    // The reduced system's own target (counts per tile rounded up) is at least the scene's.
    const auto needs = m.find("needs C = ");
    ASSERT_NE(needs, std::string::npos) << m;
    EXPECT_GE(std::stod(m.substr(needs + 10)), s.compacity() - 1e-12) << m;
  }
}

TEST(PaperReplicas, SameSeedSameStateOtherSeedOtherState) {
  const ParticleState a = make_initial_state(paper_scene(0.09, 0.045, 400, 1900, 7));
  const ParticleState b = make_initial_state(paper_scene(0.09, 0.045, 400, 1900, 7));
  const ParticleState c = make_initial_state(paper_scene(0.09, 0.045, 400, 1900, 8));
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_NE(a.x, c.x);
}

TEST(PaperReplicas, ReducedBoxTooSmallIsRefusedNamingTheKey) {
  Scene s = paper_scene(0.009, 0.0045, 4, 10);  // Lx/5 = 1.8 mm < 2.2 R_c
  try {
    validate_scene(s);
    FAIL() << "a reduced box narrower than a c was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("initial.replicas_per_side"), std::string::npos) << e.what();
  }
}

TEST(RandomRelaxed, ExactCountsAndNoOverlaps) {
  const Scene s = standard_scene(0.045, 0.0225, 100, 450, 1.0);
  ASSERT_EQ(s.initial.generator, InitialGenerator::kRandomRelaxed);
  const ParticleState st = make_initial_state(s);
  EXPECT_EQ(count_species(st, kC), 100);
  EXPECT_EQ(count_species(st, kP), 450);
  EXPECT_LT(largest_overlap(st, s, 0.045, 0.0225), 0.0);
}
