// The Sec. III measures on configurations whose answer is known exactly (analysis/).
#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "analysis/histogram.hpp"
#include "analysis/polygon.hpp"
#include "analysis/reference_states.hpp"
#include "analysis/stripe_width.hpp"
#include "analysis/temperature.hpp"
#include "analysis/voronoi.hpp"
#include "tests/test_analysis_configs.hpp"

using namespace granseg;
using namespace granseg::analysis;
using granseg::testing::kRc;
using granseg::testing::kRp;
using granseg::testing::kTray;

namespace {

const double kHexDensity = M_PI / (2 * std::sqrt(3.0));  // area fraction of hexagonal close packing

// Width of a uniform band of coverage kHexDensity after a Gaussian blur of sigma and a
// threshold: each edge moves inwards by sigma Phi^-1(threshold / kHexDensity).
double blurred_band_width(double width, const StripeWidthParams& p) {
  return width - 2 * p.blur * kRc * gsl_cdf_ugaussian_Pinv(p.threshold / kHexDensity);
}

}  // namespace

// ---------------- W ----------------

TEST(StripeWidth, RunLengthsOfAHandMadeMaskAreCountedExactly) {
  PixelImage im;
  im.nx = 10;
  im.ny = 3;
  im.dx = 0.5;
  im.dy = 1;
  im.value.assign(30, 0.0);
  for (int i : {1, 2, 3}) im.at(i, 0) = 1;       // one run of 3
  for (int i : {0, 5, 6, 9}) im.at(i, 1) = 0.9;  // runs of 1, 2, 1 (edges count)
  // row 2 empty: contributes no run
  EXPECT_DOUBLE_EQ(mean_run_width(im, 0.5), 0.5 * 7 / 4);
  EXPECT_DOUBLE_EQ(mean_run_width(im, 0.95), 0.5 * 3 / 1);  // only the row-0 run exceeds 0.95
  im.value.assign(30, 0.0);
  EXPECT_EQ(mean_run_width(im, 0.5), 0.0);
}

TEST(StripeWidth, BlurConservesCoverageAndKeepsAUniformImageUniform) {
  const CDisks c = granseg::testing::random_gas(kTray, 400, kRc, 3);
  PixelImage im = pixellate(c, kTray, 0.5 * kRc);
  const double before = std::accumulate(im.value.begin(), im.value.end(), 0.0);
  gaussian_blur(im, kRc);
  // Mirror boundaries: the blur moves coverage around but loses none at the walls.
  EXPECT_NEAR(std::accumulate(im.value.begin(), im.value.end(), 0.0), before, 1e-9 * before);
  std::fill(im.value.begin(), im.value.end(), 0.25);
  gaussian_blur(im, 3 * kRc);
  for (double v : im.value) ASSERT_NEAR(v, 0.25, 1e-14);
}

TEST(StripeWidth, SingleHexStripeAcrossTheTrayHasItsWidth) {
  // 10 columns spanning the tray's height (Ly = 60 diameters): the band owned by the columns
  // is 10 sqrt(3) R_c wide; the blur and threshold shift each edge by a known amount. The
  // pixel grid resolves edges to half a pixel each, hence a tolerance of one pixel.
  const StripeWidthParams p;
  const double band = 10 * std::sqrt(3.0) * kRc;
  for (double x0 : {0.05, 0.0712345, 0.1}) {
    const CDisks c = granseg::testing::hex_columns(x0, kRc, 10, 60, kRc, 59);
    EXPECT_NEAR(stripe_width(c, kTray, p), blurred_band_width(band, p), p.pixel * kRc) << "x0 = " << x0;
  }
  // The same with a finer grid, a wider blur and another threshold.
  const StripeWidthParams q{0.25, 1.5, 0.4};
  const CDisks c = granseg::testing::hex_columns(0.06, kRc, 10, 60, kRc, 59);
  EXPECT_NEAR(stripe_width(c, kTray, q), blurred_band_width(band, q), q.pixel * kRc);
}

