// Cluster, wall-density and anisotropy measures of the c domains on configurations whose answer
// is known exactly (analysis/domains.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "analysis/domains.hpp"
#include "tests/test_analysis_configs.hpp"

using namespace granseg;
using namespace granseg::analysis;
using granseg::testing::kRc;
using granseg::testing::kRp;
using granseg::testing::kTray;

namespace {

const double kBond = 2 * (kRc + kRp);  // 2.58 mm: c's whose excluded areas overlap

CDisks join(CDisks a, const CDisks& b) {
  a.x.insert(a.x.end(), b.x.begin(), b.x.end());
  a.y.insert(a.y.end(), b.y.begin(), b.y.end());
  return a;
}

CDisks transposed(CDisks c) {
  std::swap(c.x, c.y);
  return c;
}

}  // namespace

// ---------------- clusters ----------------

TEST(Clusters, SquareLatticeIsOneClusterBelowTheBondAndSingletonsAbove) {
  // Spacing 2.5 mm < 2.58 mm bonds the four neighbours (the diagonal, 3.5 mm, does not);
  // spacing 2.7 mm bonds none.
  const int n = 10 * 8;
  ClusterStats s =
      c_clusters(granseg::testing::square_lattice(0.01, 0.01, 10, 8, 2.5e-3, kRc), kTray, kBond, 1, 2 * kRp);
  EXPECT_EQ(s.sizes, std::vector<int>{n});
  EXPECT_DOUBLE_EQ(s.mean_size_per_c, n);
  EXPECT_DOUBLE_EQ(s.largest_fraction, 1.0);
  s = c_clusters(granseg::testing::square_lattice(0.01, 0.01, 10, 8, 2.7e-3, kRc), kTray, kBond, 1, 2 * kRp);
  EXPECT_EQ(s.sizes, std::vector<int>(n, 1));
  EXPECT_DOUBLE_EQ(s.mean_size_per_c, 1.0);
  EXPECT_DOUBLE_EQ(s.largest_fraction, 1.0 / n);
}

TEST(Clusters, TwoHexPatchesGiveTheirSizes) {
  // Touching c's (neighbours 2 R_c = 1.5 mm apart) in patches of 6 x 5 = 30 and 3 x 4 = 12,
  // more than a bond apart and far from the walls.
  const CDisks c =
      join(granseg::testing::hex_columns(0.02, 0.03, 6, 5, kRc), granseg::testing::hex_columns(0.10, 0.04, 3, 4, kRc));
  const ClusterStats s = c_clusters(c, kTray, kBond, 1, 2 * kRp);
  EXPECT_EQ(s.sizes, (std::vector<int>{30, 12}));
  EXPECT_DOUBLE_EQ(s.mean_size_per_c, (30.0 * 30 + 12 * 12) / (30 + 12));
  EXPECT_DOUBLE_EQ(s.largest_fraction, 30.0 / 42);
  EXPECT_EQ(s.wall_attached_fraction, 0.0);
}

