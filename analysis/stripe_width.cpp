#include "analysis/stripe_width.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace granseg::analysis {

PixelImage pixellate(const CDisks& c, const Box& box, double pixel_m) {
  PixelImage im;
  pixellate(c, box, pixel_m, &im);
  return im;
}

void pixellate(const CDisks& c, const Box& box, double pixel_m, PixelImage* image) {
  if (!(pixel_m > 0)) throw std::invalid_argument("pixel size must be > 0, got " + std::to_string(pixel_m));
  PixelImage& im = *image;
  im.nx = std::max(1, static_cast<int>(std::lround(box.length_x / pixel_m)));
  im.ny = std::max(1, static_cast<int>(std::lround(box.length_y / pixel_m)));
  im.dx = box.length_x / im.nx;
  im.dy = box.length_y / im.ny;
  im.value.assign(static_cast<std::size_t>(im.nx) * im.ny, 0.0);
  const double r = c.radius, r2 = r * r;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const int i0 = std::max(0, static_cast<int>(std::floor((c.x[k] - r) / im.dx)));
    const int i1 = std::min(im.nx - 1, static_cast<int>(std::floor((c.x[k] + r) / im.dx)));
    const int j0 = std::max(0, static_cast<int>(std::floor((c.y[k] - r) / im.dy)));
    const int j1 = std::min(im.ny - 1, static_cast<int>(std::floor((c.y[k] + r) / im.dy)));
    for (int j = j0; j <= j1; ++j) {
      const double ey = (j + 0.5) * im.dy - c.y[k];
      for (int i = i0; i <= i1; ++i) {
        const double ex = (i + 0.5) * im.dx - c.x[k];
        if (ex * ex + ey * ey < r2) im.at(i, j) = 1.0;
      }
    }
  }
}

namespace {

std::vector<double> gaussian_kernel(double sigma_pixels) {
  const int half = std::max(1, static_cast<int>(std::ceil(4.0 * sigma_pixels)));
  std::vector<double> k(2 * half + 1);
  double sum = 0;
  for (int d = -half; d <= half; ++d) sum += k[d + half] = std::exp(-0.5 * d * d / (sigma_pixels * sigma_pixels));
  for (double& w : k) w /= sum;
  return k;
}

// Index reflected about the box edge (half-sample symmetric: -1 -> 0, n -> n - 1).
int mirror(int i, int n) {
  while (i < 0 || i >= n) i = i < 0 ? -1 - i : 2 * n - 1 - i;
  return i;
}

// One 1D pass along a row of n values, written as shifted row additions (which the compiler
// vectorises); only the taps that fall outside the row go through the mirror.
void blur_line(const double* in, double* out, int n, const std::vector<double>& k) {
  const int half = static_cast<int>(k.size() / 2);
  std::fill(out, out + n, 0.0);
  for (int d = -half; d <= half; ++d) {
    const double w = k[d + half];
    const int lo = std::max(0, -d), hi = std::min(n, n - d);
    for (int i = lo; i < hi; ++i) out[i] += w * in[i + d];
    for (int i = 0; i < std::min(lo, n); ++i) out[i] += w * in[mirror(i + d, n)];
    for (int i = std::max(hi, 0); i < n; ++i) out[i] += w * in[mirror(i + d, n)];
  }
}

}  // namespace

void gaussian_blur(PixelImage& im, double sigma_m, std::vector<double>* scratch) {
  if (!(sigma_m > 0)) return;  // no blur
  std::vector<double> own;
  std::vector<double>& tmp = scratch ? *scratch : own;
  tmp.resize(im.value.size());
  const auto kx = gaussian_kernel(sigma_m / im.dx);
  for (int j = 0; j < im.ny; ++j) {
    const std::size_t row = static_cast<std::size_t>(j) * im.nx;
    blur_line(&im.value[row], &tmp[row], im.nx, kx);
  }
  // The y pass adds whole rows, so it streams through memory instead of striding down columns.
  const auto ky = gaussian_kernel(sigma_m / im.dy);
  const int half = static_cast<int>(ky.size() / 2);
  std::fill(im.value.begin(), im.value.end(), 0.0);
  for (int j = 0; j < im.ny; ++j) {
    double* out = &im.value[static_cast<std::size_t>(j) * im.nx];
    for (int d = -half; d <= half; ++d) {
      const double w = ky[d + half];
      const double* in = &tmp[static_cast<std::size_t>(mirror(j + d, im.ny)) * im.nx];
      for (int i = 0; i < im.nx; ++i) out[i] += w * in[i];
    }
  }
}

double mean_run_width(const PixelImage& im, double threshold) {
  long long pixels = 0, runs = 0;
  for (int j = 0; j < im.ny; ++j) {
    bool inside = false;
    for (int i = 0; i < im.nx; ++i) {
      const bool on = im.at(i, j) > threshold;
      if (on) ++pixels;
      if (on && !inside) ++runs;
      inside = on;
    }
  }
  return runs == 0 ? 0.0 : im.dx * static_cast<double>(pixels) / static_cast<double>(runs);
}

double stripe_width(const CDisks& c, const Box& box, const StripeWidthParams& p) {
  // Fresh megabyte-sized images every frame cost more in page faults than the blur itself
  // (measured: 7.4 ms -> 1.1 ms per full-tray frame), so each thread keeps its buffers.
  thread_local PixelImage im;
  thread_local std::vector<double> scratch;
  pixellate(c, box, p.pixel * c.radius, &im);
  gaussian_blur(im, p.blur * c.radius, &scratch);
  return mean_run_width(im, p.threshold);
}

}  // namespace granseg::analysis
