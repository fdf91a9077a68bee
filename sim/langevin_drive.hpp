// The Langevin forces of Sec. II A on the event loop's particles: the update of one particle's
// velocity from its last update to a time (langevin.hpp's rules), and the sweep of step (8) that
// brings every particle to the window start and updates the stale ones. Both apply the same
// per-particle step; the sweep only computes the factors of its common interval once per window.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>

#include "sim/always_inline.hpp"
#include "sim/langevin.hpp"
#include "sim/particle_record.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"

namespace granseg {

// What one axis's update over an interval needs, besides the velocity and the noise draw.
struct AxisStep {
  double response_from, response_to;  // the drive's periodic response at both ends (exact update)
  double decay, noise_sd;             // exact_factors over the interval
  double tray_from;                   // the tray's velocity at the start (first-order update)
};

// Both components of q from `from` over dt: one Gaussian per noisy axis, x first.
GRANSEG_ALWAYS_INLINE void apply_step(ParticleRecord& q, const std::array<AxisLangevin, 2>& axis,
                                      const std::array<AxisStep, 2>& step, bool exact, double dt, RandomStream& rng) {
  double* v[2] = {&q.vx, &q.vy};
  for (int a = 0; a < 2; ++a) {
    const AxisStep& s = step[a];
    const double xi = axis[a].noise_over_mass > 0 ? rng.gaussian() : 0.0;
    *v[a] = exact ? exact_update(*v[a], s.response_from, s.response_to, s.decay, s.noise_sd, xi)
                  : first_order_update(axis[a], *v[a], s.tray_from, dt, xi);
  }
}

class LangevinDrive {
 public:
  explicit LangevinDrive(const Scene& scene) : exact_(scene.timing.velocity_update == VelocityUpdate::kExact) {
    omega_ = scene.tray.angular_frequency();
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      const SpeciesParams& p = scene.species[sp];
      const double drive = (scene.tray.driving && p.feels_tray) ? omega_ * scene.tray.amplitude : 0.0;
      axis_[sp][0] = {p.relaxation_time(), p.noise_x / p.mass, drive, omega_};
      axis_[sp][1] = {p.relaxation_time(), p.noise_y / p.mass, 0.0, omega_};
      active_[sp] = axis_[sp][0].active() || axis_[sp][1].active();
      for (int a = 0; a < 2; ++a) gain_[sp][a] = response_gain(axis_[sp][a]);
      driven_ = driven_ || drive != 0.0;
    }
    // Windows between a species' updates: 1, or with per-species intervals floor(tau / min tau)
    // over the species present, so that each is updated at the same fraction of its own tau.
    double tau_min = INFINITY;
    for (int sp = 0; sp < kSpeciesCount; ++sp)
      if (scene.species[sp].count > 0 && active_[sp]) tau_min = std::min(tau_min, scene.species[sp].relaxation_time());
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      const double ratio = scene.species[sp].relaxation_time() / tau_min;
      update_windows_[sp] = scene.timing.per_species_interval && std::isfinite(ratio)
                                ? std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(ratio)))
                                : 1;
    }
  }

  // Most particles were last updated at the window start: the collisions' updates reuse the
  // drive's response there instead of a sin and cos each.
  void start_window(double t0) {
    window_start_ = t0;
    window_phase_ = phase_of(omega_, t0);
    for (int sp = 0; sp < kSpeciesCount; ++sp)
      for (int a = 0; a < 2; ++a) response_at_window_start_[sp][a] = periodic_response(gain_[sp][a], window_phase_);
  }

  // Step (8) at the start of window k, the previous one having spanned last_span windows of h:
  // every particle flies to the window start, and each not updated since its species' last
  // update interval began is updated to it. Starts the window (start_window).
  void sweep(Particles& p, std::int64_t k, std::int64_t last_span, double h, RandomStream& rng) {
    const double t = static_cast<double>(k) * h;
    const double t_prev = static_cast<double>(k - last_span) * h;
    const double dt = t - t_prev;
    // The responses remembered at the previous window start are those at t_prev.
    const auto response_from = response_at_window_start_;
    start_window(t);
    // The factors over the window depend only on species and axis: computed once here.
    std::array<std::array<AxisStep, 2>, kSpeciesCount> window_step{};
    for (int sp = 0; sp < kSpeciesCount; ++sp)
      for (int a = 0; a < 2; ++a) {
        const AxisLangevin& L = axis_[sp][a];
        const ExactFactors x = exact_factors(L, dt);
        window_step[sp][a] = {response_from[sp][a], response_at_window_start_[sp][a], x.decay, x.noise_sd,
                              tray_velocity(L, t_prev)};
      }
    // Due: not updated since the start of the species' last update interval (t_prev itself for
    // one window, the same expression, so the same bits).
    std::array<double, kSpeciesCount> due{};
    for (int sp = 0; sp < kSpeciesCount; ++sp) due[sp] = static_cast<double>(k - last_span * update_windows_[sp]) * h;
    for (ParticleRecord& q : p) {
      drift(q, t);
      const int sp = q.species;
      if (!active_[sp] || q.t_vel > due[sp]) continue;
      if (q.t_vel == t_prev) {
        apply_step(q, axis_[sp], window_step[sp], exact_, dt, rng);
        q.t_vel = t;
      } else {
        update_velocity(q, t, rng);
      }
    }
  }

  // The Langevin update of q from its last update to t, both components.
  void update_velocity(ParticleRecord& q, double t, RandomStream& rng) {
    const int sp = q.species;
    const double dt = t - q.t_vel;
    if (!active_[sp] || dt <= 0.0) return;
    const double t_from = q.t_vel;
    // Both sides of each conditional are lvalues, so that it names the memo itself: with a
    // temporary on one side it copied the memo, and the copy's wide loads of the memo's fresh
    // narrow stores stalled on store forwarding.
    static constexpr IntervalFactors kNoFactors{};
    static constexpr std::array<double, 2> kNoResponse{};
    const IntervalFactors& f = exact_ ? interval_factors(sp, dt) : kNoFactors;
    const std::array<double, 2>& response_to = exact_ ? responses_at(t)[sp] : kNoResponse;
    // The response at t_from: remembered at the window start, else from the phase there (one
    // phase for both components).
    std::array<double, 2> response_from = response_at_window_start_[sp];
    if (exact_ && t_from != window_start_) {
      const Phase phase_from = phase_near_window_start(t_from);
      for (int a = 0; a < 2; ++a) response_from[a] = periodic_response(gain_[sp][a], phase_from);
    }
    std::array<AxisStep, 2> step{};
    for (int a = 0; a < 2; ++a)
      step[a] = {response_from[a], response_to[a], f.decay[a], f.noise_sd[a],
                 exact_ ? 0.0 : tray_velocity(axis_[sp][a], t_from)};
    apply_step(q, axis_[sp], step, exact_, dt, rng);
    q.t_vel = t;
  }

  // The drive's phase at t (for the end walls' velocity), near the window start.
  const Phase& phase_at(double t) {
    if (t != phase_memo_time_) {
      phase_memo_ = phase_near_window_start(t);
      phase_memo_time_ = t;
    }
    return phase_memo_;
  }

 private:
  // Both partners of a collision are updated to the same time, often from the same window
  // start: what depends only on the time, or on species and interval, is computed once and kept
  // for the next call (same functions, same arguments, so the same bits).
  struct IntervalFactors {
    std::array<double, 2> decay{}, noise_sd{};
  };
  const IntervalFactors& interval_factors(int sp, double dt) {
    Memo& m = factors_memo_[sp];
    if (dt != m.dt) {
      // Both components share tau, so the decay, and where their noise is the same (as in the
      // paper) the noise amplitude: one evaluation of the factors serves both.
      const ExactFactors x = exact_factors(axis_[sp][0], dt);
      m.factors.decay[0] = m.factors.decay[1] = x.decay;
      m.factors.noise_sd[0] = x.noise_sd;
      m.factors.noise_sd[1] =
          axis_[sp][1].noise_over_mass == axis_[sp][0].noise_over_mass ? x.noise_sd : exact_noise_sd(axis_[sp][1], dt);
      m.dt = dt;
    }
    return m.factors;
  }
  const std::array<std::array<double, 2>, kSpeciesCount>& responses_at(double t) {
    if (t != response_memo_time_) {
      const Phase phase = driven_ ? phase_at(t) : Phase{0, 1};
      for (int sp = 0; sp < kSpeciesCount; ++sp)
        for (int a = 0; a < 2; ++a) response_memo_[sp][a] = periodic_response(gain_[sp][a], phase);
      response_memo_time_ = t;
    }
    return response_memo_;
  }
  // Every time the loop asks about lies within a window or two of the window start, so the
  // drive's phase there is turned by a small angle (series) instead of taking sin and cos of
  // the large omega t.
  Phase phase_near_window_start(double t) const { return phase_after(window_phase_, omega_ * (t - window_start_)); }

  const bool exact_;
  double omega_ = 0;
  bool driven_ = false;  // some component feels the tray (else no phase is ever needed)
  std::array<std::array<AxisLangevin, 2>, kSpeciesCount> axis_{};
  std::array<std::array<ResponseGain, 2>, kSpeciesCount> gain_{};
  std::array<bool, kSpeciesCount> active_{};
  std::array<std::int64_t, kSpeciesCount> update_windows_{1, 1};  // windows between a species' updates
  double window_start_ = 0;
  Phase window_phase_{0, 1};
  std::array<std::array<double, 2>, kSpeciesCount> response_at_window_start_{};
  struct Memo {
    double dt = NAN;
    IntervalFactors factors;
  };
  std::array<Memo, kSpeciesCount> factors_memo_{};
  double response_memo_time_ = NAN, phase_memo_time_ = NAN;
  Phase phase_memo_{0, 1};
  std::array<std::array<double, 2>, kSpeciesCount> response_memo_{};
};

}  // namespace granseg
