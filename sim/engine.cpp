#include "engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <type_traits>

#include "collision.hpp"
#include "event_queue.hpp"
#include "langevin.hpp"
#include "neighbours.hpp"
#include "rng.hpp"
#include "vector_scan.hpp"

namespace granseg {

class EngineImpl {
 public:
  virtual ~EngineImpl() = default;
  virtual void run_until(double t_end, Observer& observer) = 0;
  virtual double time() const = 0;
  virtual double update_window() const = 0;
  virtual double window_length() const = 0;
  virtual const ParticleState& state() const = 0;
  virtual const Observables& observables() const = 0;
  virtual Checkpoint checkpoint() const = 0;
  virtual const Scene& scene() const = 0;
};

// A named namespace, not an anonymous one, although nothing outside this file uses it: GCC
// matches the profile of the profile-guided build (GRANSEG_PGO) to functions with internal
// linkage by the object file's path too, and the training build's objects lie elsewhere.
namespace engine_detail {

constexpr std::uint32_t kNoPartner = 0xFFFFFFFFu;
// Default skin (twice the shell radius) over the smallest radius, and how far ahead of a
// particle its new shell is centred, in shells; tuned in docs/performance.md.
constexpr double kDefaultSkinOverRadius = 0.55;
constexpr double kShellLead = 0.5;
// In free flight no window bounds a shell's life, and a thicker one pays (elastic disks at
// area fraction 0.6; docs/performance.md).
constexpr double kFreeFlightSkinOverRadius = 1.4;
// Adaptive windows are longer than the standard scene's, and a thicker skin pays a little there
// too (elastic disks at area fractions 0.2-0.6, 0.55 -> 0.9: 1.00-1.03x; docs/performance.md).
constexpr double kAdaptiveWindowSkinOverRadius = 0.9;

using Particle = ParticleRecord;
using Particles = std::vector<Particle>;

// Free flight's queue drops, unseen, the events whose particle has been given a newer one.
struct StillCurrent {
  const Particles* p = nullptr;
  bool operator()(const Event& e) const { return (*p)[e.i].counter == e.ci; }
};
using FreeFlightQueue = CalendarQueue<StillCurrent>;
// The update windows' queue drops, unseen, the events of a particle or partner that has had a
// velocity change since; the window loop runs only those that pass it.
struct BothCurrent {
  const Particles* p = nullptr;
  bool operator()(const Event& e) const {
    return (*p)[e.i].counter == e.ci && (e.is_wall() || (*p)[e.j].counter == e.cj);
  }
};
using WindowQueue = CalendarQueue<BothCurrent>;
// The calendar's first day, in update windows (it adapts to the events' rate).
constexpr double kCalendarDaysPerWindow = 16;
// Adaptive windows (scenes without Langevin forces): a window is halved after holding more than
// kMostEventsPerParticle events per particle or an rms flight longer than the smallest radius,
// and doubled after fewer than kFewestEventsPerParticle if the flight allows, up to
// kLongestSpan update intervals (elastic disks at area fractions 0.2-0.6; docs/performance.md).
constexpr double kFewestEventsPerParticle = 0.35;
constexpr double kMostEventsPerParticle = 1.0;
constexpr std::int64_t kLongestSpan = 64;

// Scenes without Langevin forces (no damping, no noise) and with still walls change velocities
// only at collisions: nothing fixes their windows (adaptive windows, or free flight, below).
bool in_free_flight(const Scene& scene) {
  for (const SpeciesParams& p : scene.species)
    if (p.count > 0 && (std::isfinite(p.relaxation_time()) || p.noise_x > 0 || p.noise_y > 0)) return false;
  return !(scene.tray.end_walls_move && scene.tray.end_wall_amplitude != 0 && scene.tray.angular_frequency() != 0);
}

// The loop of Sec. II B; for scenes for which in_free_flight holds, in adaptive windows
// (adapt_span). kFreeFlight (EngineOptions::ForceFreeLoop::kFreeFlight) keeps the same
// collisions, walls and observables but drops the update windows: each particle keeps one
// pending event, the earliest of its contacts, its wall and its shell exit, as in
// Smallenburg's EDMD; the windows remain only as the steps of run_until, frames and checks.
template <class Neighbours, class Queue, bool kFreeFlight>
class EventLoop final : public EngineImpl {
 public:
  EventLoop(const Scene& scene, ParticleState state, std::int64_t window, std::int64_t span, std::int64_t next_frame,
            const Observables& obs, const EngineOptions& options)
      : scene_(scene),
        s_(std::move(state)),
        rng_(scene.random_stream, scene.seed),
        k_(window),
        next_frame_(next_frame),
        obs_(obs) {
    p_.resize(s_.size());
    for (std::size_t i = 0; i < s_.size(); ++i)
      p_[i] = {s_.x[i],     s_.y[i],      s_.vx[i],      s_.vy[i],     s_.t_pos[i],
               s_.t_vel[i], s_.t_coll[i], s_.counter[i], s_.species[i]};
    vector_scan_ = options.vector_scan && vector_scan_available();
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      const SpeciesParams& p = scene_.species[sp];
      radius_[sp] = p.radius;
      mass_[sp] = p.mass;
      const double drive =
          (scene_.tray.driving && p.feels_tray) ? scene_.tray.angular_frequency() * scene_.tray.amplitude : 0.0;
      axis_[sp][0] = {p.relaxation_time(), p.noise_x / p.mass, drive, scene_.tray.angular_frequency()};
      axis_[sp][1] = {p.relaxation_time(), p.noise_y / p.mass, 0.0, scene_.tray.angular_frequency()};
      active_[sp] = axis_[sp][0].active() || axis_[sp][1].active();
      for (int a = 0; a < 2; ++a) gain_[sp][a] = response_gain(axis_[sp][a]);
      driven_ = driven_ || drive != 0.0;
    }
    h_ = 0.5 * scene_.timing.t_minupdate;
    // Windows between a species' updates: 1, or with per-species intervals floor(tau / min tau)
    // over the species present, so that each is updated at the same fraction of its own tau.
    double tau_min = INFINITY;
    for (int sp = 0; sp < kSpeciesCount; ++sp)
      if (scene_.species[sp].count > 0 && active_[sp])
        tau_min = std::min(tau_min, scene_.species[sp].relaxation_time());
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      const double ratio = scene_.species[sp].relaxation_time() / tau_min;
      update_windows_[sp] = scene_.timing.per_species_interval && std::isfinite(ratio)
                                ? std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(ratio)))
                                : 1;
    }
    adaptive_ = !kFreeFlight && in_free_flight(scene_) &&
                options.force_free_loop == EngineOptions::ForceFreeLoop::kAdaptiveWindows;
    span_ = adaptive_ ? std::max<std::int64_t>(1, span) : 1;
    smallest_radius_ = INFINITY;
    for (int sp = 0; sp < kSpeciesCount; ++sp)
      if (scene_.species[sp].count > 0) smallest_radius_ = std::min(smallest_radius_, scene_.species[sp].radius);
    omega_ = scene_.tray.angular_frequency();
    end_amplitude_ = scene_.tray.end_walls_move ? scene_.tray.end_wall_amplitude : 0.0;
    const double skin_over_radius = kFreeFlight ? kFreeFlightSkinOverRadius
                                    : adaptive_ ? kAdaptiveWindowSkinOverRadius
                                                : kDefaultSkinOverRadius;
    shell_base_ = 0.5 * (options.skin > 0 ? options.skin : skin_over_radius * smallest_radius_);
    max_window_events_ =
        static_cast<std::uint64_t>(scene_.timing.max_events_per_particle_per_window * static_cast<double>(p_.size())) +
        1000;
    radius_vec_.assign(radius_.begin(), radius_.end());
    if constexpr (kFreeFlight) {
      start_free_flight();
      return;
    }
    // The window-start prediction wants every particle at the window start: a no-op for a fresh
    // start (t_pos = 0) or a checkpoint (taken at a window start).
    if constexpr (!Neighbours::kAlwaysValid)
      for (std::size_t i = 0; i < p_.size(); ++i) drift(i, window_start());
    remember_response_at_window_start();
    if constexpr (std::is_same_v<Queue, WindowQueue>) queue_ = Queue(h_ / kCalendarDaysPerWindow, BothCurrent{&p_});
    if constexpr (!Neighbours::kAlwaysValid)
      rebuild();
    else
      nb_.build(s_.x, s_.y, s_.species, {scene_.box.length_x, scene_.box.length_y, &radius_vec_}, 0.0);
    predict_all();
  }

  void restore_rng(const std::vector<unsigned char>& bytes) { rng_.restore(bytes); }

  void run_until(double t_end, Observer& observer) override {
    observer_ = &observer;
    view_stale_ = true;  // also if the run ends in a collapse error
    emit_frames(window_start(), true);
    while (window_start() < t_end) {
      if constexpr (kFreeFlight) {
        process_free_flight_window();
        ++k_;
        ++obs_.windows;
        emit_frames(window_start(), true);
      } else {
        const std::uint64_t events_before = obs_.events;
        process_window();
        k_ += span_;
        last_span_ = span_;
        if (adaptive_) adapt_span(obs_.events - events_before);
        sweep();
        emit_frames(window_start(), true);
        predict_all();
      }
    }
    observer_ = nullptr;
    view_stale_ = true;
  }

  double time() const override { return window_start(); }
  double update_window() const override { return h_; }
  double window_length() const override { return static_cast<double>(span_) * h_; }
  const ParticleState& state() const override {
    if (view_stale_) refresh_view();
    view_stale_ = false;
    return s_;
  }
  const Observables& observables() const override { return obs_; }
  const Scene& scene() const override { return scene_; }
  Checkpoint checkpoint() const override { return {state(), k_, span_, next_frame_, obs_, rng_.save()}; }

 private:
  double window_start() const { return static_cast<double>(k_) * h_; }

  // Copies the records to s_ (frames need it in the middle of a run; state() only when the
  // records have changed since, so that a caller may index state() in a loop).
  void refresh_view() const {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const Particle& q = p_[i];
      s_.x[i] = q.x;
      s_.y[i] = q.y;
      s_.vx[i] = q.vx;
      s_.vy[i] = q.vy;
      s_.t_pos[i] = q.t_pos;
      s_.t_vel[i] = q.t_vel;
      s_.t_coll[i] = q.t_coll;
      s_.counter[i] = q.counter;
    }
  }
  double window_end() const { return static_cast<double>(k_ + span_) * h_; }

  // After each window of a scene without Langevin forces: the next one spans twice or half as
  // many update intervals (kFewestEventsPerParticle and the others above), never past the
  // scene's end. Velocities change only at collisions, so those now are those at the next
  // window start, and a run resumed there decides the same.
  void adapt_span(std::uint64_t window_events) {
    const double n = static_cast<double>(p_.size());
    double speed2 = 0;
    for (const Particle& q : p_) speed2 += q.vx * q.vx + q.vy * q.vy;
    const double flight = std::sqrt(speed2 / n) * window_length();
    const double per_particle = static_cast<double>(window_events) / n;
    if ((per_particle > kMostEventsPerParticle || flight > smallest_radius_) && span_ > 1)
      span_ /= 2;
    else if (per_particle < kFewestEventsPerParticle && 2 * flight <= smallest_radius_ && span_ < kLongestSpan)
      span_ *= 2;
    while (span_ > 1 && static_cast<double>(k_ + span_) * h_ > scene_.timing.duration * (1 + 1e-12)) span_ /= 2;
  }

  // ---- one update window: steps (2)-(7) ----
  void process_window() {
    run_window_events(BothCurrent{&p_});  // stale events are dropped
    queue_.clear();
  }

  // Pops the events before the window's end and runs those for which runs(e) holds (it does the
  // loop's own bookkeeping for the others); frames are recorded on the way.
  template <class Runs>
  void run_window_events(Runs&& runs) {
    const double t_end = window_end();
    const std::uint64_t limit = window_event_limit(), watch_from = collapse_watch_from();
    std::uint64_t window_events = 0;
    while (!queue_.empty()) {
      const Event e = queue_.top();
      if (e.time >= t_end) break;
      queue_.pop();
      if (!runs(e)) continue;
      emit_frames(e.time, true);
      // Halfway to the limit the counters are noted, so that a collapse can name the particles
      // busiest since: a copy at every window start would cost a pass over the state.
      if (++window_events == watch_from) counter_at_watch_ = counters();
      if (window_events > limit) throw collapse_error(e.time, window_events);
      // In free flight either of the two may have predicted a pair: each runs in one order.
      if (e.is_wall())
        process_wall(e);
      else
        process_pair(std::min(e.i, e.j), std::max(e.i, e.j), e.time);
    }
    emit_frames(t_end, false);
  }

  // ---- step (8): bring every particle to the window start and update the stale ones ----
  void sweep() {
    const double t = window_start();
    const double t_prev = static_cast<double>(k_ - last_span_) * h_;
    const double dt = t - t_prev;
    const bool exact = scene_.timing.velocity_update == VelocityUpdate::kExact;
    // The responses remembered at the previous window start are those at t_prev.
    const auto response_from = response_at_window_start_;
    remember_response_at_window_start();
    // The drive and the decay depend only on species and window: computed once here.
    struct AxisWindow {
      double response_from, response_to, decay, noise_sd, tray_from;
      bool noisy;
    };
    std::array<std::array<AxisWindow, 2>, kSpeciesCount> w{};
    for (int sp = 0; sp < kSpeciesCount; ++sp)
      for (int a = 0; a < 2; ++a) {
        const AxisLangevin& L = axis_[sp][a];
        const ExactFactors x = exact_factors(L, dt);
        w[sp][a] = {response_from[sp][a], response_at_window_start_[sp][a], x.decay,
                    x.noise_sd,           tray_velocity(L, t_prev),         L.noise_over_mass > 0};
      }
    // Due: not updated since the start of the species' last update interval (t_prev itself for
    // one window, the same expression, so the same bits).
    std::array<double, kSpeciesCount> due{};
    for (int sp = 0; sp < kSpeciesCount; ++sp)
      due[sp] = static_cast<double>(k_ - last_span_ * update_windows_[sp]) * h_;
    const std::size_t n = p_.size();
    for (std::size_t i = 0; i < n; ++i) {
      p_[i].x += p_[i].vx * (t - p_[i].t_pos);
      p_[i].y += p_[i].vy * (t - p_[i].t_pos);
      p_[i].t_pos = t;
      const int sp = p_[i].species;
      if (active_[sp] && p_[i].t_vel <= due[sp]) {
        if (p_[i].t_vel == t_prev) {
          double* v[2] = {&p_[i].vx, &p_[i].vy};
          for (int a = 0; a < 2; ++a) {
            const AxisWindow& aw = w[sp][a];
            const double xi = aw.noisy ? rng_.gaussian() : 0.0;
            *v[a] = exact ? exact_update(*v[a], aw.response_from, aw.response_to, aw.decay, aw.noise_sd, xi)
                          : first_order_update(axis_[sp][a], *v[a], aw.tray_from, dt, xi);
          }
          p_[i].t_vel = t;
        } else {
          update_velocity(i, t);
        }
      }
    }
    ++obs_.windows;
    const std::size_t leaving = gather_leaving_shells();
    for (std::size_t k = 0; k < leaving; ++k) recentre(leaving_[k]);
  }

  // Gathers into leaving_, in order, the particles whose flight to the window end leaves their
  // shell, and returns their number: a pass of its own after the sweep's updates, short and
  // without a branch (the slot is always written and kept if the particle leaves), instead of a
  // test at the end of each update.
  std::size_t gather_leaving_shells() {
    const std::size_t n = p_.size();
    if (leaving_.size() < n) leaving_.resize(n);
    std::size_t leaving = 0;
    for (std::size_t i = 0; i < n; ++i) {
      leaving_[leaving] = static_cast<std::uint32_t>(i);
      leaving += static_cast<std::size_t>(leaves_shell(i));
    }
    return leaving;
  }

  // Most particles were last updated at the window start: the collisions' Langevin updates
  // reuse the drive's response there instead of a sin and cos each.
  void remember_response_at_window_start() {
    window_phase_ = phase_of(omega_, window_start());
    for (int sp = 0; sp < kSpeciesCount; ++sp)
      for (int a = 0; a < 2; ++a) response_at_window_start_[sp][a] = periodic_response(gain_[sp][a], window_phase_);
  }

  // Langevin update of one particle from its last update to time t, both components.
  void update_velocity(std::size_t i, double t) {
    const int sp = p_[i].species;
    const double dt = t - p_[i].t_vel;
    if (!active_[sp] || dt <= 0.0) return;
    const double t_from = p_[i].t_vel;
    const bool exact = scene_.timing.velocity_update == VelocityUpdate::kExact;
    // Both sides of each conditional are lvalues, so that it names the memo itself: with a
    // temporary on one side it copied the memo, and the copy's wide loads of the memo's fresh
    // narrow stores stalled on store forwarding (13 % of this function in perf).
    static constexpr IntervalFactors kNoFactors{};
    static constexpr std::array<double, 2> kNoResponse{};
    const IntervalFactors& f = exact ? interval_factors(sp, dt) : kNoFactors;
    const std::array<double, 2>& response_to = exact ? responses_at(t)[sp] : kNoResponse;
    // The response at t_from: remembered at the window start, else from the phase there (one
    // phase for both components).
    std::array<double, 2> response_from = response_at_window_start_[sp];
    if (exact && t_from != window_start()) {
      const Phase phase_from = phase_near_window_start(t_from);
      for (int a = 0; a < 2; ++a) response_from[a] = periodic_response(gain_[sp][a], phase_from);
    }
    double* v[2] = {&p_[i].vx, &p_[i].vy};
    for (int a = 0; a < 2; ++a) {
      const AxisLangevin& L = axis_[sp][a];
      const double xi = L.noise_over_mass > 0 ? rng_.gaussian() : 0.0;
      if (exact)
        *v[a] = exact_update(*v[a], response_from[a], response_to[a], f.decay[a], f.noise_sd[a], xi);
      else
        *v[a] = first_order_update(L, *v[a], tray_velocity(L, t_from), dt, xi);
    }
    p_[i].t_vel = t;
  }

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
  const Phase& phase_at(double t) {
    if (t != phase_memo_time_) {
      phase_memo_ = phase_near_window_start(t);
      phase_memo_time_ = t;
    }
    return phase_memo_;
  }

  // Every time the loop asks about lies within a window or two of the window start, so the
  // drive's phase there is turned by a small angle (series) instead of taking sin and cos of
  // the large omega t.
  Phase phase_near_window_start(double t) const { return phase_after(window_phase_, omega_ * (t - window_start())); }

  GRANSEG_ALWAYS_INLINE void drift(std::size_t i, double t) {
    p_[i].x += p_[i].vx * (t - p_[i].t_pos);
    p_[i].y += p_[i].vy * (t - p_[i].t_pos);
    p_[i].t_pos = t;
  }

  bool tc_applies(std::size_t i, double t) const {
    return scene_.timing.tc_model && t - p_[i].t_coll < scene_.timing.t_icolmin;
  }

  // ---- steps (3)-(5) for a pair ----
  void process_pair(std::uint32_t i, std::uint32_t j, double t) {
    drift(i, t);
    drift(j, t);
    if constexpr (!kFreeFlight) {  // in free flight no force acts between collisions
      update_velocity(i, t);
      update_velocity(j, t);
    }
    const Vec2 dr(p_[i].x - p_[j].x, p_[i].y - p_[j].y);
    const Vec2 dv(p_[i].vx - p_[j].vx, p_[i].vy - p_[j].vy);
    bool collided = false;
    if (dr.dot(dv) < 0.0) {  // note [17]: after the update they may no longer approach
      const int si = p_[i].species, sj = p_[j].species;
      const double r = (tc_applies(i, t) || tc_applies(j, t)) ? 1.0 : scene_.restitution.pair(si, sj);
      const PairImpulse imp = collide_pair(dr, dv, mass_[si], mass_[sj], r);
      p_[i].vx += imp.dv_i.x();
      p_[i].vy += imp.dv_i.y();
      p_[j].vx += imp.dv_j.x();
      p_[j].vy += imp.dv_j.y();
      obs_.virial += dr.norm() * imp.normal_impulse;
      p_[i].t_coll = p_[j].t_coll = t;
      ++obs_.collisions[si != sj ? kCP : (si == kC ? kCC : kPP)];
      collided = true;
    }
    ++p_[i].counter;
    ++p_[j].counter;
    ++obs_.events;
    if constexpr (kFreeFlight) {
      schedule_next(i);
      schedule_next(j);
      return;
    }
    // Every other particle still flies within its shell to the window end, so the events already
    // queued stay complete; only i and j, re-predicted next, may need new shells.
    if (leaves_shell(i)) recentre(i);
    if (leaves_shell(j)) recentre(j);
    repredict(i, collided ? j : kNoPartner);
    repredict(j, collided ? i : kNoPartner);
  }

  // ---- steps (3)-(5) for a wall ----
  void process_wall(const Event& e) {
    const std::uint32_t i = e.i;
    const int wall = e.wall();
    const double t = e.time;
    drift(i, t);
    if constexpr (!kFreeFlight) update_velocity(i, t);
    double& u = wall <= kRightWall ? p_[i].vx : p_[i].vy;
    const bool upper = wall == kRightWall || wall == kTopWall;
    if (upper ? u > 0.0 : u < 0.0) {
      const int sp = p_[i].species;
      const double r = tc_applies(i, t) ? 1.0 : scene_.restitution.wall(sp);
      const double sin_wt = end_wall_moves(wall, end_amplitude_) ? phase_at(t).sin : 0.0;
      const double u_new = bounce_off_wall(u, wall_velocity_at_phase(wall, omega_, end_amplitude_, sin_wt), r);
      obs_.wall_impulse[wall] += mass_[sp] * std::abs(u_new - u);
      u = u_new;
      p_[i].t_coll = t;
      ++obs_.collisions[sp == kC ? kCW : kPW];
    }
    ++p_[i].counter;
    ++obs_.events;
    if constexpr (kFreeFlight) {
      schedule_next(i);
      return;
    }
    if (leaves_shell(i)) recentre(i);
    repredict(i, kNoPartner);
  }

  // ---- prediction (steps 1 and 6), limited to the current window ----
  // Contact time of i < j if before t_end, else kNever: a pure function of both states.
  GRANSEG_ALWAYS_INLINE double predict_pair(std::uint32_t i, std::uint32_t j, double t_end) const {
    const Relative r = relative(i, j);
    return r.t_ref + time_to_contact_within(r.dr, r.dv, r.contact, t_end - r.t_ref);
  }

  // Separation and relative velocity of i and j at the later of their two clocks.
  struct Relative {
    Vec2 dr, dv;
    double t_ref, contact;
  };
  GRANSEG_ALWAYS_INLINE Relative relative(std::uint32_t i, std::uint32_t j) const {
    const double t_ref = larger(p_[i].t_pos, p_[j].t_pos);
    const double di = t_ref - p_[i].t_pos, dj = t_ref - p_[j].t_pos;
    return {
        Vec2(p_[i].x + p_[i].vx * di - (p_[j].x + p_[j].vx * dj), p_[i].y + p_[i].vy * di - (p_[j].y + p_[j].vy * dj)),
        Vec2(p_[i].vx - p_[j].vx, p_[i].vy - p_[j].vy), t_ref, radius_[p_[i].species] + radius_[p_[j].species]};
  }

  // time_to_contact_within's two cheap rejections, with the same arithmetic, so that a pair
  // it rejects here predict_pair would reject too.
  GRANSEG_ALWAYS_INLINE static bool may_touch_within(const Vec2& dr, const Vec2& dv, double contact, double horizon) {
    const double b = dr.dot(dv), c = dr.squaredNorm() - contact * contact;
    return (b < 0.0) & !(c > -2.0 * b * horizon);
  }

  // Gathers into candidate_ the j for which keep(j) holds, without a branch: the slot is always
  // written and kept only if it passes. Returns their number.
  template <class Range, class Keep>
  std::uint32_t gather_candidates(Range&& for_each, Keep&& keep) {
    if (candidate_.size() < nb_.row_capacity()) candidate_.resize(nb_.row_capacity());
    std::uint32_t candidates = 0;
    for_each([&](std::uint32_t j) {
      candidate_[candidates] = j;
      candidates += static_cast<std::uint32_t>(keep(j));
    });
    return candidates;
  }

  // Gathers into candidate_ i's listed partners other than skip that pass the cheap rejections
  // against `bound`, and returns their number: eight at a time where the CPU allows
  // (vector_scan.hpp), else one by one; the same partners in the same order either way.
  std::uint32_t scan_approaching(std::uint32_t i, double bound, std::uint32_t skip) {
#if defined(GRANSEG_VECTOR_SCAN)
    if constexpr (std::is_same_v<Neighbours, ShellLists>) {
      if (vector_scan_) {
        if (candidate_.size() < nb_.row_capacity()) candidate_.resize(nb_.row_capacity());
        return scan_approaching_avx512(p_.data(), nb_.row(i), nb_.row_size(i), p_[i], radius_, bound, skip,
                                       candidate_.data());
      }
    }
#endif
    return gather_candidates([&](auto&& f) { nb_.for_each_neighbour(i, f); },
                             [&](std::uint32_t j) {
                               const Relative r = relative(i, j);
                               return (j != skip) & may_touch_within(r.dr, r.dv, r.contact, bound - r.t_ref);
                             });
  }

  void push_pair(std::uint32_t a, std::uint32_t b, double t_end) {
    if (a > b) std::swap(a, b);
    const double t = predict_pair(a, b, t_end);
    if (t < t_end) queue_.push({t, a, b, p_[a].counter, p_[b].counter});
  }

  void push_wall(std::uint32_t i, double t_end) {
    int wall = 0;
    const double t = wall_contact_time(i, &wall);
    if (!(t < t_end)) return;
    queue_.push({t, i, kWallPartner + static_cast<std::uint32_t>(wall), p_[i].counter, 0});
  }

  // When i next reaches a wall, and which (kNever if it rests).
  double wall_contact_time(std::uint32_t i, int* wall) const {
    const double radius = radius_[p_[i].species];
    int upper_x = 0, upper_y = 0;
    const double tx = time_to_wall(p_[i].x, p_[i].vx, radius, scene_.box.length_x, &upper_x);
    const double ty = time_to_wall(p_[i].y, p_[i].vy, radius, scene_.box.length_y, &upper_y);
    const bool along_x = tx <= ty;
    *wall = along_x ? (upper_x ? kRightWall : kLeftWall) : (upper_y ? kTopWall : kBottomWall);
    return p_[i].t_pos + (along_x ? tx : ty);
  }

  // The reference path predicts plainly; the fast path's shortcuts are checked against it.
  void predict_all() {
    if constexpr (Neighbours::kAlwaysValid) {
      const double t_end = window_end();
      nb_.for_each_pair([&](std::uint32_t i, std::uint32_t j) { push_pair(i, j, t_end); });
      for (std::uint32_t i = 0; i < p_.size(); ++i) push_wall(i, t_end);
    } else {
      predict_all_at_window_start();
    }
  }

  // Every particle sits at the window start, so pairs need no drift to a common time, and the
  // horizon t_end - t0 is exact. A pair fails one cheap rejection or the other in no predictable
  // order and only a few pass both, so the survivors are gathered without a branch first.
  void predict_all_at_window_start() {
    const double t0 = window_start(), t_end = window_end(), horizon = t_end - t0;
    const std::uint32_t n = static_cast<std::uint32_t>(p_.size());
    // Three passes, each a short loop: the pairs that pass the cheap rejections, their exact
    // prediction, the walls. The queue orders events totally, so the order of pushes is free.
    std::size_t pairs = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (pair_i_.size() < pairs + nb_.row_capacity()) {
        pair_i_.resize(2 * (pairs + nb_.row_capacity()));
        pair_j_.resize(pair_i_.size());
      }
      const Vec2 ri(p_[i].x, p_[i].y), vi(p_[i].vx, p_[i].vy);
      const double radius_i = radius_[p_[i].species];
      nb_.for_each_upper_neighbour(i, [&](std::uint32_t j) {
        pair_i_[pairs] = i;
        pair_j_[pairs] = j;
        pairs += static_cast<std::size_t>(may_touch_within(ri - Vec2(p_[j].x, p_[j].y), vi - Vec2(p_[j].vx, p_[j].vy),
                                                           radius_i + radius_[p_[j].species], horizon));
      });
    }
    for (std::size_t k = 0; k < pairs; ++k) {
      const std::uint32_t i = pair_i_[k], j = pair_j_[k];
      const Vec2 dr = Vec2(p_[i].x, p_[i].y) - Vec2(p_[j].x, p_[j].y),
                 dv = Vec2(p_[i].vx, p_[i].vy) - Vec2(p_[j].vx, p_[j].vy);
      const double t = t0 + time_to_contact_within(dr, dv, radius_[p_[i].species] + radius_[p_[j].species], horizon);
      if (t < t_end) queue_.push({t, i, j, p_[i].counter, p_[j].counter});
    }
    for (std::uint32_t i = 0; i < n; ++i)
      if (may_reach_wall(i, horizon)) push_wall(i, t_end);
  }

  // False only if i cannot reach a wall within the horizon. The 1e-9 keeps it a necessary
  // condition whatever the rounding of push_wall's divisions.
  bool may_reach_wall(std::uint32_t i, double horizon) const {
    // Most particles' shells lie clear of the walls, and the flight to the horizon stays inside.
    if constexpr (!Neighbours::kAlwaysValid)
      if (!nb_.shell_near_wall(i)) return false;
    const double radius = radius_[p_[i].species];
    const double reach_x = std::abs(p_[i].vx) * horizon * (1 + 1e-9),
                 reach_y = std::abs(p_[i].vy) * horizon * (1 + 1e-9);
    // One test of the nearer wall per axis instead of four short-circuit branches.
    const double gap_x = std::min(p_[i].x, scene_.box.length_x - p_[i].x) - radius;
    const double gap_y = std::min(p_[i].y, scene_.box.length_y - p_[i].y) - radius;
    return (gap_x <= reach_x) | (gap_y <= reach_y);
  }

  void repredict(std::uint32_t i, std::uint32_t skip) {
    const double t_end = window_end();
    if constexpr (Neighbours::kAlwaysValid) {
      nb_.for_each_neighbour(i, [&](std::uint32_t j) {
        if (j != skip) push_pair(i, j, t_end);
      });
    } else {
      const std::uint32_t candidates = scan_approaching(i, t_end, skip);
      for (std::uint32_t k = 0; k < candidates; ++k) push_pair(i, candidate_[k], t_end);
    }
    // The reference path predicts plainly, so that the tests check the shortcut against it.
    if (Neighbours::kAlwaysValid || may_reach_wall(i, t_end - p_[i].t_pos)) push_wall(i, t_end);
  }

  // ---- free flight: one pending event per particle ----
  // The shells start around every particle's position now (each at its own clock), and every
  // particle gets its first event.
  void start_free_flight() {
    if constexpr (std::is_same_v<Queue, FreeFlightQueue>)
      queue_ = Queue(h_ / kCalendarDaysPerWindow, StillCurrent{&p_});
    const std::size_t n = p_.size();
    centre_x_.resize(n);
    centre_y_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      free_flight_shell_centre(i, window_start(), shell_base_, &centre_x_[i], &centre_y_[i]);
    nb_.build(centre_x_, centre_y_, s_.species, {scene_.box.length_x, scene_.box.length_y, &radius_vec_}, shell_base_);
    for (std::uint32_t i = 0; i < n; ++i) schedule_next(i);
  }

  // Runs the events before the window's end. Velocities change only at collisions, so a
  // particle's prediction holds until it or its partner collides: an event whose partner has
  // collided since is predicted again for its particle instead of run, and a shell exit moves
  // the shell and predicts again (the flight goes on unchanged, so no one else is affected).
  void process_free_flight_window() {
    run_window_events([&](const Event& e) {
      if (!StillCurrent{&p_}(e)) return false;  // its particle has a newer event
      if (e.is_shell_exit()) {
        move_shell(e.i, e.time);
        schedule_next(e.i);
        return false;
      }
      if (e.is_pair() && p_[e.j].counter != e.cj) {
        schedule_next(e.i);
        return false;
      }
      return true;
    });
  }

  // Queues i's earliest event: the first of its shell exit, its wall contact and its contacts
  // with the particles listed for it (equal times: the smaller partner code, so contacts first).
  void schedule_next(std::uint32_t i) {
    Event next{kNever, i, kShellExitPartner, p_[i].counter, 0};
    auto consider = [&](double t, std::uint32_t partner) {
      if (t < next.time || (t == next.time && partner < next.j)) {
        next.time = t;
        next.j = partner;
      }
    };
    if constexpr (!Neighbours::kAlwaysValid)
      next.time = p_[i].t_pos + nb_.time_to_leave(i, p_[i].x, p_[i].y, p_[i].vx, p_[i].vy);
    if (may_reach_wall(i, next.time - p_[i].t_pos)) {
      int wall = 0;
      const double t_wall = wall_contact_time(i, &wall);
      consider(t_wall, kWallPartner + static_cast<std::uint32_t>(wall));
    }
    // A contact time is the same to the bit whichever of the two is i (the separation and the
    // relative velocity only change sign), and a contact after the best event so far cannot win.
    // Most partners fail one cheap rejection or the other in no predictable order (a branch on
    // each was a quarter of the run's mispredictions), so those that pass against the best time
    // before any contact are gathered without a branch first: a pair rejected against that time
    // is rejected against any earlier one, so the survivors give the same event.
    const std::uint32_t candidates = scan_approaching(i, next.time, kNoPartner);
    for (std::uint32_t k = 0; k < candidates; ++k) {
      const std::uint32_t j = candidate_[k];
      const Relative r = relative(i, j);
      consider(r.t_ref + time_to_contact_within(r.dr, r.dv, r.contact, next.time - r.t_ref), j);
    }
    if (next.time == kNever) return;  // at rest with no one approaching: a partner's event will come
    if (next.is_pair()) next.cj = p_[next.j].counter;
    queue_.push(next);
  }

  // The shell goes ahead of i along its flight, so that i crosses most of it before leaving.
  void free_flight_shell_centre(std::size_t i, double t, double shell, double* cx, double* cy) const {
    const double dt = t - p_[i].t_pos;
    const double speed = std::sqrt(p_[i].vx * p_[i].vx + p_[i].vy * p_[i].vy);  // hypot is a libm call
    const double along = speed > 0 ? kShellLead * shell / speed : 0.0;
    *cx = p_[i].x + p_[i].vx * (dt + along);
    *cy = p_[i].y + p_[i].vy * (dt + along);
  }

  void move_shell(std::uint32_t i, double t) {
    if constexpr (!Neighbours::kAlwaysValid) {
      double cx, cy;
      free_flight_shell_centre(i, t, nb_.shell(), &cx, &cy);
      nb_.recentre(i, cx, cy);
      ++obs_.rebuilds;
    }
  }

  // ---- neighbour list upkeep ----
  // Would particle i, flying straight to the window end, leave its shell? Its distance from the
  // centre is convex along the flight and it is inside now, so the end point decides.
  GRANSEG_ALWAYS_INLINE bool leaves_shell(std::size_t i) const {
    if constexpr (Neighbours::kAlwaysValid)
      return false;
    else {
      const double dt = window_end() - p_[i].t_pos;
      return nb_.outside_shell(static_cast<std::uint32_t>(i), p_[i].x + p_[i].vx * dt, p_[i].y + p_[i].vy * dt);
    }
  }

  // Where i's new shell goes: ahead of i along its flight, so that a particle flying on enters
  // at the back and its shell lasts up to twice as long. The centre must keep both the present
  // position and the one at the window end inside: lead in [flight - shell, shell] (with 1 %
  // to spare). False if the flight to the window end is longer than the shell's diameter.
  bool shell_centre(std::size_t i, double shell, double* cx, double* cy) const {
    const double speed = std::sqrt(p_[i].vx * p_[i].vx + p_[i].vy * p_[i].vy);  // hypot is a libm call
    const double flight = speed * (window_end() - p_[i].t_pos);
    if (flight - 0.99 * shell > 0.99 * shell) return false;
    const double lead = std::clamp(kShellLead * shell, flight - 0.99 * shell, 0.99 * shell);
    const double along = speed > 0 ? lead / speed : 0.0;
    *cx = p_[i].x + p_[i].vx * along;
    *cy = p_[i].y + p_[i].vy * along;
    return true;
  }

  void recentre(std::uint32_t i) {
    if constexpr (!Neighbours::kAlwaysValid) {
      double cx, cy;
      if (shell_centre(i, nb_.shell(), &cx, &cy))
        nb_.recentre(i, cx, cy);
      else
        rebuild();
      ++obs_.rebuilds;
    }
  }

  // All shells anew, each particle as stored (t_pos may differ between particles); the shell
  // widens if the longest flight to the window end needs it.
  void rebuild() {
    const std::size_t n = p_.size();
    double flight2 = 0;
    for (std::size_t i = 0; i < n; ++i)
      flight2 = std::max(flight2, (p_[i].vx * p_[i].vx + p_[i].vy * p_[i].vy) * (window_end() - p_[i].t_pos) *
                                      (window_end() - p_[i].t_pos));
    // 0.75: every flight then stays below the 1.98 shells that shell_centre can place.
    const double shell = std::max(shell_base_, 0.75 * std::sqrt(flight2));
    centre_x_.resize(n);
    centre_y_.resize(n);
    for (std::size_t i = 0; i < n; ++i) shell_centre(i, shell, &centre_x_[i], &centre_y_[i]);
    nb_.build(centre_x_, centre_y_, s_.species, {scene_.box.length_x, scene_.box.length_y, &radius_vec_}, shell);
  }

  // ---- data taking (steps 9-10) ----
  void emit_frames(double limit, bool inclusive) {
    const double dt = scene_.timing.t_takedata;
    const double last = scene_.timing.duration * (1.0 + 1e-12);
    for (;;) {
      const double t_frame = static_cast<double>(next_frame_) * dt;
      if (t_frame > last || (inclusive ? t_frame > limit : t_frame >= limit)) return;
      record_frame(t_frame);
      ++next_frame_;
    }
  }

  void record_frame(double t) {
    const std::size_t n = p_.size();
    frame_x_.resize(n);
    frame_y_.resize(n);
    Frame f;
    f.time = t;
    f.index = next_frame_;
    for (std::size_t i = 0; i < n; ++i) {
      frame_x_[i] = p_[i].x + p_[i].vx * (t - p_[i].t_pos);
      frame_y_[i] = p_[i].y + p_[i].vy * (t - p_[i].t_pos);
      const int sp = p_[i].species;
      f.kinetic_energy[sp][0] += 0.5 * mass_[sp] * p_[i].vx * p_[i].vx;
      f.kinetic_energy[sp][1] += 0.5 * mass_[sp] * p_[i].vy * p_[i].vy;
      ++f.count[sp];
    }
    f.interval = t - obs_.since;
    const double lx = scene_.box.length_x, ly = scene_.box.length_y;
    if (f.interval > 0) {
      double kinetic = 0;
      for (const auto& ke : f.kinetic_energy) kinetic += ke[0] + ke[1];
      // 2D virial theorem: P A = sum(m v^2)/2 + sum(r_ij . J_i)/(2 t) with the kinetic term
      // taken at the frame and the collision sum over the interval.
      f.virial_pressure = (kinetic + 0.5 * obs_.virial / f.interval) / (lx * ly);
      // Wall pressure: momentum flux per unit of the length that disk centres can reach.
      const double r_mean = 0.5 * (radius_[0] + radius_[1]);
      const double lengths[4] = {ly - 2 * r_mean, ly - 2 * r_mean, lx - 2 * r_mean, lx - 2 * r_mean};
      for (int w = 0; w < 4; ++w) f.wall_pressure[w] = obs_.wall_impulse[w] / (f.interval * lengths[w]);
    }
    refresh_view();
    f.x = &frame_x_;
    f.y = &frame_y_;
    f.vx = &s_.vx;
    f.vy = &s_.vy;
    f.species = &s_.species;
    f.totals = &obs_;
    observer_->on_frame(f);
    obs_.virial = 0;
    obs_.wall_impulse = {};
    obs_.since = t;
  }

  // The most events the current window may hold before it counts as a collapse, and when the
  // counters are noted on the way there.
  std::uint64_t window_event_limit() const { return max_window_events_ * static_cast<std::uint64_t>(span_); }
  std::uint64_t collapse_watch_from() const { return window_event_limit() / 2; }
  std::vector<std::uint32_t> counters() const {
    std::vector<std::uint32_t> c(p_.size());
    for (std::size_t i = 0; i < p_.size(); ++i) c[i] = p_[i].counter;
    return c;
  }

  CollapseError collapse_error(double t, std::uint64_t events) const {
    std::vector<std::uint32_t> order(p_.size());
    std::iota(order.begin(), order.end(), 0u);
    auto busy = [&](std::uint32_t i) { return p_[i].counter - counter_at_watch_[i]; };
    const std::size_t shown = std::min<std::size_t>(5, order.size());
    std::partial_sort(order.begin(), order.begin() + shown, order.end(),
                      [&](auto a, auto b) { return busy(a) > busy(b); });
    std::ostringstream msg;
    msg.precision(10);
    msg << "inelastic collapse: simulated time stopped advancing at t = " << t << " s (" << events
        << " events inside one update window of " << h_ << " s; limit "
        << "timing.max_events_per_particle_per_window = " << scene_.timing.max_events_per_particle_per_window
        << " per particle). Most active particles:";
    for (std::size_t k = 0; k < shown; ++k)
      msg << " #" << order[k] << " (" << species_name(p_[order[k]].species) << ", in " << busy(order[k])
          << " of the window's last " << events - collapse_watch_from() << " events, at x = " << p_[order[k]].x
          << " m, y = " << p_[order[k]].y << " m)";
    msg << ". Enable the TC model (timing.tc_model = true) or raise restitution.";
    return CollapseError(msg.str());
  }

  Scene scene_;
  // The state in the interface's layout: as given at the start, then brought up to date from
  // p_ whenever someone asks for it (frames, checkpoints, state()). Its species never change,
  // and the neighbour lists read them from here.
  mutable ParticleState s_;
  mutable bool view_stale_ = true;
  Particles p_;
  bool vector_scan_ = false;  // scan_approaching uses AVX-512
  RandomStream rng_;
  Neighbours nb_;
  Queue queue_;
  std::array<double, kSpeciesCount> radius_{}, mass_{};
  std::vector<double> radius_vec_;
  std::array<std::array<AxisLangevin, 2>, kSpeciesCount> axis_{};
  std::array<std::array<ResponseGain, 2>, kSpeciesCount> gain_{};
  std::array<bool, kSpeciesCount> active_{};
  std::array<std::array<double, 2>, kSpeciesCount> response_at_window_start_{};
  struct Memo {
    double dt = NAN;
    IntervalFactors factors;
  };
  std::array<Memo, kSpeciesCount> factors_memo_{};
  double response_memo_time_ = NAN, phase_memo_time_ = NAN;
  Phase phase_memo_{0, 1}, window_phase_{0, 1};
  std::array<std::array<double, 2>, kSpeciesCount> response_memo_{};
  bool driven_ = false;  // some component feels the tray (else no phase is ever needed)
  double h_ = 0, omega_ = 0, end_amplitude_ = 0;
  std::int64_t k_ = 0, next_frame_ = 0;
  // Adaptive windows: the current window spans span_ update intervals, the last one last_span_.
  bool adaptive_ = false;
  std::int64_t span_ = 1, last_span_ = 1;
  std::array<std::int64_t, kSpeciesCount> update_windows_{1, 1};  // windows between a species' updates
  double smallest_radius_ = 0;                                    // of the species present, m
  Observables obs_;
  double shell_base_ = 0;
  std::uint64_t max_window_events_ = 0;
  std::vector<double> centre_x_, centre_y_, frame_x_, frame_y_;
  std::vector<std::uint32_t> leaving_;
  std::vector<std::uint32_t> candidate_ = std::vector<std::uint32_t>(64);
  std::vector<std::uint32_t> pair_i_, pair_j_;   // the window-start prediction's candidate pairs
  std::vector<std::uint32_t> counter_at_watch_;  // the counters halfway to the collapse limit
  Observer* observer_ = nullptr;
};