TEST(StripeWidth, TwoHexStripesGiveTheirMeanWidth) {
  const StripeWidthParams p;
  CDisks c = granseg::testing::hex_columns(0.02, kRc, 6, 60, kRc, 59);
  const CDisks wide = granseg::testing::hex_columns(0.10, kRc, 20, 60, kRc, 59);
  c.x.insert(c.x.end(), wide.x.begin(), wide.x.end());
  c.y.insert(c.y.end(), wide.y.begin(), wide.y.end());
  const double expected =
      0.5 * (blurred_band_width(6 * std::sqrt(3.0) * kRc, p) + blurred_band_width(20 * std::sqrt(3.0) * kRc, p));
  EXPECT_NEAR(stripe_width(c, kTray, p), expected, p.pixel * kRc);
}

TEST(StripeWidth, FiniteHexSlabMatchesTheBlurredRectangle) {
  // A crystal block of 20 rows of 10 touching disks in the middle of the tray, rows along x
  // so its top and bottom edges are straight. Continuum model: coverage kHexDensity on the
  // rectangle the disks own (odd rows sit R_c to the right: the side edges are at their
  // mean), blurred: the product of two Gaussian edge profiles; in each pixel row the run is
  // where it exceeds the threshold. Rows near the block's top and bottom are narrower, so W
  // falls below the block's width.
  const StripeWidthParams p;
  const int rows = 20, per_row = 10;
  const double x0 = 0.08, y0 = 0.03;
  const CDisks c = granseg::testing::hex_rows(x0, y0, rows, per_row, kRc);
  const double s = std::sqrt(3.0) * kRc, sigma = p.blur * kRc;
  const double a = x0 - kRc / 2, b = x0 + 2 * kRc * per_row - kRc / 2;
  const double lo = y0 - s / 2, hi = y0 + (rows - 0.5) * s;
  PixelImage grid = pixellate(CDisks{}, kTray, p.pixel * kRc);
  double total = 0;
  int runs = 0;
  for (int j = 0; j < grid.ny; ++j) {
    const double y = (j + 0.5) * grid.dy;
    const double fy = gsl_cdf_ugaussian_P((y - lo) / sigma) - gsl_cdf_ugaussian_P((y - hi) / sigma);
    // At the row's centre x the profile is highest; solve for the half-width where it
    // drops to the threshold (bisection on the symmetric x profile).
    const double mid = 0.5 * (a + b);
    auto value = [&](double x) {
      return kHexDensity * fy * (gsl_cdf_ugaussian_P((x - a) / sigma) - gsl_cdf_ugaussian_P((x - b) / sigma));
    };
    if (value(mid) <= p.threshold) continue;
    double in = mid, out = b + 10 * sigma;
    for (int k = 0; k < 100; ++k) (value(0.5 * (in + out)) > p.threshold ? in : out) = 0.5 * (in + out);
    total += 2 * (in - mid);
    ++runs;
  }
  const double expected = total / runs;
  EXPECT_NEAR(stripe_width(c, kTray, p), expected, p.pixel * kRc);
  EXPECT_LT(expected, b - a);
}

TEST(StripeWidth, UniformGasGivesSmallStableW) {
  // N_c = 1600 c's placed at random (c area fraction 0.17, the full tray's at C = 0.72 with
  // the p's removed). An isolated disk blurred with sigma = R_c peaks at 1 - exp(-1/2) = 0.39
  // < 0.5, so only chance clusters of touching c's register: W stays below 3 R_c, and five
  // independent gases agree to within 15% of their mean.
  const StripeWidthParams p;
  std::vector<double> w;
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    w.push_back(stripe_width(granseg::testing::random_gas(kTray, 1600, kRc, seed), kTray, p));
  const double mean = std::accumulate(w.begin(), w.end(), 0.0) / w.size();
  for (double v : w) {
    EXPECT_LT(v, 3 * kRc);
    EXPECT_NEAR(v, mean, 0.15 * mean);
  }
}

// ---------------- Voronoi density ----------------

TEST(VoronoiDensity, HexagonalPatchHasRhoOneInside) {
  const int columns = 15, per_column = 15;
  const CDisks c = granseg::testing::hex_columns(0.05, 0.03, columns, per_column, kRc);
  const auto rho = voronoi_densities(c, kTray);
  int interior = 0;
  for (int i = 0; i < columns; ++i)
    for (int j = 0; j < per_column; ++j) {
      const double r = rho[static_cast<std::size_t>(i * per_column + j)];
      if (i >= 2 && i < columns - 2 && j >= 2 && j < per_column - 2) {
        EXPECT_NEAR(r, 1.0, 1e-12);
        ++interior;
      }
      if (!std::isnan(r)) { EXPECT_LE(r, 1.0 + 1e-12); }  // the hexagon is the smallest cell
    }
  EXPECT_EQ(interior, 11 * 11);
  // The hull's cells are unbounded and discarded.
  EXPECT_TRUE(std::isnan(rho[0]));
}