TEST(Clusters, APatchTouchingAWallIsAttachedAndACentralOneIsNot) {
  // The 30-patch's first column touches x = 0 (centres at x = R_c, gap 0); the 12-patch is
  // central; a lone c sits R_p from the floor (gap R_p <= 2 R_p).
  CDisks c =
      join(granseg::testing::hex_columns(kRc, 0.03, 6, 5, kRc), granseg::testing::hex_columns(0.10, 0.04, 3, 4, kRc));
  c.x.push_back(0.15);
  c.y.push_back(kRc + kRp);
  const double n = 43;
  EXPECT_DOUBLE_EQ(c_clusters(c, kTray, kBond, 1, 2 * kRp).wall_attached_fraction, 31 / n);
  EXPECT_DOUBLE_EQ(c_clusters(c, kTray, kBond, 2, 2 * kRp).wall_attached_fraction, 30 / n);  // the lone c is too small
  EXPECT_DOUBLE_EQ(c_clusters(c, kTray, kBond, 31, 2 * kRp).wall_attached_fraction, 0.0);    // so is the patch
  EXPECT_DOUBLE_EQ(c_clusters(c, kTray, kBond, 1, 0.5 * kRp).wall_attached_fraction, 30 / n);  // the lone c is too far
  // Moved 3 R_p off the wall, the patch is no longer attached at touch 2 R_p.
  c = join(granseg::testing::hex_columns(kRc + 3 * kRp, 0.03, 6, 5, kRc),
           granseg::testing::hex_columns(0.10, 0.04, 3, 4, kRc));
  EXPECT_EQ(c_clusters(c, kTray, kBond, 1, 2 * kRp).wall_attached_fraction, 0.0);
  // The same patch against the far walls x = Lx and y = Ly.
  c = granseg::testing::hex_columns(kTray.length_x - kRc - 5 * std::sqrt(3.0) * kRc, 0.03, 6, 5, kRc);
  EXPECT_DOUBLE_EQ(c_clusters(c, kTray, kBond, 1, 2 * kRp).wall_attached_fraction, 1.0);
  c = granseg::testing::hex_columns(0.05, kTray.length_y - kRc - 9 * kRc, 6, 5,
                                    kRc);  // top c's of odd columns at Ly - R_c
  EXPECT_DOUBLE_EQ(c_clusters(c, kTray, kBond, 1, 2 * kRp).wall_attached_fraction, 1.0);
}

TEST(Clusters, NoCsGiveNaNAndABadBondThrows) {
  CDisks none;
  none.radius = kRc;
  const ClusterStats s = c_clusters(none, kTray, kBond, 1, 2 * kRp);
  EXPECT_TRUE(s.sizes.empty());
  EXPECT_TRUE(std::isnan(s.mean_size_per_c) && std::isnan(s.largest_fraction) && std::isnan(s.wall_attached_fraction));
  EXPECT_THROW(c_clusters(granseg::testing::square_lattice(0.01, 0.01, 2, 2, 2e-3, kRc), kTray, 0.0, 1, 0),
               std::invalid_argument);
}

// ---------------- density at the walls ----------------

TEST(WallDensity, CsInTheYStripsAndACornerAgainstTheBulk) {
  // Strips 1 cm wide: the x strips have area 2 (0.01)(0.09) = 0.0018 m^2, the y strips
  // 2 (0.01)(0.18) = 0.0036 m^2, the bulk (0.16)(0.07) = 0.0112 m^2.
  const double strip = 0.01;
  CDisks c;
  c.radius = kRc;
  for (double x : {0.05, 0.09, 0.13})
    for (double y : {0.005, 0.085}) {
      c.x.push_back(x);
      c.y.push_back(y);
    }  // 6 in the y strips only
  for (int k = 0; k < 10; ++k) {
    c.x.push_back(0.03 + 0.012 * k);
    c.y.push_back(0.045);
  }  // 10 in the bulk
  // y: (6 / 0.0036) / (10 / 0.0112) = 28/15; x: none.
  WallDensity w = wall_density(c, kTray, strip);
  EXPECT_EQ(w.x_walls, 0.0);
  EXPECT_NEAR(w.y_walls, 28.0 / 15, 1e-12);
  // One c in the corner (0.005, 0.005) counts in both: x = (1 / 0.0018) / (10 / 0.0112) = 28/45,
  // y = (7 / 0.0036) / (10 / 0.0112) = 98/45. Tolerance: rounding of the strip areas only.
  c.x.push_back(0.005);
  c.y.push_back(0.005);
  w = wall_density(c, kTray, strip);
  EXPECT_NEAR(w.x_walls, 28.0 / 45, 1e-12);
  EXPECT_NEAR(w.y_walls, 98.0 / 45, 1e-12);
}

