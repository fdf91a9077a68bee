// The per-frame measures by name, shared by the in-situ observer and `granseg analyze`, so
// both paths compute the same numbers with the same code.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/stripe_width.hpp"
#include "sim/scene.hpp"

namespace granseg::analysis {

enum class Measure { kStripeWidth, kAvailableArea, kVoronoi, kTemperature };
const char* measure_name(Measure m);  // "W", "area", "voronoi", "temperature"

// Parses a comma list such as "W,area"; `allowed` lists the accepted names. Throws
// std::invalid_argument naming `option`, the bad entry and the allowed values.
std::vector<Measure> parse_measures(const std::string& list, const std::vector<Measure>& allowed,
                                    const std::string& option);
std::vector<Measure> all_measures();
std::vector<Measure> per_frame_measures();  // those that give scalars per frame (not voronoi)

// What the measures need besides the frame: box, radii (m) and masses (kg) per species.
struct MeasureContext {
  Box box;
  std::array<double, 2> radius{};
  std::array<double, 2> mass{};
  StripeWidthParams stripe;
};
MeasureContext context_from_scene(const Scene& scene, const StripeWidthParams& stripe);

struct FrameView {
  const std::vector<double>& x;
  const std::vector<double>& y;
  const std::vector<double>& vx;
  const std::vector<double>& vy;
  const std::vector<std::uint8_t>& species;
};

// Named scalar series of one frame: "W" (m), "available_area" (fraction of Lx Ly),
// "temperature_{c,p}_{x,y}" and "temperature_{c,p}" (J). Voronoi gives none (see
// voronoi_densities; its per-frame values go into histograms).
std::vector<std::pair<std::string, double>> scalar_measures(const FrameView& frame, const std::vector<Measure>& which,
                                                            const MeasureContext& context);
// How many values scalar_measures gives a frame for `which` (what a run file's size counts).
int scalar_measure_count(const std::vector<Measure>& which);

}  // namespace granseg::analysis