TEST(VoronoiDensity, SquareLatticeHasRhoSqrt3Over2) {
  // Spacing 2 R_c: cells are squares of area 4 R_c^2, so rho = 2 sqrt(3) R_c^2 / 4 R_c^2.
  const int n = 12;
  const CDisks c = granseg::testing::square_lattice(0.03, 0.02, n, n, 2 * kRc, kRc);
  const auto rho = voronoi_densities(c, kTray);
  int kept = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double r = rho[static_cast<std::size_t>(i * n + j)];
      const bool hull = i == 0 || j == 0 || i == n - 1 || j == n - 1;
      if (hull) {
        EXPECT_TRUE(std::isnan(r));
      } else {
        EXPECT_NEAR(r, std::sqrt(3.0) / 2, 1e-12);
        ++kept;
      }
    }
  EXPECT_EQ(kept, (n - 2) * (n - 2));
}

TEST(VoronoiDensity, BoundedCellsReachingOutsideTheBoxAreKept) {
  // 3 x 3 square lattice: only the centre's cell is bounded; it spans +-R_c about the centre.
  const Box box{0.01, 0.01};
  CDisks c = granseg::testing::square_lattice(0.004, 0.004, 3, 3, 2 * kRc, kRc);
  auto rho = voronoi_densities(c, box);
  EXPECT_NEAR(rho[4], std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(std::count_if(rho.begin(), rho.end(), [](double r) { return std::isnan(r); }), 8);
  // Shift the lattice so the centre cell pokes through the left wall (centre at x = 0.5 R_c).
  // The old rule also dropped it for that; the paper's drops only unbounded cells.
  c = granseg::testing::square_lattice(0.5 * kRc - 2 * kRc, 0.004, 3, 3, 2 * kRc, kRc);
  rho = voronoi_densities(c, box);
  EXPECT_NEAR(rho[4], std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(std::count_if(rho.begin(), rho.end(), [](double r) { return std::isnan(r); }), 8);
}

namespace {

// A c near the left wall whose cell is closed by c's on both sides of it (all inside the box,
// none overlapping): A = (0.8, 7), B = (0.8, 13), C = (8, 10) form the hull, P = (3, 10) lies
// inside it. P's cell is the triangle of the circumcentres of PAB, PBC, PCA:
//   PAB on y = 10 with (x - 3)^2 = (x - 0.8)^2 + 9, so x = -8/55 (outside the box);
//   PBC on x = 5.5 (bisector of PC) with 2.5^2 + (y - 10)^2 = 4.7^2 + (y - 13)^2, so y = 14.14;
//   PCA by symmetry at (5.5, 5.86).
// Area = 8.28 (5.5 + 8/55) / 2 mm^2. Clipped at x = 0 it loses the tip of base
// 8.28 (8/55) / (5.5 + 8/55) and height 8/55.
constexpr double kMm = 1e-3;
const Box kWallBox{20 * kMm, 20 * kMm};
CDisks cell_past_the_wall() {
  CDisks c;
  c.radius = kRc;
  c.x = {0.8 * kMm, 0.8 * kMm, 8 * kMm, 3 * kMm};
  c.y = {7 * kMm, 13 * kMm, 10 * kMm, 10 * kMm};
  return c;
}
const double kApexX = -8.0 / 55 * kMm, kBase = 8.28 * kMm, kDepth = 5.5 * kMm - kApexX;
const double kHexagon = 2 * std::sqrt(3.0) * kRc * kRc;

}  // namespace

TEST(VoronoiDensity, PaperRuleKeepsABoundedCellWithAVertexPastTheWall) {
  ASSERT_LT(kApexX, 0.0);  // the old vertex-in-box rule would have dropped P
  const auto rho = voronoi_densities(cell_past_the_wall(), kWallBox);
  EXPECT_NEAR(rho[3], kHexagon / (0.5 * kBase * kDepth), 1e-12 * rho[3]);
  for (int k : {0, 1, 2}) EXPECT_TRUE(std::isnan(rho[static_cast<std::size_t>(k)])) << k;  // hull: unbounded
}

TEST(VoronoiDensity, ClippedRuleGivesEveryCellAFiniteDensityTilingTheBox) {
  const auto rho = voronoi_densities_clipped(cell_past_the_wall(), kWallBox);
  const double tip = 0.5 * (kBase * -kApexX / kDepth) * -kApexX;
  EXPECT_NEAR(rho[3], kHexagon / (0.5 * kBase * kDepth - tip), 1e-12 * rho[3]);
  double area = 0;
  for (double r : rho) {
    EXPECT_TRUE(std::isfinite(r));
    area += kHexagon / r;
  }
  EXPECT_NEAR(area, kWallBox.area(), 1e-12 * kWallBox.area());
}

TEST(VoronoiDensity, RulesOnAGasUnboundedCellsAreTheHullAndClippedCellsTileTheBox) {
  const CDisks c = granseg::testing::random_gas(kTray, 400, kRc, 11);
  // Hull vertices by Andrew's monotone chain, independent of CGAL (random points: no three collinear).
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return c.x[a] < c.x[b] || (c.x[a] == c.x[b] && c.y[a] < c.y[b]); });
  auto cross = [&](std::size_t o, std::size_t a, std::size_t b) {
    return (c.x[a] - c.x[o]) * (c.y[b] - c.y[o]) - (c.y[a] - c.y[o]) * (c.x[b] - c.x[o]);
  };
  std::vector<std::size_t> hull;
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t floor = hull.size();
    for (std::size_t k : order) {
      while (hull.size() >= floor + 2 && cross(hull[hull.size() - 2], hull.back(), k) <= 0) hull.pop_back();
      hull.push_back(k);
    }
    hull.pop_back();  // the last point starts the other chain
    std::reverse(order.begin(), order.end());
  }
  std::vector<bool> on_hull(c.size(), false);
  for (std::size_t k : hull) on_hull[k] = true;

  const auto paper = voronoi_densities(c, kTray);
  const auto clipped = voronoi_densities_clipped(c, kTray);
  double area = 0;
  int past_a_wall = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    EXPECT_EQ(std::isnan(paper[k]), on_hull[k]) << k;
    ASSERT_TRUE(std::isfinite(clipped[k])) << k;
    area += kHexagon / clipped[k];
    // Clipping only shrinks a cell: equal where the whole cell is in the box, denser where not.
    if (!on_hull[k]) {
      EXPECT_LE(paper[k], clipped[k] * (1 + 1e-12)) << k;
      past_a_wall += paper[k] < clipped[k] * (1 - 1e-12);
    }
  }
  EXPECT_NEAR(area, kTray.area(), 1e-12 * kTray.area());
  EXPECT_GT(past_a_wall, 0);  // the gas does have kept cells that reach past a wall
}

