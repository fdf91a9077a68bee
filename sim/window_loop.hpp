// The loop of Sec. II B in update windows: predict the window's events (steps 1 and 6), run them
// in time order with their collision and Langevin rules (steps 2-5, 7), sweep at the window's
// end (step 8), take data (steps 9-10). Scenes without Langevin forces run in adaptive windows:
// the window's length follows the collision rate (adapt_span). One class template over the
// backend (backends.hpp); the prediction's members are in window_loop_prediction.hpp.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "sim/backends.hpp"
#include "sim/collapse.hpp"
#include "sim/collision.hpp"
#include "sim/engine.hpp"
#include "sim/langevin_drive.hpp"
#include "sim/pair_prediction.hpp"
#include "sim/rng.hpp"
#include "sim/shell_placement.hpp"

namespace granseg {

// What the Engine facade asks of a loop.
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

inline constexpr std::uint32_t kNoPartner = 0xFFFFFFFFu;
// Default skin (twice the shell radius) over the smallest radius; tuned in docs/performance.md.
inline constexpr double kDefaultSkinOverRadius = 0.55;
// Adaptive windows are longer than the standard scene's, and a thicker skin pays a little there
// (elastic disks at area fractions 0.2-0.6, 0.55 -> 0.9: 1.00-1.03x; docs/performance.md).
inline constexpr double kAdaptiveWindowSkinOverRadius = 0.9;
// The calendar's first day, in update windows (it adapts to the events' rate).
inline constexpr double kCalendarDaysPerWindow = 16;
// Adaptive windows: a window is halved after holding more than kMostEventsPerParticle events per
// particle or an rms flight longer than the smallest radius, and doubled after fewer than
// kFewestEventsPerParticle if the flight allows, up to kLongestSpan update intervals (elastic
// disks at area fractions 0.2-0.6; docs/performance.md).
inline constexpr double kFewestEventsPerParticle = 0.35;
inline constexpr double kMostEventsPerParticle = 1.0;
inline constexpr std::int64_t kLongestSpan = 64;

template <class Backend>
class WindowLoop final : public EngineImpl {
  using Neighbours = typename Backend::Neighbours;
  using Queue = typename Backend::Queue;

 public:
  // Continues from the checkpoint (a fresh start is one at window 0); its random stream's
  // state, if it has one, replaces the seed's.
  WindowLoop(const Scene& scene, const Checkpoint& from, const EngineOptions& options)
      : scene_(scene),
        s_(from.state),
        rng_(scene.random_stream, scene.seed),
        drive_(scene),
        k_(from.window),
        next_frame_(from.next_frame),
        obs_(from.observables) {
    if (!from.rng_state.empty()) rng_.restore(from.rng_state);
    p_.resize(s_.size());
    for (std::size_t i = 0; i < s_.size(); ++i)
      p_[i] = {s_.x[i],     s_.y[i],      s_.vx[i],      s_.vy[i],     s_.t_pos[i],
               s_.t_vel[i], s_.t_coll[i], s_.counter[i], s_.species[i]};
    vector_scan_ = options.vector_scan && vector_scan_available();
    smallest_radius_ = INFINITY;
    for (int sp = 0; sp < kSpeciesCount; ++sp) {
      radius_[sp] = scene_.species[sp].radius;
      mass_[sp] = scene_.species[sp].mass;
      if (scene_.species[sp].count > 0) smallest_radius_ = std::min(smallest_radius_, radius_[sp]);
    }
    h_ = 0.5 * scene_.timing.t_minupdate;
    adaptive_ = is_force_free(scene_) && options.force_free_loop == EngineOptions::ForceFreeLoop::kAdaptiveWindows;
    span_ = adaptive_ ? std::max<std::int64_t>(1, from.window_span) : 1;
    omega_ = scene_.tray.angular_frequency();
    end_amplitude_ = scene_.tray.end_walls_move ? scene_.tray.end_wall_amplitude : 0.0;
    const double skin_over_radius = adaptive_ ? kAdaptiveWindowSkinOverRadius : kDefaultSkinOverRadius;
    shell_base_ = 0.5 * (options.skin > 0 ? options.skin : skin_over_radius * smallest_radius_);
    max_window_events_ =
        static_cast<std::uint64_t>(scene_.timing.max_events_per_particle_per_window * static_cast<double>(p_.size())) +
        1000;
    radius_vec_.assign(radius_.begin(), radius_.end());
    // The window-start prediction wants every particle at the window start: a no-op for a fresh
    // start (t_pos = 0) or a checkpoint (taken at a window start).
    if constexpr (!Backend::kReference)
      for (ParticleRecord& q : p_) drift(q, window_start());
    drive_.start_window(window_start());
    if constexpr (!Backend::kReference) {
      queue_ = Queue(h_ / kCalendarDaysPerWindow, BothCurrent{&p_});
      rebuild();
    } else {
      nb_.build(s_.x, s_.y, s_.species, {scene_.box.length_x, scene_.box.length_y, &radius_vec_}, 0.0);
    }
    predict_all();
  }

