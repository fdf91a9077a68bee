#include "analysis/measures.hpp"

#include <sstream>
#include <stdexcept>

#include "analysis/disks.hpp"
#include "analysis/temperature.hpp"
#include "analysis/voronoi.hpp"

namespace granseg::analysis {

const char* measure_name(Measure m) {
  switch (m) {
    case Measure::kStripeWidth: return "W";
    case Measure::kAvailableArea: return "area";
    case Measure::kVoronoi: return "voronoi";
    case Measure::kTemperature: return "temperature";
  }
  return "?";
}

std::vector<Measure> all_measures() {
  return {Measure::kStripeWidth, Measure::kAvailableArea, Measure::kVoronoi, Measure::kTemperature};
}
std::vector<Measure> per_frame_measures() {
  return {Measure::kStripeWidth, Measure::kAvailableArea, Measure::kTemperature};
}

std::vector<Measure> parse_measures(const std::string& list, const std::vector<Measure>& allowed,
                                    const std::string& option) {
  std::string names;
  for (Measure m : allowed) names += (names.empty() ? "" : ", ") + std::string(measure_name(m));
  std::vector<Measure> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    bool found = false;
    for (Measure m : allowed) {
      if (item == measure_name(m)) {
        found = true;
        bool seen = false;
        for (Measure o : out) seen = seen || o == m;
        if (!seen) out.push_back(m);
      }
    }
    if (!found) throw std::invalid_argument(option + ": unknown measure '" + item + "' (allowed: " + names + ")");
  }
  if (out.empty()) throw std::invalid_argument(option + ": no measure given (allowed: " + names + ")");
  return out;
}

MeasureContext context_from_scene(const Scene& scene, const StripeWidthParams& stripe) {
  MeasureContext c;
  c.box = scene.box;
  for (int s = 0; s < kSpeciesCount; ++s) {
    c.radius[s] = scene.species[s].radius;
    c.mass[s] = scene.species[s].mass;
  }
  c.stripe = stripe;
  return c;
}

int scalar_measure_count(const std::vector<Measure>& which) {
  int count = 0;
  for (Measure m : which) count += m == Measure::kTemperature ? 3 * kSpeciesCount : m == Measure::kVoronoi ? 0 : 1;
  return count;
}

std::vector<std::pair<std::string, double>> scalar_measures(const FrameView& f, const std::vector<Measure>& which,
                                                            const MeasureContext& ctx) {
  std::vector<std::pair<std::string, double>> out;
  bool need_c = false;
  for (Measure m : which) need_c = need_c || m == Measure::kStripeWidth || m == Measure::kAvailableArea;
  const CDisks c = need_c ? select_c(f.x, f.y, f.species, ctx.radius[kC]) : CDisks{};
  for (Measure m : which) {
    switch (m) {
      case Measure::kStripeWidth: out.emplace_back("W", stripe_width(c, ctx.box, ctx.stripe)); break;
      case Measure::kAvailableArea:
        out.emplace_back("available_area", available_area_fraction(c, ctx.box, ctx.radius[kP]));
        break;
      case Measure::kTemperature: {
        const auto t = granular_temperature(f.vx, f.vy, f.species, ctx.mass);
        for (int s = 0; s < kSpeciesCount; ++s) {
          const std::string base = std::string("temperature_") + species_name(s);
          out.emplace_back(base + "_x", t[s].x);
          out.emplace_back(base + "_y", t[s].y);
          out.emplace_back(base, t[s].mean());
        }
        break;
      }
      case Measure::kVoronoi: break;
    }
  }
  return out;
}

}  // namespace granseg::analysis