TEST(WallDensity, UniformLatticeGivesOneWithinItsDiscreteness) {
  // c's at ((i + 1/2) a, (j + 1/2) a), a = 2.5 mm: 72 x 36 fill the tray uniformly.
  const double a = 2.5e-3;
  const CDisks c = granseg::testing::square_lattice(0.5 * a, 0.5 * a, 72, 36, a, kRc);
  // Strips of 4 a hold exactly 4 columns (rows): every region has density 1/a^2, so 1 up to rounding.
  WallDensity w = wall_density(c, kTray, 4 * a);
  EXPECT_NEAR(w.x_walls, 1.0, 1e-12);
  EXPECT_NEAR(w.y_walls, 1.0, 1e-12);
  // Strips of 4.4 a still hold 4 columns (rows), of area 4.4 a each: the lattice's discreteness
  // moves the answer by up to one column per strip width, here exactly
  // (4 / 4.4) / (64 * 28 / (63.2 * 27.2)) for both (the bulk keeps 64 x 28 c's in 63.2 a x 27.2 a).
  w = wall_density(c, kTray, 4.4 * a);
  const double expected = (4 / 4.4) / (64.0 * 28 / (63.2 * 27.2));
  EXPECT_NEAR(w.x_walls, expected, 1e-12);
  EXPECT_NEAR(w.y_walls, expected, 1e-12);
}

TEST(WallDensity, EmptyBulkIsNaNAndTooWideAStripThrows) {
  CDisks c;
  c.radius = kRc;
  c.x = {0.005};
  c.y = {0.045};
  const WallDensity w = wall_density(c, kTray, 0.01);
  EXPECT_TRUE(std::isnan(w.x_walls) && std::isnan(w.y_walls));
  EXPECT_THROW(wall_density(c, kTray, 0.045), std::invalid_argument);  // no bulk left along y
  EXPECT_THROW(wall_density(c, kTray, 0.0), std::invalid_argument);
}

// ---------------- anisotropy ----------------

namespace {

// Pixel side R_c / 2 (the recommended one): the tray is 480 x 240 pixels of 0.375 mm.
const double kPixel = 0.5 * kRc;

// c's that paint a solid band of pixel columns [first, first + width) over the whole height:
// centres in columns 2 pixels apart from 2 pixels inside each edge, 2 pixels apart along y.
// They overlap on purpose (the measure sees only the coverage image): with R_c = 2 pixels every
// pixel centre in the band is within sqrt(1.5^2 + 1^2) = 1.80 pixels of a centre and every one
// outside at least 2.5 pixels from all, so the image is exactly the band.
void paint_band(CDisks& c, int first, int width, double height) {
  const int along = static_cast<int>(std::lround(height / (2 * kPixel)));
  for (int q = 2; q <= width - 2; q += 2)
    for (int m = 0; m <= along; ++m) {
      c.x.push_back((first + q) * kPixel);
      c.y.push_back(2 * m * kPixel);
    }
}

// Bands of 12 pixels (w = 4.5 mm) every 24 pixels (d = 9 mm) across the tray: 20 periods, the
// first band starting 6 pixels from x = 0 so that both walls lie in gaps.
CDisks vertical_bands() {
  CDisks c;
  c.radius = kRc;
  for (int m = 0; m < 20; ++m) paint_band(c, 6 + 24 * m, 12, kTray.length_y);
  return c;
}

}  // namespace