template <class Loop>
std::unique_ptr<EngineImpl> make_loop_of(const Scene& scene, ParticleState state, std::int64_t window,
                                         std::int64_t span, std::int64_t next_frame, const Observables& obs,
                                         const std::vector<unsigned char>* rng_state, const EngineOptions& options) {
  auto loop = std::make_unique<Loop>(scene, std::move(state), window, span, next_frame, obs, options);
  if (rng_state) loop->restore_rng(*rng_state);
  return loop;
}

std::unique_ptr<EngineImpl> make_loop(const Scene& scene, ParticleState state, std::int64_t window, std::int64_t span,
                                      std::int64_t next_frame, const Observables& obs,
                                      const std::vector<unsigned char>* rng_state, const EngineOptions& options) {
  validate_scene(scene);
  if (state.size() != static_cast<std::size_t>(scene.particle_count()))
    throw std::invalid_argument("engine: the state holds " + std::to_string(state.size()) +
                                " particles but the scene asks for " + std::to_string(scene.particle_count()));
  const bool free_flight =
      in_free_flight(scene) && options.force_free_loop == EngineOptions::ForceFreeLoop::kFreeFlight;
  auto* make = free_flight ? (options.reference_path ? &make_loop_of<EventLoop<AllPairs, SortedListQueue, true>>
                                                     : &make_loop_of<EventLoop<ShellLists, FreeFlightQueue, true>>)
                           : (options.reference_path ? &make_loop_of<EventLoop<AllPairs, SortedListQueue, false>>
                                                     : &make_loop_of<EventLoop<ShellLists, WindowQueue, false>>);
  return make(scene, std::move(state), window, span, next_frame, obs, rng_state, options);
}

}  // namespace engine_detail

