// WindowLoop's prediction (steps 1 and 6, limited to the current window) and the upkeep of its
// neighbour shells. Included by window_loop.hpp only.
#pragma once
#include "sim/vector_scan.hpp"
#include "sim/window_loop.hpp"

namespace granseg {

// Gathers into candidate_ the j for which keep(j) holds, without a branch: the slot is always
// written and kept only if it passes. Returns their number.
template <class Backend>
template <class Range, class Keep>
std::uint32_t WindowLoop<Backend>::gather_candidates(Range&& for_each, Keep&& keep) {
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
template <class Backend>
std::uint32_t WindowLoop<Backend>::scan_approaching(std::uint32_t i, double bound, std::uint32_t skip) {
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
                             const Relative r = relative(p_[i], p_[j], radius_);
                             return (j != skip) & may_touch_within(r.dr, r.dv, r.contact, bound - r.t_ref);
                           });
}

template <class Backend>
void WindowLoop<Backend>::push_pair(std::uint32_t a, std::uint32_t b, double t_end) {
  if (a > b) std::swap(a, b);
  const double t = predict_contact(p_[a], p_[b], radius_, t_end);
  if (t < t_end) queue_.push({t, a, b, p_[a].counter, p_[b].counter});
}

template <class Backend>
void WindowLoop<Backend>::push_wall(std::uint32_t i, double t_end) {
  int wall = 0;
  const double t = wall_contact_time(p_[i], radius_[p_[i].species], scene_.box, &wall);
  if (!(t < t_end)) return;
  queue_.push({t, i, kWallPartner + static_cast<std::uint32_t>(wall), p_[i].counter, 0});
}

// The reference backend predicts plainly; the fast one's shortcuts are checked against it.
template <class Backend>
void WindowLoop<Backend>::predict_all() {
  if constexpr (Backend::kReference) {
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
template <class Backend>
void WindowLoop<Backend>::predict_all_at_window_start() {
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

// False only if i cannot reach a wall within the horizon. Most particles' shells lie clear of
// the walls, and the flight to the horizon stays inside.
template <class Backend>
bool WindowLoop<Backend>::may_reach_wall(std::uint32_t i, double horizon) const {
  if constexpr (!Backend::kReference)
    if (!nb_.shell_near_wall(i)) return false;
  return may_reach_wall_within(p_[i], radius_[p_[i].species], scene_.box, horizon);
}

template <class Backend>
void WindowLoop<Backend>::repredict(std::uint32_t i, std::uint32_t skip) {
  const double t_end = window_end();
  if constexpr (Backend::kReference) {
    nb_.for_each_neighbour(i, [&](std::uint32_t j) {
      if (j != skip) push_pair(i, j, t_end);
    });
    push_wall(i, t_end);  // plainly, so that the tests check the shortcut against it
  } else {
    const std::uint32_t candidates = scan_approaching(i, t_end, skip);
    for (std::uint32_t k = 0; k < candidates; ++k) push_pair(i, candidate_[k], t_end);
    if (may_reach_wall(i, t_end - p_[i].t_pos)) push_wall(i, t_end);
  }
}

// Would particle i, flying straight to the window end, leave its shell? Its distance from the
// centre is convex along the flight and it is inside now, so the end point decides.
template <class Backend>
GRANSEG_ALWAYS_INLINE bool WindowLoop<Backend>::leaves_shell(std::size_t i) const {
  if constexpr (Backend::kReference) {
    return false;
  } else {
    const double dt = window_end() - p_[i].t_pos;
    return nb_.outside_shell(static_cast<std::uint32_t>(i), p_[i].x + p_[i].vx * dt, p_[i].y + p_[i].vy * dt);
  }
}

template <class Backend>
void WindowLoop<Backend>::recentre(std::uint32_t i) {
  if constexpr (!Backend::kReference) {
    double cx, cy;
    if (shell_centre(p_[i], window_end(), nb_.shell(), &cx, &cy))
      nb_.recentre(i, cx, cy);
    else
      rebuild();
    ++obs_.rebuilds;
  }
}

// All shells anew, each particle as stored (t_pos may differ between particles); the shell
// widens if the longest flight to the window end needs it.
template <class Backend>
void WindowLoop<Backend>::rebuild() {
  const std::size_t n = p_.size();
  const double shell = shell_for_flights(p_, window_end(), shell_base_);
  centre_x_.resize(n);
  centre_y_.resize(n);
  for (std::size_t i = 0; i < n; ++i) shell_centre(p_[i], window_end(), shell, &centre_x_[i], &centre_y_[i]);
  nb_.build(centre_x_, centre_y_, s_.species, {scene_.box.length_x, scene_.box.length_y, &radius_vec_}, shell);
}

}  // namespace granseg