TEST(DomainAnisotropy, VerticalBandsHaveTheSquareWaveLengthAndSpanTheHeight) {
  // A square wave of band width w and period d, mean phi = w/d, has for lags t <= min(w, d - w)
  // <f(x) f(x + t)> = (w - t)/d, so its covariance is phi (1 - phi) - t/d and the normalised
  // autocorrelation 1 - t d / (w (d - w)), which falls to 1/e at t* = (1 - 1/e) w (d - w) / d
  // (here 1.4223 mm). In pixels (k = t / p, W = 12, D = 24, n = 480) the image is exactly that wave,
  // but without wrap the k pairs that a periodic sum would add back are the gap pixels at the
  // two walls, each contributing (1/2)^2; so the mean over n - k pairs is exactly
  // 1/4 - n k / (24 (n - k)), normalised 1 - (k/6) n / (n - k), and linear in k only up to
  // n / (n - k) = 1 + O(k/n). It crosses 1/e between k = 3 and 4.
  const DomainAnisotropy a = domain_anisotropy(vertical_bands(), kTray, kPixel);
  const double n = 480;
  auto rho = [&](double k) { return 1 - (k / 6) * n / (n - k); };
  const double inv_e = std::exp(-1.0);
  ASSERT_TRUE(rho(3) > inv_e && rho(4) < inv_e);
  const double discrete = kPixel * (3 + (rho(3) - inv_e) / (rho(3) - rho(4)));
  EXPECT_NEAR(a.length_x, discrete, 1e-12 * discrete);  // rounding only
  // Against the continuous t*: the no-wrap factor n / (n - k) = 1.008 shortens it by < 1%.
  const double w = 12 * kPixel, d = 24 * kPixel;
  const double continuous = (1 - inv_e) * w * (d - w) / d;
  EXPECT_NEAR(a.length_x, continuous, 0.01 * continuous);
  EXPECT_LT(a.length_x, continuous);
  // Every column is constant: the correlation along y stays 1, so the bands span the box.
  EXPECT_EQ(a.length_y, std::numeric_limits<double>::infinity());
  EXPECT_GT(a.ratio(), 100);
}

TEST(DomainAnisotropy, BandsTurnedByNinetyDegreesGiveARatioBelowOne) {
  // The transposed image in the transposed box: the lengths swap (the sums run in another order).
  const DomainAnisotropy upright = domain_anisotropy(vertical_bands(), kTray, kPixel);
  const DomainAnisotropy turned =
      domain_anisotropy(transposed(vertical_bands()), Box{kTray.length_y, kTray.length_x}, kPixel);
  EXPECT_NEAR(turned.length_y, upright.length_x, 1e-12 * upright.length_x);
  EXPECT_EQ(turned.length_x, std::numeric_limits<double>::infinity());
  EXPECT_LT(turned.ratio(), 1.0);
  // Horizontal bands in the tray itself (10 periods over its 240 pixel rows): ratio < 1 too,
  // with length_y from the same wave over n = 240 rows.
  CDisks rows;
  rows.radius = kRc;
  for (int m = 0; m < 10; ++m) paint_band(rows, 6 + 24 * m, 12, kTray.length_x);
  const DomainAnisotropy flat = domain_anisotropy(transposed(rows), kTray, kPixel);
  const double n = 240, inv_e = std::exp(-1.0);
  auto rho = [&](double k) { return 1 - (k / 6) * n / (n - k); };
  const double discrete = kPixel * (3 + (rho(3) - inv_e) / (rho(3) - rho(4)));
  EXPECT_NEAR(flat.length_y, discrete, 1e-12 * discrete);
  EXPECT_EQ(flat.length_x, std::numeric_limits<double>::infinity());
  EXPECT_LT(flat.ratio(), 1.0);
}

TEST(DomainAnisotropy, SquareLatticeInASquareBoxIsIsotropic) {
  // A 30 x 30 lattice of c's 3 mm apart at ((i + 1/2) 3 mm, ...) in a 9 cm square: the image is
  // symmetric under x <-> y, so the two lengths agree up to the order of the sums (1e-12).
  const Box square{0.09, 0.09};
  const DomainAnisotropy a =
      domain_anisotropy(granseg::testing::square_lattice(1.5e-3, 1.5e-3, 30, 30, 3e-3, kRc), square, kPixel);
  EXPECT_NEAR(a.ratio(), 1.0, 1e-12);
  // Each disk is 4 pixels across and the period 8 pixels: the 1/e point falls inside a disk.
  EXPECT_GT(a.length_x, 0.0);
  EXPECT_LT(a.length_x, 2 * kRc);
}

