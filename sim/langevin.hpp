// Velocity update of one particle over an interval dt under the paper's Eq. (1),
//   m dv/dt = -gamma (v - v_tray) + eta(t),   v_tray = x omega A sin(omega t),
// per Cartesian component. Pure functions; derivation in docs/model.md.
#pragma once
#include <cmath>

#include "sim/always_inline.hpp"

namespace granseg {

// What one velocity component of one species needs for the update.
struct AxisLangevin {
  double tau = INFINITY;       // m / gamma, s (infinite: no damping)
  double noise_over_mass = 0;  // sigma / m, m s^(-3/2)
  double drive_velocity = 0;   // omega A if this component feels the tray, else 0 (m/s)
  double omega = 0;            // rad/s
  bool active() const { return std::isfinite(tau) || noise_over_mass > 0; }
};

// Tray velocity felt by this component at time t (m/s).
inline double tray_velocity(const AxisLangevin& a, double t) {
  return a.drive_velocity == 0 ? 0.0 : a.drive_velocity * std::sin(a.omega * t);
}

// The noise-averaged periodic (steady) response to the tray,
//   u(t) = omega A / (1 + omega^2 tau^2) (sin(omega t) - omega tau cos(omega t)),
// the solution that the exact update relaxes around. Without damping there is no response.
// sin and cos of the drive's phase omega t: computed once where several responses at one time
// are wanted (both partners of a collision).
struct Phase {
  double sin, cos;
};
inline Phase phase_of(double omega, double t) { return {std::sin(omega * t), std::cos(omega * t)}; }

// Inside one update window the drive turns by less than 0.02 rad and dt/tau stays below 0.01,
// so sin, cos and expm1 of such small arguments are summed as series instead of calling libm:
// below kSmallArgument the first omitted term is under 1e-17 of the sum (round-off). Larger
// arguments go to libm. The series are evaluated in Estrin's form (independent halves), since
// the collisions wait on their result: Horner's dependent chain cost more than libm.
inline constexpr double kSmallArgument = 0.03;

// sin x and cos x: series to x^7 and x^6.
inline Phase sin_cos_small(double x) {
  if (std::abs(x) >= kSmallArgument) return {std::sin(x), std::cos(x)};
  const double x2 = x * x, x4 = x2 * x2;
  const double s = x * ((1.0 - x2 * (1.0 / 6)) + x4 * (1.0 / 120 - x2 * (1.0 / 5040)));
  const double c = (1.0 - x2 * 0.5) + x4 * (1.0 / 24 - x2 * (1.0 / 720));
  return {s, c};
}

// The phase at t from the phase at a nearby time t0 (angle = omega (t - t0)), by the angle
// addition formulas: no sin or cos of the large argument omega t.
inline Phase phase_after(const Phase& at_t0, double angle) {
  const Phase d = sin_cos_small(angle);
  return {at_t0.sin * d.cos + at_t0.cos * d.sin, at_t0.cos * d.cos - at_t0.sin * d.sin};
}

// 1 - e^(-u) = -expm1(-u) for u >= 0: the series u (1 - u/2 + u^2/6 - ... - u^7/8!) below
// kSmallArgument, else libm.
GRANSEG_ALWAYS_INLINE double one_minus_exp_minus(double u) {
  if (u >= kSmallArgument) return -std::expm1(-u);
  const double u2 = u * u, u4 = u2 * u2;
  const double low = (1.0 - u * 0.5) + u2 * (1.0 / 6 - u * (1.0 / 24));
  const double high = (1.0 / 120 - u * (1.0 / 720)) + u2 * (1.0 / 5040 - u * (1.0 / 40320));
  return u * (low + u4 * high);
}

// The response is gain (sin - omega tau cos): its two constants, kept per species by the
// engine so that a collision's responses need no division. Without damping there is no response.
struct ResponseGain {
  double gain = 0, omega_tau = 0;
};
inline ResponseGain response_gain(const AxisLangevin& a) {
  if (a.drive_velocity == 0 || !std::isfinite(a.tau)) return {};
  const double wt = a.omega * a.tau;
  return {a.drive_velocity / (1.0 + wt * wt), wt};
}
inline double periodic_response(const ResponseGain& g, const Phase& phase) {
  return g.gain * (phase.sin - g.omega_tau * phase.cos);
}
inline double periodic_response(const AxisLangevin& a, const Phase& phase) {
  return periodic_response(response_gain(a), phase);
}
inline double periodic_response(const AxisLangevin& a, double t) {
  const ResponseGain g = response_gain(a);
  return g.gain == 0 ? 0.0 : periodic_response(g, phase_of(a.omega, t));  // no sin, cos without a drive
}

// The exact update's two factors over dt, from one evaluation of m = 1 - e^(-dt/tau):
//  - decay e^(-dt/tau) = 1 - m, how much of the deviation from the periodic response survives;
//  - noise_sd, the standard deviation of the velocity noise gathered over dt,
//    (sigma/m) sqrt(tau (1 - e^(-2 dt/tau))), with 1 - e^(-2 dt/tau) = m (2 - m); it tends to
//    (sigma/m) sqrt(2 dt) as tau -> inf (no damping).
struct ExactFactors {
  double decay, noise_sd;
};
GRANSEG_ALWAYS_INLINE ExactFactors exact_factors(const AxisLangevin& a, double dt) {
  if (!std::isfinite(a.tau)) return {1.0, a.noise_over_mass * std::sqrt(2.0 * dt)};
  const double u = dt / a.tau;
  const double m = one_minus_exp_minus(u);
  // 1 - m loses nothing near 1; far from it (large u) e^(-u) itself keeps its relative precision.
  const double decay = u < kSmallArgument ? 1.0 - m : std::exp(-u);
  return {decay, a.noise_over_mass * std::sqrt(a.tau * (m * (2.0 - m)))};
}
inline double decay_factor(const AxisLangevin& a, double dt) { return exact_factors(a, dt).decay; }
inline double exact_noise_sd(const AxisLangevin& a, double dt) { return exact_factors(a, dt).noise_sd; }

// Exact update: v(t+dt) = u(t+dt) + (v(t) - u(t)) e^(-dt/tau) + sd * xi, xi ~ N(0, 1).
// The response values and factors are arguments so a sweep can compute them once per species.
inline double exact_update(double v, double response_from, double response_to, double decay, double noise_sd,
                           double xi) {
  return response_to + (v - response_from) * decay + noise_sd * xi;
}

// The paper's first-order (Euler-Maruyama) update, forces evaluated at the interval start
// (tray_from is the tray velocity felt there).
inline double first_order_update(const AxisLangevin& a, double v, double tray_from, double dt, double xi) {
  const double damping = std::isfinite(a.tau) ? (v - tray_from) * dt / a.tau : 0.0;
  return v - damping + a.noise_over_mass * std::sqrt(2.0 * dt) * xi;
}

// Stationary per-component velocity variance of a free particle, sigma^2 / (m gamma) (m^2/s^2).
inline double stationary_variance(const AxisLangevin& a) { return a.noise_over_mass * a.noise_over_mass * a.tau; }

}  // namespace granseg
