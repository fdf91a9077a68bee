#include "sim/collapse.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

namespace granseg {

CollapseError collapse_error(const Particles& p, const std::vector<std::uint32_t>& counter_at_watch, double t,
                             std::uint64_t events, std::uint64_t watch_from, double h, const Timing& timing) {
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  auto busy = [&](std::uint32_t i) { return p[i].counter - counter_at_watch[i]; };
  const std::size_t shown = std::min<std::size_t>(5, order.size());
  std::partial_sort(order.begin(), order.begin() + shown, order.end(),
                    [&](auto a, auto b) { return busy(a) > busy(b); });
  std::ostringstream msg;
  msg.precision(10);
  msg << "inelastic collapse: simulated time stopped advancing at t = " << t << " s (" << events
      << " events inside one update window of " << h << " s; limit "
      << "timing.max_events_per_particle_per_window = " << timing.max_events_per_particle_per_window
      << " per particle). Most active particles:";
  for (std::size_t k = 0; k < shown; ++k)
    msg << " #" << order[k] << " (" << species_name(p[order[k]].species) << ", in " << busy(order[k])
        << " of the window's last " << events - watch_from << " events, at x = " << p[order[k]].x
        << " m, y = " << p[order[k]].y << " m)";
  if (timing.tc_model)
    msg << ". The TC model is on (timing.t_icolmin = " << timing.t_icolmin
        << " s): raise timing.t_icolmin or the restitution coefficients, or weaken the drive (tray.amplitude).";
  else
    msg << ". Enable the TC model (timing.tc_model = true) or raise the restitution coefficients.";
  return CollapseError(msg.str());
}

}  // namespace granseg