// ---------------- area available to the p's ----------------

TEST(AvailableArea, IsolatedCsExcludeFullDisks) {
  const double a = kRc + kRp;
  const CDisks c = granseg::testing::square_lattice(0.01, 0.01, 16, 8, 2.5 * a, kRc);  // no two disks of radius a touch
  const double expected = 1 - c.size() * M_PI * a * a / kTray.area();
  EXPECT_NEAR(available_area_fraction(c, kTray, kRp), expected, 1e-13);
}

TEST(AvailableArea, TwoOverlappingDisksAndAWallCutAreExact) {
  const Box box{0.02, 0.01};
  const double a = kRc + kRp;
  // Two disks of radius a at distance d overlap in a lens of area 2 a^2 acos(d/2a) - (d/2) sqrt(4a^2 - d^2).
  const double d = 1.3 * a;
  CDisks c;
  c.radius = kRc;
  c.x = {0.01, 0.01 + d};
  c.y = {0.005, 0.005};
  const double lens = 2 * a * a * std::acos(d / (2 * a)) - 0.5 * d * std::sqrt(4 * a * a - d * d);
  EXPECT_NEAR(available_area_fraction(c, box, kRp), 1 - (2 * M_PI * a * a - lens) / box.area(), 1e-13);
  // One disk at distance h < a from the left wall: the wall cuts off a segment
  // a^2 acos(h/a) - h sqrt(a^2 - h^2).
  const double h = 0.4 * a;
  c.x = {h};
  c.y = {0.005};
  const double segment = a * a * std::acos(h / a) - h * std::sqrt(a * a - h * h);
  EXPECT_NEAR(available_area_fraction(c, box, kRp), 1 - (M_PI * a * a - segment) / box.area(), 1e-13);
}

