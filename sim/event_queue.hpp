// Pending events. Only events before the update window's end are ever queued (all velocities
// change at the next sweep), and the queue is cleared at every sweep. Stale events are
// recognised by the particles' counters when popped (and by the calendar queue when their day
// begins).
#pragma once
#include <algorithm>
#include <cmath>

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace granseg {

inline constexpr std::uint32_t kWallPartner = 0xFFFFFFF0u;  // partner codes kWallPartner + wall

struct Event {
  double time;
  // i < j for pairs; j = kWallPartner + wall for wall contacts.
  std::uint32_t i, j;
  std::uint32_t ci, cj;  // the particles' counters when predicted
  bool is_pair() const { return j < kWallPartner; }
  bool is_wall() const { return j >= kWallPartner; }
  int wall() const { return static_cast<int>(j - kWallPartner); }
};

// Total order: time, then the particle indices, so that equal-time events run in the same
// order whatever the queue implementation.
inline bool earlier(const Event& a, const Event& b) {
  if (a.time != b.time) return a.time < b.time;
  if (a.i != b.i) return a.i < b.i;
  if (a.j != b.j) return a.j < b.j;
  if (a.ci != b.ci) return a.ci < b.ci;
  return a.cj < b.cj;
}

// The reference queue: a plainly sorted list, earliest event last.
class SortedListQueue {
 public:
  void push(const Event& e) {
    auto pos = std::upper_bound(list_.begin(), list_.end(), e, Later{});
    list_.insert(pos, e);
  }
  const Event& top() const { return list_.back(); }
  void pop() { list_.pop_back(); }
  bool empty() const { return list_.empty(); }
  void clear() { list_.clear(); }
  std::size_t size() const { return list_.size(); }
  // Adds the events for which keep(e) holds, all at once (one sort instead of an insertion each).
  template <class Range, class Keep>
  void push_all(const Range& events, Keep&& keep) {
    const std::size_t before = list_.size();
    for (const Event& e : events)
      if (keep(e)) list_.push_back(e);
    if (list_.size() != before) std::sort(list_.begin(), list_.end(), Later{});
  }

 private:
  // The list's order, earliest event last: a type, not a function, so that the sort's
  // comparisons are inlined rather than called through a pointer.
  struct Later {
    bool operator()(const Event& a, const Event& b) const { return earlier(b, a); }
  };
  std::vector<Event> list_;
};

// The fast queue of both loops: a calendar queue (days of equal length, binned events) with a
// sorted list for the days begun. Most events a particle is given lie days ahead and are
// superseded before they come; binning them keeps the list short and drops the superseded ones
// (for which keep(e) is false) unseen when their day begins. A day's events are sorted once when
// it begins, and the few given to a day already begun are inserted: a 4-ary heap in its place
// spent 12 % of an elastic run comparing events, and in the update windows a tenth of the
// mispredicted branches (docs/performance.md). The day adapts to hold about kEventsPerDay
// events. Pops in the same total order as SortedListQueue, whatever the day.
template <class Keep>
class CalendarQueue {
 public:
  static constexpr std::int64_t kDefaultDays = 1024;
  static constexpr double kEventsPerDay = 16;
  static constexpr std::uint64_t kPushesPerCheck = 1024;  // the day is checked this often
  CalendarQueue() = default;
  // day: the first day's length, s; days: how many days are binned ahead, a power of 2 (the
  // tests take few).
  CalendarQueue(double day, Keep keep, std::int64_t days = kDefaultDays)
      : day_(day), per_day_(1 / day), keep_(std::move(keep)), days_(static_cast<std::size_t>(days)) {
    if (days <= 0 || (days & (days - 1)) != 0) throw std::invalid_argument("CalendarQueue: days must be a power of 2");
  }

  void push(const Event& e) {
    bin(e);
    ++pushed_since_clear_;
    if (!cleared_ && ++pushed_ == kPushesPerCheck) adapt_day();
  }
  const Event& top() {
    settle();
    return today_list_.top();
  }
  void pop() {
    now_ = today_list_.top().time;
    today_list_.pop();
  }
  bool empty() {
    settle();
    return today_list_.empty();
  }
  // Drops every event, and sets the day from the pushes since the last clear. The update
  // windows clear the queue at every window's end: their pushes come fast at the window's start
  // and slow towards its end (fewer predictions fall before it), so a day fitted to 1024 pushes
  // at a time was re-fitted, and every event binned anew, two or three times a window (elastic
  // disks). Fitted to the whole window instead it costs nothing: the queue is empty.
  void clear() {
    for (auto& day : days_) day.clear();
    later_.clear();
    today_list_.clear();
    waiting_ = 0;
    const double span = now_ - cleared_at_;
    if (cleared_ && span > 0 && std::isfinite(span) && pushed_since_clear_ > 0)
      set_day(kEventsPerDay * span / static_cast<double>(pushed_since_clear_));
    cleared_ = true;
    cleared_at_ = now_;
    pushed_since_clear_ = 0;
  }

 private:
  void bin(const Event& e) {
    const std::int64_t d = day_of(e.time);
    if (d <= today_)
      today_list_.push(e);
    else if (d - today_ < ring()) {
      days_[slot(d)].push_back(e);
      ++waiting_;
    } else
      later_.push_back(e);
  }

  // Day d holds times t >= d * day as the product rounds, so a heap top earlier than the end of
  // today is earlier than everything still binned.
  std::int64_t day_of(double t) const {
    if (!(t < 1e18 * day_)) return INT64_MAX / 4;
    std::int64_t d = static_cast<std::int64_t>(t * per_day_);
    if (t < static_cast<double>(d) * day_) --d;
    return d;
  }
  std::int64_t ring() const { return static_cast<std::int64_t>(days_.size()); }
  // A mask, not a division: binning is on the hot path.
  std::size_t slot(std::int64_t d) const { return static_cast<std::size_t>(d & (ring() - 1)); }

  void settle() {
    for (;;) {
      if (!today_list_.empty() && today_list_.top().time < static_cast<double>(today_ + 1) * day_) return;
      if (waiting_ == 0) {
        if (later_.empty()) return;
        jump_to_later();
      }
      begin_day(today_ + 1);
    }
  }

  void begin_day(std::int64_t d) {
    today_ = d;
    std::vector<Event>& day = days_[slot(d)];
    waiting_ -= day.size();
    today_list_.push_all(day, keep_);
    day.clear();
    if (slot(d) == 0) rebin_later();
  }

  // Every kPushesPerCheck pushes, until the queue is first cleared: if the
  // events came at a rate that would give a day far more or far fewer than kEventsPerDay, the
  // day changes length and every event is binned anew.
  void adapt_day() {
    pushed_ = 0;
    const double span = now_ - checked_at_;
    checked_at_ = now_;
    // Not before the first pop (the particles' first predictions come all at once), nor if time
    // has not moved.
    if (!(span > 0) || !std::isfinite(span)) return;
    const double length = kEventsPerDay * span / kPushesPerCheck;
    if (length < 2 * day_ && length > 0.5 * day_) return;
    std::vector<Event>& all = take_later();
    for (auto& day : days_) {
      all.insert(all.end(), day.begin(), day.end());
      day.clear();
    }
    for (; !today_list_.empty(); today_list_.pop()) all.push_back(today_list_.top());
    waiting_ = 0;
    set_day(length);
    for (const Event& e : all)
      if (keep_(e)) bin(e);
  }

  // A day of `length` s from now on; the caller has taken every event out of the days.
  void set_day(double length) {
    day_ = length;
    per_day_ = 1 / day_;
    today_ = day_of(now_);
  }

  // The far events that now lie within the ring go to their days. Done every ring() days, and
  // an event goes far only if ring() or more days ahead, so none is binned late.
  void rebin_later() {
    for (const Event& e : take_later())
      if (keep_(e)) bin(e);
  }

  // Hands out the far events and leaves later_ empty. The two buffers trade places, so both keep
  // their capacity: a fresh vector each time had later_ regrow, which cost 5 % of an elastic run.
  std::vector<Event>& take_later() {
    spare_.clear();
    spare_.swap(later_);
    return spare_;
  }

  // Nothing binned in the ring: go to the day before the earliest far event.
  void jump_to_later() {
    std::int64_t first = INT64_MAX;
    for (const Event& e : later_) first = std::min(first, day_of(e.time));
    today_ = first - 1;
    rebin_later();
  }

  double day_ = 1, per_day_ = 1;   // day length and its inverse, s and 1/s
  double now_ = -INFINITY;         // time of the last event popped
  double checked_at_ = -INFINITY;  // now_ when the day was last checked
  std::uint64_t pushed_ = 0;       // since then
  bool cleared_ = false;           // clear() has been called: the day is set there
  double cleared_at_ = -INFINITY;  // now_ at the last clear
  std::uint64_t pushed_since_clear_ = 0;
  Keep keep_{};
  std::int64_t today_ = -1;
  std::size_t waiting_ = 0;     // events in days_
  SortedListQueue today_list_;  // the events of the days begun, earliest last
  std::vector<std::vector<Event>> days_ = std::vector<std::vector<Event>>(kDefaultDays);
  std::vector<Event> later_, spare_;
};

}  // namespace granseg
