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
  return std::isfinite(a.tau) ? std::exp(-dt / a.tau) : 1.0;
}

// Standard deviation of the velocity noise gathered over dt by the exact OU solution,
//   (sigma/m) sqrt(tau (1 - exp(-2 dt/tau))), which tends to (sigma/m) sqrt(2 dt) as tau -> inf.
inline double exact_noise_sd(const AxisLangevin& a, double dt) {
  if (a.noise_over_mass == 0) return 0.0;
  const double spread = std::isfinite(a.tau) ? -a.tau * std::expm1(-2.0 * dt / a.tau) : 2.0 * dt;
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