TEST(AvailableArea, CloseDomainApproachesTheHexagonLimit) {
  // R_c + R_p = 1.72 R_c exceeds the hexagon's circumradius 1.155 R_c, so every interior
  // c's disk covers its whole cell: its excluded area is 2 sqrt(3) R_c^2 exactly, and only
  // the domain's rim excludes more. The excess per c falls as the domain grows.
  const double hexagon = 2 * std::sqrt(3.0) * kRc * kRc;
  double previous_excess = INFINITY;
  for (int n : {6, 12, 24}) {
    const CDisks c = granseg::testing::hex_columns(0.05, 0.02, n, n, kRc);
    const auto areas = excluded_areas(c, kTray, kRc + kRp);
    for (int i = 1; i < n - 1; ++i)
      for (int j = 1; j < n - 1; ++j) EXPECT_NEAR(areas[static_cast<std::size_t>(i * n + j)], hexagon, 1e-12 * hexagon);
    const double fraction = available_area_fraction(c, kTray, kRp);
    const double limit = 1 - c.size() * hexagon / kTray.area();
    const double excess = (limit - fraction) * kTray.area() / c.size() / hexagon;  // per c, in hexagons
    EXPECT_GT(excess, 0);
    EXPECT_LT(excess, previous_excess * 0.6);  // ~1/n: rim over area
    previous_excess = excess;
  }
  EXPECT_LT(previous_excess, 0.1);
}

TEST(AvailableArea, AgreesWithMonteCarloWithinItsBinomialError) {
  // Random, overlapping c's, many against the walls. M uniform points; the fraction not
  // within R_c + R_p of any c is binomial: standard error sqrt(p (1 - p) / M). Tolerance 4 sigma.
  const Box box{0.02, 0.012};
  const double a = kRc + kRp;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(0, box.length_x), uy(0, box.length_y);
  CDisks c;
  c.radius = kRc;
  for (int k = 0; k < 40; ++k) {
    c.x.push_back(ux(rng));
    c.y.push_back(uy(rng));
  }
  const double exact = available_area_fraction(c, box, kRp);
  const int m = 400000;
  int free = 0;
  for (int s = 0; s < m; ++s) {
    const double x = ux(rng), y = uy(rng);
    bool covered = false;
    for (std::size_t k = 0; k < c.size() && !covered; ++k)
      covered = (c.x[k] - x) * (c.x[k] - x) + (c.y[k] - y) * (c.y[k] - y) < a * a;
    free += !covered;
  }
  const double p = static_cast<double>(free) / m;
  const double sigma = std::sqrt(p * (1 - p) / m);
  EXPECT_GT(p, 0.2);  // a configuration where the answer is far from 0 and 1
  EXPECT_LT(p, 0.8);
  EXPECT_NEAR(exact, p, 4 * sigma);
}

TEST(Polygon, DiskPolygonAreaLimits) {
  const Polygon square = rectangle(0, 0, 2, 2);
  EXPECT_NEAR(disk_polygon_intersection_area({1, 1}, 0.5, square), M_PI * 0.25, 1e-15);  // disk inside
  EXPECT_NEAR(disk_polygon_intersection_area({1, 1}, 10, square), 4, 1e-14);             // square inside
  EXPECT_NEAR(disk_polygon_intersection_area({0, 0}, 1, square), M_PI / 4, 1e-15);       // quarter disk at a corner
  EXPECT_NEAR(disk_polygon_intersection_area({5, 5}, 1, square), 0, 1e-15);              // apart
  const Polygon half = clip_to_nearer(square, {0, 1}, {2, 1});                           // x <= 1
  EXPECT_NEAR(polygon_area(half), 2, 1e-15);
}

// ---------------- granular temperature ----------------