  void run_until(double t_end, Observer& observer) override {
    observer_ = &observer;
    view_stale_ = true;  // also if the run ends in a collapse error
    emit_frames(window_start(), true);
    while (window_start() < t_end) {
      const std::uint64_t events_before = obs_.events;
      run_window_events();
      queue_.clear();
      k_ += span_;
      last_span_ = span_;
      if (adaptive_) adapt_span(obs_.events - events_before);
      sweep();
      emit_frames(window_start(), true);
      predict_all();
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
  double window_end() const { return static_cast<double>(k_ + span_) * h_; }

  // Copies the records to s_ (frames need it in the middle of a run; state() only when the
  // records have changed since, so that a caller may index state() in a loop).
  void refresh_view() const {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const ParticleRecord& q = p_[i];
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

  // After each window of a scene without Langevin forces: the next one spans twice or half as
  // many update intervals, never past the scene's end. Velocities change only at collisions, so
  // those now are those at the next window start, and a run resumed there decides the same.
  void adapt_span(std::uint64_t window_events) {
    const double n = static_cast<double>(p_.size());
    double speed2 = 0;
    for (const ParticleRecord& q : p_) speed2 += q.vx * q.vx + q.vy * q.vy;
    const double flight = std::sqrt(speed2 / n) * window_length();
    const double per_particle = static_cast<double>(window_events) / n;
    if ((per_particle > kMostEventsPerParticle || flight > smallest_radius_) && span_ > 1)
      span_ /= 2;
    else if (per_particle < kFewestEventsPerParticle && 2 * flight <= smallest_radius_ && span_ < kLongestSpan)
      span_ *= 2;
    while (span_ > 1 && static_cast<double>(k_ + span_) * h_ > scene_.timing.duration * (1 + 1e-12)) span_ /= 2;
  }

  // Steps (2)-(7): pops the events before the window's end and runs the current ones (stale
  // ones are dropped); frames are recorded on the way.
  void run_window_events() {
    const BothCurrent current{&p_};
    const double t_end = window_end();
    const std::uint64_t limit = window_event_limit(), watch_from = limit / 2;
    std::uint64_t window_events = 0;
    while (!queue_.empty()) {
      const Event e = queue_.top();
      if (e.time >= t_end) break;
      queue_.pop();
      if (!current(e)) continue;
      emit_frames(e.time, true);
      if (++window_events == watch_from) counter_at_watch_ = counters_of(p_);
      if (window_events > limit)
        throw collapse_error(p_, counter_at_watch_, e.time, window_events, watch_from, h_, scene_.timing);
      if (e.is_wall())
        process_wall(e);
      else
        process_pair(e.i, e.j, e.time);
    }
    emit_frames(t_end, false);
  }
  // The most events the current window may hold before it counts as a collapse.
  std::uint64_t window_event_limit() const { return max_window_events_ * static_cast<std::uint64_t>(span_); }

  // Step (8), then new shells for the particles whose flight to the window end would leave theirs.
  void sweep() {
    drive_.sweep(p_, k_, last_span_, h_, rng_);
    ++obs_.windows;
    const std::size_t leaving = gather_leaving_shells();
    for (std::size_t k = 0; k < leaving; ++k) recentre(leaving_[k]);
  }

  // Gathers into leaving_, in order, the particles whose flight to the window end leaves their
  // shell, and returns their number: a pass of its own after the sweep's updates, short and
  // without a branch (the slot is always written and kept if the particle leaves).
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

  bool tc_applies(std::size_t i, double t) const {
    return scene_.timing.tc_model && t - p_[i].t_coll < scene_.timing.t_icolmin;
  }

  // Steps (3)-(5) for a pair i < j.
  void process_pair(std::uint32_t i, std::uint32_t j, double t) {
    drift(p_[i], t);
    drift(p_[j], t);
    drive_.update_velocity(p_[i], t, rng_);
    drive_.update_velocity(p_[j], t, rng_);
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
    // Every other particle still flies within its shell to the window end, so the events already
    // queued stay complete; only i and j, re-predicted next, may need new shells.
    if (leaves_shell(i)) recentre(i);
    if (leaves_shell(j)) recentre(j);
    repredict(i, collided ? j : kNoPartner);
    repredict(j, collided ? i : kNoPartner);
  }

  // Steps (3)-(5) for a wall.
  void process_wall(const Event& e) {
    const std::uint32_t i = e.i;
    const int wall = e.wall();
    const double t = e.time;
    drift(p_[i], t);
    drive_.update_velocity(p_[i], t, rng_);
    double& u = wall <= kRightWall ? p_[i].vx : p_[i].vy;
    const bool upper = wall == kRightWall || wall == kTopWall;
    if (upper ? u > 0.0 : u < 0.0) {
      const int sp = p_[i].species;
      const double r = tc_applies(i, t) ? 1.0 : scene_.restitution.wall(sp);
      const double sin_wt = end_wall_moves(wall, end_amplitude_) ? drive_.phase_at(t).sin : 0.0;
      const double u_new = bounce_off_wall(u, wall_velocity_at_phase(wall, omega_, end_amplitude_, sin_wt), r);
      obs_.wall_impulse[wall] += mass_[sp] * std::abs(u_new - u);
      u = u_new;
      p_[i].t_coll = t;
      ++obs_.collisions[sp == kC ? kCW : kPW];
    }
    ++p_[i].counter;
    ++obs_.events;
    if (leaves_shell(i)) recentre(i);
    repredict(i, kNoPartner);
  }

  // ---- prediction and neighbour shells (window_loop_prediction.hpp) ----
  template <class Range, class Keep>
  std::uint32_t gather_candidates(Range&& for_each, Keep&& keep);
  std::uint32_t scan_approaching(std::uint32_t i, double bound, std::uint32_t skip);
  void push_pair(std::uint32_t a, std::uint32_t b, double t_end);
  void push_wall(std::uint32_t i, double t_end);
  void predict_all();
  void predict_all_at_window_start();
  bool may_reach_wall(std::uint32_t i, double horizon) const;
  void repredict(std::uint32_t i, std::uint32_t skip);
  GRANSEG_ALWAYS_INLINE bool leaves_shell(std::size_t i) const;
  void recentre(std::uint32_t i);
  void rebuild();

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

  // Positions drifted to t, kinetic energies, and the sums since the previous frame (which the
  // observer may turn into pressures, pressure.hpp), reset after the observer has seen them.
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

  Scene scene_;
  // The state in the interface's layout: as given at the start, then brought up to date from
  // p_ whenever someone asks for it (frames, checkpoints, state()). Its species never change,
  // and the neighbour lists read them from here.
  mutable ParticleState s_;
  mutable bool view_stale_ = true;
  Particles p_;
  bool vector_scan_ = false;  // scan_approaching uses AVX-512
  RandomStream rng_;
  LangevinDrive drive_;
  Neighbours nb_;
  Queue queue_;
  Radii radius_{};
  std::array<double, kSpeciesCount> mass_{};  // kg
  std::vector<double> radius_vec_;
  double h_ = 0, omega_ = 0, end_amplitude_ = 0;
  std::int64_t k_ = 0, next_frame_ = 0;
  // Adaptive windows: the current window spans span_ update intervals, the last one last_span_.
  bool adaptive_ = false;
  std::int64_t span_ = 1, last_span_ = 1;
  double smallest_radius_ = 0;  // of the species present, m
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

}  // namespace granseg

#include "sim/window_loop_prediction.hpp"
