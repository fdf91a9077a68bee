// Velocity update of one particle over an interval dt under the paper's Eq. (1),
//   m dv/dt = -gamma (v - v_tray) + eta(t),   v_tray = x omega A sin(omega t),
// per Cartesian component. Pure functions; derivation in docs/model.md.
#pragma once
#include <cmath>

namespace granseg {

// What one velocity component of one species needs for the update.
struct AxisLangevin {
  double tau = INFINITY;         // m / gamma, s (infinite: no damping)
  double noise_over_mass = 0;    // sigma / m, m s^(-3/2)
  double drive_velocity = 0;     // omega A if this component feels the tray, else 0 (m/s)
  double omega = 0;              // rad/s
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
struct Phase { double sin, cos; };
inline Phase phase_of(double omega, double t) { return {std::sin(omega * t), std::cos(omega * t)}; }

// Inside one update window the drive turns by less than 0.02 rad and dt/tau stays below 0.01,
// so sin, cos, exp and expm1 of such small arguments are summed as series instead of calling
// libm: below kSmallArgument the first omitted term is under 1e-19 of the sum (round-off).
// Larger arguments go to libm. Measured: about 2 % of a quarter-tray run (docs/performance.md).
inline constexpr double kSmallArgument = 0.03;

// Taylor coefficients 1/k!, as constants: Horner's form with divisions would chain a dozen
// divisions and cost more than libm.
inline constexpr double kInverseFactorial[] = {1.0, 1.0, 1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 720,
                                               1.0 / 5040, 1.0 / 40320, 1.0 / 362880, 1.0 / 3628800,
                                               1.0 / 39916800};

// sin x and cos x, Horner form in x^2.
inline Phase sin_cos_small(double x) {
  if (std::abs(x) >= kSmallArgument) return {std::sin(x), std::cos(x)};
  const double* f = kInverseFactorial;
  const double x2 = x * x;
  const double s = x * (f[1] - x2 * (f[3] - x2 * (f[5] - x2 * (f[7] - x2 * (f[9] - x2 * f[11])))));
  const double c = f[0] - x2 * (f[2] - x2 * (f[4] - x2 * (f[6] - x2 * (f[8] - x2 * f[10]))));
  return {s, c};
}

// The phase at t from the phase at a nearby time t0 (angle = omega (t - t0)), by the angle
// addition formulas: no sin or cos of the large argument omega t.
inline Phase phase_after(const Phase& at_t0, double angle) {
  const Phase d = sin_cos_small(angle);
  return {at_t0.sin * d.cos + at_t0.cos * d.sin, at_t0.cos * d.cos - at_t0.sin * d.sin};
}

// e^(-u) and -expm1(-u) = 1 - e^(-u) for u >= 0 (series below kSmallArgument, else libm).
inline double exp_minus(double u) {
  if (u >= kSmallArgument) return std::exp(-u);
  const double* f = kInverseFactorial;
  return f[0] - u * (f[1] - u * (f[2] - u * (f[3] - u * (f[4] - u * (f[5] - u * (f[6] - u * (f[7] - u * (f[8] - u * f[9]))))))));
}
inline double one_minus_exp_minus(double u) {
  if (u >= kSmallArgument) return -std::expm1(-u);
  const double* f = kInverseFactorial;
  return u * (f[1] - u * (f[2] - u * (f[3] - u * (f[4] - u * (f[5] - u * (f[6] - u * (f[7] - u * (f[8] - u * (f[9] - u * f[10])))))))));
}

inline double periodic_response(const AxisLangevin& a, const Phase& phase) {
  if (a.drive_velocity == 0 || !std::isfinite(a.tau)) return 0.0;
  const double wt = a.omega * a.tau;
  return a.drive_velocity / (1.0 + wt * wt) * (phase.sin - wt * phase.cos);
}
inline double periodic_response(const AxisLangevin& a, double t) {
  if (a.drive_velocity == 0 || !std::isfinite(a.tau)) return 0.0;
  return periodic_response(a, phase_of(a.omega, t));
}

// exp(-dt/tau): how much of the deviation from the periodic response survives dt.
inline double decay_factor(const AxisLangevin& a, double dt) {
  return std::isfinite(a.tau) ? exp_minus(dt / a.tau) : 1.0;
}

// Standard deviation of the velocity noise gathered over dt by the exact OU solution,
//   (sigma/m) sqrt(tau (1 - exp(-2 dt/tau))), which tends to (sigma/m) sqrt(2 dt) as tau -> inf.
inline double exact_noise_sd(const AxisLangevin& a, double dt) {
  if (a.noise_over_mass == 0) return 0.0;
  const double spread = std::isfinite(a.tau) ? a.tau * one_minus_exp_minus(2.0 * dt / a.tau) : 2.0 * dt;
  return a.noise_over_mass * std::sqrt(spread);
}

// Exact update: v(t+dt) = u(t+dt) + (v(t) - u(t)) e^(-dt/tau) + sd * xi, xi ~ N(0, 1).
// The response values and factors are arguments so a sweep can compute them once per species.
inline double exact_update(double v, double response_from, double response_to, double decay,
                           double noise_sd, double xi) {
  return response_to + (v - response_from) * decay + noise_sd * xi;
}

// The paper's first-order (Euler-Maruyama) update, forces evaluated at the interval start
// (tray_from is the tray velocity felt there).
inline double first_order_update(const AxisLangevin& a, double v, double tray_from, double dt, double xi) {
  const double damping = std::isfinite(a.tau) ? (v - tray_from) * dt / a.tau : 0.0;
  return v - damping + a.noise_over_mass * std::sqrt(2.0 * dt) * xi;
}

// Stationary per-component velocity variance of a free particle, sigma^2 / (m gamma) (m^2/s^2).
inline double stationary_variance(const AxisLangevin& a) {
  return a.noise_over_mass * a.noise_over_mass * a.tau;
}

}  // namespace granseg