TEST(Temperature, VarianceAboutTheSpeciesMeanTimesMass) {
  // c: vx = 0.3 +- 0.01, vy = -0.2 +- 0.02; p: vx = +-0.05, vy = 0. The drifts are removed.
  std::vector<double> vx, vy;
  std::vector<std::uint8_t> sp;
  for (int k = 0; k < 10; ++k) {
    const double s = k % 2 ? 1 : -1;
    vx.push_back(0.3 + 0.01 * s);
    vy.push_back(-0.2 + 0.02 * s);
    sp.push_back(kC);
    vx.push_back(0.05 * s);
    vy.push_back(0.0);
    sp.push_back(kP);
  }
  vx.push_back(0.05);
  vy.push_back(0.0);
  sp.push_back(kP);  // an 11th p: mean shifts, checked below
  const std::array<double, 2> m = {1.68e-5, 5.2e-7};
  const auto t = granular_temperature(vx, vy, sp, m);
  EXPECT_EQ(t[kC].count, 10);
  EXPECT_NEAR(t[kC].x, m[kC] * 1e-4, 1e-18);
  EXPECT_NEAR(t[kC].y, m[kC] * 4e-4, 1e-18);
  EXPECT_NEAR(t[kC].mean(), m[kC] * 2.5e-4, 1e-18);
  // p: values 6 x (+0.05), 5 x (-0.05): mean 0.05/11, variance 0.0025 - (0.05/11)^2.
  EXPECT_NEAR(t[kP].x, m[kP] * (0.0025 - std::pow(0.05 / 11, 2)), 1e-20);
  EXPECT_EQ(t[kP].y, 0.0);
  EXPECT_EQ(t[kP].count, 11);
}

// ---------------- histograms and peaks ----------------

namespace {
// Values at bin centres with the given counts per bin over [0, 1].
std::vector<double> values_with_counts(const std::vector<int>& counts) {
  std::vector<double> v;
  const double w = 1.0 / counts.size();
  for (std::size_t k = 0; k < counts.size(); ++k)
    for (int n = 0; n < counts[k]; ++n) v.push_back((k + 0.5) * w);
  return v;
}
}  // namespace

TEST(Histogram, ALonePeaksProminenceAndHeightErrorArePoisson) {
  // Every sample in one bin: the key col is the zero density beyond the range, so the peak
  // stands sqrt(count / inflation) standard errors out (Poisson, variance times the inflation).
  const Histogram h = normalized_histogram(std::vector<double>(400, 0.3), 0.0, 1.0, 25);
  const auto peaks = find_peaks(h);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peak_prominence_significance(h, peaks[0], 1.0), 20.0, 1e-9);
  EXPECT_NEAR(peak_prominence_significance(h, peaks[0], 4.0), 10.0, 1e-9);
  // Its density, 400 / (400 * 0.04) = 25, has the Poisson error sqrt(400) / (400 * 0.04) = 1.25,
  // doubled when the variance is inflated four times.
  EXPECT_EQ(peaks[0].bin, 7u);
  EXPECT_NEAR(density_error(h, peaks[0].bin, 1.0), 1.25, 1e-12);
  EXPECT_NEAR(density_error(h, peaks[0].bin, 4.0), 2.5, 1e-12);
  EXPECT_TRUE(std::isnan(density_error(h, 25, 1.0)));  // no such bin
  // Two bins of 100 and 300 samples next to each other at the low end: the smaller is a shoulder
  // of the larger, not a peak; the larger's col is the zero beyond the range on its far side.
  std::vector<double> v(100, 0.01);
  v.insert(v.end(), 300, 0.05);
  const Histogram g = normalized_histogram(v, 0.0, 1.0, 25);
  const auto gp = find_peaks(g);
  ASSERT_EQ(gp.size(), 1u);
  EXPECT_NEAR(gp[0].position, 0.06, 1e-12);
  EXPECT_NEAR(peak_prominence_significance(g, gp[0], 1.0), std::sqrt(300.0), 1e-9);
}