TEST(DomainAnisotropy, RoundHexPatchIsNearlyIsotropic) {
  // Touching c's of a hexagonal lattice within 15 R_c of the centre of a 9 cm square (a lattice
  // site at the centre). Unlike the square lattice it is not symmetric under a 90 degree turn:
  // c's are 2 R_c apart along y and sqrt(3) R_c along x, the gaps between them are below a pixel
  // and resolved differently along x and y, and the rim is stepped by about one disk. The gaps
  // lower the normalised correlation at short lags by a different amount along x and y, which
  // shifts each 1/e point by a fraction of the patch radius, not of a disk; over 40 random lattice
  // offsets the ratio stayed within 0.91-1.08 for radii 10-30 R_c (0.95 here): tolerance 10 %.
  const Box square{0.09, 0.09};
  const double r = 15 * kRc, cx = 0.045, cy = 0.045;
  const CDisks lattice = granseg::testing::hex_columns(cx - 20 * std::sqrt(3.0) * kRc, cy - 40 * kRc, 41, 41, kRc);
  CDisks patch;
  patch.radius = kRc;
  for (std::size_t k = 0; k < lattice.size(); ++k)
    if (std::hypot(lattice.x[k] - cx, lattice.y[k] - cy) < r) {
      patch.x.push_back(lattice.x[k]);
      patch.y.push_back(lattice.y[k]);
    }
  const DomainAnisotropy a = domain_anisotropy(patch, square, kPixel);
  EXPECT_NEAR(a.ratio(), 1.0, 0.10);
  EXPECT_GT(a.length_x, 2 * kRc);
  EXPECT_LT(a.length_x, 2 * r);
}

TEST(DomainAnisotropy, DomainImageOfSolidBandsIsTheBandsThemselves) {
  // The bands are solid in the pixel image and 12 pixels apart; a Gaussian of R_c (2 pixels,
  // truncated at 8) puts each edge's 0.5 level exactly on the edge and never reaches the next
  // band (mirrored at the walls, which lie mid-gap), so the thresholded domain image is the same
  // square wave and both lengths agree with the raw coverage's to rounding.
  const DomainAnisotropy raw = domain_anisotropy(vertical_bands(), kTray, kPixel);
  const DomainAnisotropy domains = domain_anisotropy(vertical_bands(), kTray, StripeWidthParams{});
  EXPECT_NEAR(domains.length_x, raw.length_x, 1e-12 * raw.length_x);
  EXPECT_EQ(domains.length_y, std::numeric_limits<double>::infinity());
}

TEST(DomainAnisotropy, DomainImageSeesTheShapeOfAnElongatedPatch) {
  // A patch of touching c's 8 columns wide (about 12 R_c along x) and 30 rows tall (60 R_c along y)
  // in the middle of a 9 cm square: a domain four to five times taller than wide. Its correlation
  // lengths scale with the patch's extent along each axis (for a solid rectangle, in proportion),
  // so the ratio must exceed 2, the figures' threshold for stripes, and the patch turned by 90
  // degrees must give the inverse order.
  const Box square{0.09, 0.09};
  const CDisks tall = granseg::testing::hex_columns(0.045 - 7 * std::sqrt(3.0) * kRc / 2, 0.045 - 30 * kRc, 8, 30, kRc);
  const DomainAnisotropy a = domain_anisotropy(tall, square, StripeWidthParams{});
  EXPECT_GT(a.ratio(), 2.0);
  const DomainAnisotropy b = domain_anisotropy(transposed(tall), square, StripeWidthParams{});
  EXPECT_LT(b.ratio(), 0.5);
}

TEST(DomainAnisotropy, UniformImageIsNaNAndABadPixelThrows) {
  CDisks none;
  none.radius = kRc;
  const DomainAnisotropy a = domain_anisotropy(none, kTray, kPixel);
  EXPECT_TRUE(std::isnan(a.length_x) && std::isnan(a.length_y));
  EXPECT_THROW(domain_anisotropy(none, kTray, 0.0), std::invalid_argument);
}
