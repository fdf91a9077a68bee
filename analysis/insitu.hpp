// In-situ measurement during a run: the chosen measures on every frame (not only the stored
// ones), written as H5MD observables /observables/<name> through the run's writer.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "analysis/measures.hpp"
#include "sim/h5md_writer.hpp"
#include "sim/observables.hpp"

namespace granseg::analysis {

class InSituObserver final : public Observer {
 public:
  InSituObserver(const Scene& scene, std::vector<Measure> measures, const StripeWidthParams& stripe,
                 H5mdWriter& writer);
  void on_frame(const Frame& frame) override;

 private:
  std::vector<Measure> measures_;
  MeasureContext context_;
  H5mdWriter* writer_;
};

// Hands each frame to several observers in order (the writer first, so a frame's stored
// positions exist before anything measured on it).
class ObserverChain final : public Observer {
 public:
  explicit ObserverChain(std::vector<Observer*> observers) : observers_(std::move(observers)) {}
  void on_frame(const Frame& frame) override {
    for (Observer* o : observers_) o->on_frame(frame);
  }

 private:
  std::vector<Observer*> observers_;
};

// The measures `granseg run --measure` accepts: W, area, temperature (Voronoi histograms need
// many frames and come from `granseg analyze`).
std::vector<Measure> parse_insitu_measures(const std::string& list);

// What `granseg run` hands the engine: the writer alone when `measure_list` is empty, else the
// writer followed by an InSituObserver for the listed measures (default W parameters).
class RunObserver final : public Observer {
 public:
  RunObserver(const Scene& scene, const std::string& measure_list, H5mdWriter& writer);
  void on_frame(const Frame& frame) override { chain_.on_frame(frame); }

 private:
  std::unique_ptr<InSituObserver> insitu_;
  ObserverChain chain_;
};

}  // namespace granseg::analysis
