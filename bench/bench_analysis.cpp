// Analysis benchmarks (not a test): milliseconds per frame for each measure on the
// full tray at C = 0.72 (N_c = 1600, N_p = 9600), and W's dependence on its pixel size, blur
// and threshold on two generated configurations (docs/analysis.md). Usage: bench_analysis [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <vector>

#include "../tests/test_analysis_configs.hpp"
#include "analysis/measures.hpp"
#include "analysis/stripe_width.hpp"
#include "analysis/temperature.hpp"
#include "analysis/voronoi.hpp"

using namespace granseg;
using namespace granseg::analysis;
using Clock = std::chrono::steady_clock;

namespace {

const Box kTray{0.18, 0.09};
constexpr double kRc = granseg::testing::kRc, kRp = granseg::testing::kRp;

double median_ms(const std::function<double()>& f, int repeats) {
  std::vector<double> t;
  volatile double sink = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    sink = sink + f();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Three hex stripes across the tray's height, 4, 8 and 12 columns wide (1428 c's).
CDisks stripes() {
  CDisks c;
  c.radius = kRc;
  double x = 0.02;
  for (int columns : {4, 8, 12}) {
    const CDisks s = granseg::testing::hex_columns(x, kRc, columns, 60, kRc, 59);
    c.x.insert(c.x.end(), s.x.begin(), s.x.end());
    c.y.insert(c.y.end(), s.y.begin(), s.y.end());
    x += columns * std::sqrt(3.0) * kRc + 0.03;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 20;
  std::printf("# granseg analysis benchmark, full tray 0.18 x 0.09 m, medians of %d runs, one core\n", repeats);
  const CDisks gas = granseg::testing::random_gas(kTray, 1600, kRc, 1);
  // Velocities of all 11200 particles for the temperature (only its cost matters here).
  const int n_p = 9600;
  std::vector<double> vx, vy;
  std::vector<std::uint8_t> species(gas.size(), kC);
  species.resize(gas.size() + n_p, kP);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> v(0, 0.01);
  for (std::size_t i = 0; i < species.size(); ++i) {
    vx.push_back(v(rng));
    vy.push_back(v(rng));
  }
  const StripeWidthParams p;
  std::printf("measure W (pixel %.2g R_c, blur %.2g R_c, threshold %.2g): %.2f ms per frame\n", p.pixel, p.blur,
              p.threshold, median_ms([&] { return stripe_width(gas, kTray, p); }, repeats));
  std::printf("measure available area (exact, CGAL Delaunay + cell/disk clipping): %.2f ms per frame\n",
              median_ms([&] { return available_area_fraction(gas, kTray, kRp); }, repeats));
  std::printf("measure Voronoi densities (CGAL Delaunay): %.2f ms per frame\n",
              median_ms([&] { return voronoi_densities(gas, kTray)[0]; }, repeats));
  std::printf("measure temperature (11200 particles): %.3f ms per frame\n",
              median_ms(
                  [&] {
                    return granular_temperature(vx, vy, species, {1.68e-5, 5.2e-7})[0].x;
                  },
                  repeats));
  const CDisks striped = stripes();
  std::printf("measure W on the striped configuration: %.2f ms per frame\n",
              median_ms([&] { return stripe_width(striped, kTray, p); }, repeats));

  std::printf("\n# W / R_c against pixel, blur (units of R_c) and threshold\n");
  std::printf("# stripes: hex stripes 4, 8, 12 columns wide (owned widths 6.93, 13.9, 20.8 R_c, mean 13.9 R_c)\n");
  std::printf("# gas: 1600 c's at random, no overlaps (c area fraction 0.175)\n");
  std::printf("# pixel blur threshold W_stripes/R_c W_gas/R_c\n");
  for (double pixel : {0.25, 0.5, 1.0})
    for (double blur : {0.5, 1.0, 2.0})
      for (double threshold : {0.3, 0.5, 0.7}) {
        const StripeWidthParams q{pixel, blur, threshold};
        std::printf("%5.2f %4.1f %4.1f %7.2f %7.2f\n", pixel, blur, threshold, stripe_width(striped, kTray, q) / kRc,
                    stripe_width(gas, kTray, q) / kRc);
      }
  return 0;
}
