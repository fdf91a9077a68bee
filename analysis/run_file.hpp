// Reading run files (H5MD, docs/output.md) and writing analysis results back into them under
// /analysis/<name>/{step,time,value}.
#pragma once
#include <hdf5.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/scene.hpp"

namespace granseg::analysis {

// A run file that cannot be read as expected: the message names the file and the path inside.
struct RunFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RunFile {
 public:
  explicit RunFile(const std::string& path);  // read-only
  ~RunFile();
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;

  const std::string& path() const { return path_; }
  Box box() const { return box_; }
  const std::vector<std::uint8_t>& species() const { return species_; }
  // Radius (m) and mass (kg) of each species; NaN for a species with no particle.
  const std::array<double, 2>& radius() const { return radius_; }
  const std::array<double, 2>& mass() const { return mass_; }
  double compacity() const { return compacity_; }  // NaN if the file does not record it
  bool complete() const { return complete_; }
  // The resolved scene the run was made from and the model version that made it ("" and 0 for
  // files of other programs).
  const std::string& scene_text() const { return scene_text_; }
  int model_version() const { return model_version_; }
  // The run's own wall time (s, `granseg run`'s loop; NaN where the file does not record it).
  double wall_seconds() const { return wall_seconds_; }
  // The in-situ measures `granseg run --measure` recorded under /observables (a comma list).
  const std::string& insitu_measures() const { return insitu_measures_; }
  // Stored frames (positions and velocities share them).
  const std::vector<std::int64_t>& steps() const { return steps_; }
  const std::vector<double>& times() const { return times_; }
  // Positions (m) and velocities (m/s) of stored frame k.
  void read_frame(std::size_t k, std::vector<double>* x, std::vector<double>* y, std::vector<double>* vx,
                  std::vector<double>* vy) const;
  // An H5MD scalar time series, e.g. "/observables/W" (for comparisons and tests).
  struct Series {
    std::vector<std::int64_t> step;
    std::vector<double> time, value;
  };
  Series read_series(const std::string& group) const;

 private:
  void read_vectors(const std::string& dataset, std::size_t k, std::vector<double>* a, std::vector<double>* b) const;
  std::string path_;
  hid_t file_ = -1;
  Box box_;
  std::vector<std::uint8_t> species_;
  std::array<double, 2> radius_{}, mass_{};
  double compacity_ = 0;
  std::string scene_text_;
  int model_version_ = 0;
  std::string insitu_measures_;
  double wall_seconds_ = 0;
  bool complete_ = false;
  std::vector<std::int64_t> steps_;
  std::vector<double> times_;
};

// One group /analysis/<name>: datasets and string attributes. Time series have the H5MD
// form step, time, value (see time_series()).
struct AnalysisGroup {
  std::string name;
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> integers;
  std::vector<std::pair<std::string, std::vector<double>>> reals;
  std::vector<std::pair<std::string, std::string>> attributes;
};
AnalysisGroup time_series(const std::string& name, const std::vector<std::int64_t>& step,
                          const std::vector<double>& time, const std::vector<double>& value);

// Why the run file at `path` cannot be trusted as a complete run of its stored scene, or "" if it
// can: written without checksums; a dataset that fails its Fletcher-32 checksum or cannot be
// read (every value is read); a non-finite position or velocity, or a centre outside the box;
// the time series of unequal lengths, with gaps, or ending before the scene's duration.
// Reads the whole file, a row at a time.
std::string run_file_damage(const std::string& path);

// Opens `path` read-write and replaces /analysis/<name> for every group. Each group is built
// under a temporary name and moved into place, so an error leaves the old one intact.
void write_analysis(const std::string& path, const std::vector<AnalysisGroup>& groups);

}  // namespace granseg::analysis
