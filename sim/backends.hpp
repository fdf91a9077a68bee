// The event loop's two backends, which give the same trajectories to the bit. Fast: per-particle
// neighbour shells (neighbours.hpp) and a calendar queue that drops stale events unseen.
// Reference: every pair and a plain sorted list, slow and plain, the yardstick that the tests
// and the benchmark hold the fast one to.
#pragma once
#include "sim/event_queue.hpp"
#include "sim/neighbours.hpp"
#include "sim/particle_record.hpp"

namespace granseg {

// An event is stale once its particle or partner has had a velocity change since it was
// predicted; the window loop runs only those that pass.
struct BothCurrent {
  const Particles* p = nullptr;
  bool operator()(const Event& e) const {
    return (*p)[e.i].counter == e.ci && (e.is_wall() || (*p)[e.j].counter == e.cj);
  }
};

struct FastBackend {
  using Neighbours = ShellLists;
  using Queue = CalendarQueue<BothCurrent>;
  static constexpr bool kReference = false;
};

struct ReferenceBackend {
  using Neighbours = AllPairs;
  using Queue = SortedListQueue;
  static constexpr bool kReference = true;
};

}  // namespace granseg
