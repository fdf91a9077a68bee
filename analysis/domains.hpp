// Shape and placement of the c domains: clusters of c's sharing depletion area, the c density
// next to the walls against the bulk, and the anisotropy of the c coverage (stripes
// perpendicular to the driving against isotropic clusters). SI units throughout.
#pragma once
#include <vector>

#include "analysis/disks.hpp"
#include "analysis/stripe_width.hpp"

namespace granseg::analysis {

// Clusters of c's: connected components of the graph whose edges join c's with centre distance
// below bond_m. The paper's own criterion for c's that share depletion area is a distance below
// 2 (R_c + R_p) (Sec. IV B: excluded areas overlap), which is what the figures use.
// A c is within touch_m of a wall when the gap between its rim and the wall,
// min(x, Lx - x, y, Ly - y) - R_c, is <= touch_m: touch_m = 2 R_p is the wall's analogue of the
// bond (a p no longer fits between c and wall, so their excluded areas overlap).
// With no c's the three fractions are NaN.
struct ClusterStats {
  std::vector<int> sizes;       // size of every cluster (singletons included), descending
  double mean_size_per_c = 0;   // sum s^2 / sum s: the size of the cluster an average c is in
  double largest_fraction = 0;  // largest cluster / N_c
  double wall_attached_fraction =
      0;  // fraction of c's in clusters of >= min_size that have a member within touch_m of any wall
};
ClusterStats c_clusters(const CDisks& c, const Box& box, double bond_m, int min_size, double touch_m);

// c number density in strips of width strip_m along the walls, divided by the density of the bulk
// (the box minus all four strips). x_walls pools the strips at x = 0 and x = Lx, y_walls those at
// y = 0 and y = Ly (corners belong to both). 1 for a uniform arrangement; NaN where the bulk has no c.
// A c belongs to a strip when its centre is closer than strip_m to that wall; 2 strip_m must be
// below both box lengths, so that the bulk is not empty.
struct WallDensity {
  double x_walls = 0, y_walls = 0;
};
WallDensity wall_density(const CDisks& c, const Box& box, double strip_m);

// Anisotropy of the c domains: correlation lengths of the c coverage field (the pixel image of
// the c disks, as W uses, pixel side pixel_m, mean subtracted) along x and along y, each the
// distance at which the normalised autocorrelation (averaged over rows, resp. columns; no periodic
// wrap: the box has walls) first falls below 1/e, interpolated linearly between pixels.
// Stripes perpendicular to the driving (long along y) give ratio() >> 1; isotropic clusters ~1.
// The autocorrelation at lag k is the mean of the products over the n - k pixel pairs of each
// line. Lags are searched up to half the box: a length that is not reached there is +infinity
// (domains spanning the box that way, e.g. stripes across the tray). Both lengths are NaN when
// the image is uniform (no c, or all covered).
struct DomainAnisotropy {
  double length_x = 0, length_y = 0;  // m
  double ratio() const { return length_y / length_x; }
};
DomainAnisotropy domain_anisotropy(const CDisks& c, const Box& box, double pixel_m);
// The same on the image of the c domains as W sees them (Sec. III: pixellate, blur, threshold,
// with params' lengths in units of R_c): the gaps between touching c's are filled, so the lengths
// are those of the domains, not of the single disks inside them. The figures use this one.
DomainAnisotropy domain_anisotropy(const CDisks& c, const Box& box, const StripeWidthParams& params);
// The correlation lengths of any image (its mean subtracted), as above.
DomainAnisotropy image_anisotropy(PixelImage image);

}  // namespace granseg::analysis
