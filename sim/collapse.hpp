// Inelastic collapse: simulated time stops advancing when ever more collisions fall into one
// update window. The event loop counts a window's events against a limit; past it, this names
// the time and the busiest particles.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/particle_record.hpp"
#include "sim/scene.hpp"

namespace granseg {

struct CollapseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The loop's counters, noted halfway to the window's limit (a copy at every window start would
// cost a pass over the state).
inline std::vector<std::uint32_t> counters_of(const Particles& p) {
  std::vector<std::uint32_t> c(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) c[i] = p[i].counter;
  return c;
}

// The collapse at time t after `events` events in one window of h s, the counters having been
// noted (counter_at_watch) after `watch_from` of them: the five busiest particles since.
CollapseError collapse_error(const Particles& p, const std::vector<std::uint32_t>& counter_at_watch, double t,
                             std::uint64_t events, std::uint64_t watch_from, double h, const Timing& timing);

}  // namespace granseg
