#include "analysis/insitu.hpp"

namespace granseg::analysis {

InSituObserver::InSituObserver(const Scene& scene, std::vector<Measure> measures, const StripeWidthParams& stripe,
                               H5mdWriter& writer)
    : measures_(std::move(measures)), context_(context_from_scene(scene, stripe)), writer_(&writer) {}

void InSituObserver::on_frame(const Frame& f) {
  const FrameView view{*f.x, *f.y, *f.vx, *f.vy, *f.species};
  for (const auto& [name, value] : scalar_measures(view, measures_, context_))
    writer_->write_observable(name, f.index, f.time, value);
}

std::vector<Measure> parse_insitu_measures(const std::string& list) {
  return parse_measures(list, per_frame_measures(), "--measure");
}

namespace {
std::unique_ptr<InSituObserver> make_insitu(const Scene& scene, const std::string& list, H5mdWriter& writer) {
  if (list.empty()) return nullptr;
  return std::make_unique<InSituObserver>(scene, parse_insitu_measures(list), StripeWidthParams{}, writer);
}
}  // namespace

RunObserver::RunObserver(const Scene& scene, const std::string& list, H5mdWriter& writer)
    : insitu_(make_insitu(scene, list, writer)),
      chain_(insitu_ ? std::vector<Observer*>{&writer, insitu_.get()} : std::vector<Observer*>{&writer}) {}

}  // namespace granseg::analysis
