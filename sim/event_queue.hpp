// Pending events of the current update window. Only events before the window's end are ever
// queued (all velocities change at the next sweep), so the queue stays small and is cleared at
// every sweep. Stale events are recognised by the particles' counters when popped.
#pragma once
#include <algorithm>

#include <boost/heap/d_ary_heap.hpp>
#include <cstdint>
#include <vector>

namespace granseg {

inline constexpr std::uint32_t kWallPartner = 0xFFFFFFF0u;  // partner codes kWallPartner + wall

struct Event {
  double time;
  std::uint32_t i, j;     // i < j for pairs; j = kWallPartner + wall for wall contacts
  std::uint32_t ci, cj;   // the particles' counters when predicted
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

// The fast queue: a 4-ary heap (Boost.Heap), half the depth of a binary one.
class HeapQueue {
 public:
  void push(const Event& e) { heap_.push(e); }
  const Event& top() const { return heap_.top(); }
  void pop() { heap_.pop(); }
  bool empty() const { return heap_.empty(); }
  void clear() { heap_.clear(); }
  std::size_t size() const { return heap_.size(); }

 private:
  struct Later {
    bool operator()(const Event& a, const Event& b) const { return earlier(b, a); }
  };
  boost::heap::d_ary_heap<Event, boost::heap::arity<4>, boost::heap::compare<Later>> heap_;
};

// The reference queue: a plainly sorted list, earliest event last.
class SortedListQueue {
 public:
  void push(const Event& e) {
    auto pos = std::upper_bound(list_.begin(), list_.end(), e, [](const Event& a, const Event& b) { return earlier(b, a); });
    list_.insert(pos, e);
  }
  const Event& top() const { return list_.back(); }
  void pop() { list_.pop_back(); }
  bool empty() const { return list_.empty(); }
  void clear() { list_.clear(); }
  std::size_t size() const { return list_.size(); }

 private:
  std::vector<Event> list_;
};

}  // namespace granseg