TEST(ReferenceStates, OneClusterOfOneAndTwoCsExcludesTheirDisksExactly) {
  // One c: one disk of radius R_c + R_p excluded. Two touching c's (2 R_c apart): the union of two
  // such disks, 2 pi a^2 minus their lens, 2 a^2 acos(d / 2a) - (d / 2) sqrt(4 a^2 - d^2).
  const double a = kRc + kRp, d = 2 * kRc;
  EXPECT_NEAR(one_cluster_available_area(1, kRc, kRp, kTray), 1 - M_PI * a * a / kTray.area(), 1e-12);
  const double lens = 2 * a * a * std::acos(d / (2 * a)) - 0.5 * d * std::sqrt(4 * a * a - d * d);
  EXPECT_NEAR(one_cluster_available_area(2, kRc, kRp, kTray), 1 - (2 * M_PI * a * a - lens) / kTray.area(), 1e-12);
  // A large cluster approaches the hexagon limit 1 - N 2 sqrt(3) R_c^2 / area from above (its rim
  // excludes more than a cell), and all its c's are at least 2 R_c apart.
  const CDisks c = close_packed_cluster(400, kRc, kTray);
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      ASSERT_GE(std::hypot(c.x[i] - c.x[j], c.y[i] - c.y[j]), d * (1 - 1e-12));
  const double hexagon_limit = 1 - 400 * 2 * std::sqrt(3.0) * kRc * kRc / kTray.area();
  const double area = one_cluster_available_area(400, kRc, kRp, kTray);
  EXPECT_LT(area, hexagon_limit);
  EXPECT_GT(area, hexagon_limit - 0.02);
  EXPECT_THROW(close_packed_cluster(100000, kRc, kTray), std::invalid_argument);
}

TEST(Histogram, NormalisedToUnitAreaWithOutOfRangeCounted) {
  std::vector<double> v = values_with_counts({1, 2, 4, 8, 4, 2, 1, 0, 0, 0});
  v.push_back(1.2);
  v.push_back(NAN);
  v.push_back(1.0);  // the upper end belongs to the last bin
  const Histogram h = normalized_histogram(v, 0, 1, 10);
  EXPECT_EQ(h.samples, 23u);
  EXPECT_EQ(h.above, 1u);
  EXPECT_EQ(h.not_finite, 1u);
  double area = 0;
  for (double d : h.density) area += d * h.bin_width();
  EXPECT_NEAR(area, 1.0, 1e-15);
  EXPECT_NEAR(h.density[3], 8 / (23 * 0.1), 1e-12);
  EXPECT_NEAR(h.density[9], 1 / (23 * 0.1), 1e-12);
}

TEST(Histogram, PeakAndThreeQuarterWidthExact) {
  // Counts 1 2 4 8 4 2 1 on bins of width 0.1: 3/4 of 8 is 6, reached halfway between the
  // centres of bins 2 and 3 and of bins 3 and 4: width = one bin.
  const Histogram h = normalized_histogram(values_with_counts({1, 2, 4, 8, 4, 2, 1, 0, 0, 0}), 0, 1, 10);
  const auto peaks = find_peaks(h);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peaks[0].position, 0.35, 1e-15);
  EXPECT_EQ(peaks[0].status, PeakWidthStatus::kOk);
  EXPECT_NEAR(peaks[0].left, 0.30, 1e-12);
  EXPECT_NEAR(peaks[0].right, 0.40, 1e-12);
  EXPECT_NEAR(peaks[0].width(), 0.1, 1e-12);
}

TEST(Histogram, TwoPeaksShouldersAndOpenEnds) {
  // A low peak at bin 1 (dips to 2 < 3/4 of 4 on both sides), a shoulder at bin 5 (never
  // dips below 3/4 of 6 before the higher bins: not a peak), and the main peak in the last
  // bin, which stays above 3/4 of 10 to the range's end: no width.
  const Histogram h = normalized_histogram(values_with_counts({2, 4, 2, 1, 5, 6, 5, 7, 9, 10}), 0, 1, 10);
  const auto peaks = find_peaks(h);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].position, 0.15, 1e-15);
  EXPECT_EQ(peaks[0].status, PeakWidthStatus::kOk);
  // 3/4 of 4 = 3: between 2 and 4 at half a bin on each side.
  EXPECT_NEAR(peaks[0].width(), 0.1, 1e-12);
  EXPECT_NEAR(peaks[1].position, 0.95, 1e-15);
  EXPECT_EQ(peaks[1].status, PeakWidthStatus::kOpenHigh);
  EXPECT_STREQ(to_string(peaks[1].status), "no_width_open_at_high_end");
  // Peaks below min_relative_height of the highest bin are ignored.
  EXPECT_EQ(find_peaks(h, 0.5).size(), 1u);
  // A flat histogram has one peak, open at both ends.
  const auto flat = find_peaks(normalized_histogram(values_with_counts({3, 3, 3, 3}), 0, 1, 4));
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_EQ(flat[0].status, PeakWidthStatus::kOpenBoth);
}
