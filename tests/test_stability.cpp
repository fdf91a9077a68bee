// Where the methods fail: an update interval too long for the paper's first-order scheme.
// (Inelastic collapse without the TC model and jammed packings are covered in test_engine.cpp
// and test_initial.cpp.) Label `stability`.
#include <gtest/gtest.h>

#include <cmath>

#include "langevin.hpp"
#include "rng.hpp"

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
    const Moments first = iterate([&](double v, double xi) { return first_order_update(kFree, v, 0.0, dt, xi); }, steps, 11);
    const double expected = 2.0 / (2.0 - a);
    EXPECT_NEAR(first.variance, expected, 4 * variance_error(expected, 1 - a, steps)) << "a = " << a;

    const double decay = decay_factor(kFree, dt), sd = exact_noise_sd(kFree, dt);
    const Moments exact = iterate([&](double v, double xi) { return exact_update(v, 0.0, 0.0, decay, sd, xi); }, steps, 12);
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