using engine_detail::make_loop;

bool is_force_free(const Scene& scene) { return engine_detail::in_free_flight(scene); }

bool vector_scan_available() {
#if defined(GRANSEG_VECTOR_SCAN) && (defined(__x86_64__) || defined(_M_X64))
  static const bool available = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return available;
#else
  return false;
#endif
}

Engine::Engine(const Scene& scene, ParticleState initial, EngineOptions options) {
  initial.t_pos.assign(initial.size(), 0.0);
  initial.t_vel.assign(initial.size(), 0.0);
  initial.t_coll.assign(initial.size(), -1e300);
  initial.counter.assign(initial.size(), 0);
  impl_ = make_loop(scene, std::move(initial), 0, 1, 0, Observables{}, nullptr, options);
}

Engine::Engine(const Scene& scene, const Checkpoint& cp, EngineOptions options)
    : impl_(make_loop(scene, cp.state, cp.window, cp.window_span, cp.next_frame, cp.observables, &cp.rng_state,
                      options)) {}

Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

void Engine::run_until(double t_end, Observer& observer) { impl_->run_until(t_end, observer); }
double Engine::time() const { return impl_->time(); }
double Engine::update_window() const { return impl_->update_window(); }
double Engine::window_length() const { return impl_->window_length(); }
const ParticleState& Engine::state() const { return impl_->state(); }
const Observables& Engine::observables() const { return impl_->observables(); }
Checkpoint Engine::checkpoint() const { return impl_->checkpoint(); }

double Engine::max_overlap() const {
  // Brute force on purpose: the checker must not share the neighbour code it checks.
  const ParticleState& s = impl_->state();
  const Scene& sc = impl_->scene();
  const double t = impl_->time();
  const std::size_t n = s.size();
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = s.x[i] + s.vx[i] * (t - s.t_pos[i]);
    y[i] = s.y[i] + s.vy[i] * (t - s.t_pos[i]);
  }
  double worst = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = sc.species[s.species[i]].radius;
    worst = std::max({worst, ri - x[i], x[i] + ri - sc.box.length_x, ri - y[i], y[i] + ri - sc.box.length_y});
    for (std::size_t j = i + 1; j < n; ++j) {
      const double rj = sc.species[s.species[j]].radius;
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      const double reach = ri + rj;
      if (std::abs(dx) > reach || std::abs(dy) > reach) continue;
      worst = std::max(worst, reach - std::sqrt(dx * dx + dy * dy));
    }
  }
  return worst;
}

}  // namespace granseg
