// Mean stripe width W of the c domains along x (Sec. III): pixellate an image of the c's,
// blur it with a Gaussian, threshold it, and average the lengths of the above-threshold runs
// over all pixel rows. The paper gives no pixel size, blur or threshold; the defaults are in
// units of R_c and their effect on W is tabulated in docs/analysis.md.
#pragma once
#include <vector>

#include "analysis/disks.hpp"

namespace granseg::analysis {

struct StripeWidthParams {
  double pixel = 0.5;      // pixel side, in units of R_c
  double blur = 1.0;       // standard deviation of the Gaussian, in units of R_c
  double threshold = 0.5;  // a pixel is in a c domain when its blurred coverage exceeds this
};

// Pixel values on a grid covering the box exactly; pixel (i, j) has its centre at
// ((i + 1/2) dx, (j + 1/2) dy), row-major in j.
struct PixelImage {
  int nx = 0, ny = 0;
  double dx = 0, dy = 0;  // m
  std::vector<double> value;
  double& at(int i, int j) { return value[static_cast<std::size_t>(j) * nx + i]; }
  double at(int i, int j) const { return value[static_cast<std::size_t>(j) * nx + i]; }
};

// 1 where a pixel's centre lies inside a c, else 0. The grid has round(L / pixel_m) pixels
// per side so that it tiles the box exactly (dx, dy within a fraction of a pixel of pixel_m).
// `image` is overwritten; passing the same one every frame reuses its memory.
void pixellate(const CDisks& c, const Box& box, double pixel_m, PixelImage* image);
PixelImage pixellate(const CDisks& c, const Box& box, double pixel_m);
// Separable Gaussian of standard deviation sigma_m, truncated at 4 sigma and renormalised.
// The image is mirrored at the box edges: a domain against a wall is not thinned by the wall.
// `scratch` holds the intermediate image (reused between calls when given).
void gaussian_blur(PixelImage& image, double sigma_m, std::vector<double>* scratch = nullptr);
// Mean length (m, along x) of the runs of pixels with value > threshold over all rows;
// 0 when no pixel exceeds the threshold.
double mean_run_width(const PixelImage& image, double threshold);
// The three steps above with lengths from `params` times R_c.
double stripe_width(const CDisks& c, const Box& box, const StripeWidthParams& params);

}  // namespace granseg::analysis
