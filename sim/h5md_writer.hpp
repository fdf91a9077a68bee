// The only code that knows the HDF5 layout of a run file (H5MD 1.1, see docs/output.md).
// A run writes to "<file>.part" and renames it to "<file>" only when finished, so a killed run
// never leaves a file that claims to be complete. Beside the .part, "<file>.checkpoint" holds
// the last checkpoint, from which `granseg run --resume` continues bit-identically; each one is
// written whole under another name and renamed over the last, so a kill never tears it.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <map>
#include <string>

#include "sim/engine.hpp"
#include "sim/observables.hpp"
#include "sim/scene.hpp"

namespace granseg {

class H5mdWriter final : public Observer {
 public:
  // Creates path + ".part" (replacing a stale one and its checkpoint). insitu_measures: what
  // `granseg run --measure` will add to /observables (recorded, so that a resume adds the same);
  // author: H5MD's /h5md/author/name.
  H5mdWriter(const std::string& path, const Scene& scene, const ParticleState& initial,
             const std::string& insitu_measures = "", const std::string& author = kDefaultAuthor);
  static constexpr const char* kDefaultAuthor = "granseg user";
  // Reads the checkpoint, reopens path + ".part" and cuts every time series back to the
  // checkpoint's frames.
  static H5mdWriter resume(const std::string& path, const Scene& scene, Checkpoint* checkpoint,
                           const std::string& insitu_measures = "");
  H5mdWriter(H5mdWriter&& other) noexcept;
  ~H5mdWriter() override;

  // Positions and velocities every timing.position_every frames, the engine's observables
  // every frame.
  void on_frame(const Frame& frame) override;
  // Appends one value to the H5MD observable /observables/<name> (in-situ measurements).
  void write_observable(const std::string& name, std::int64_t step, double time, double value);
  // Flushes the frames, then replaces the checkpoint file.
  void write_checkpoint(const Checkpoint& checkpoint);
  // Marks the file complete, moves it to its final name and removes the checkpoint file.
  void finish(double wall_seconds);
  // The run file's size, bytes: positions and velocities every position_every frames, and each
  // frame's observables with `insitu_series` in-situ measures among them (chunk indices and
  // metadata aside).
  static double estimated_bytes(const Scene& scene, int insitu_series);
  static std::string part_path(const std::string& path) { return path + ".part"; }
  static std::string checkpoint_path(const std::string& path) { return path + ".checkpoint"; }
  // Removes what an unfinished run to `path` leaves: the .part, the checkpoint, a checkpoint
  // being written.
  static void remove_unfinished(const std::string& path);

 private:
  H5mdWriter() = default;
  void append_element(const std::string& group, std::int64_t step, double time);
  hid_t series(const std::string& group, const std::string& name, hid_t type, int columns);
  std::string path_;
  std::string scene_text_;  // the .part's /parameters/scene, repeated in each checkpoint file
  Scene scene_;             // for the frames' pressures (pressure.hpp)
  hid_t file_ = -1;
  std::size_t n_ = 0;
  std::uintmax_t unflushed_ = 0;  // bytes of frames since the last flush (HDF5 may hold them in memory)
  std::int64_t position_every_ = 1;
  std::map<std::string, hid_t> open_;  // dataset path -> id
};

}  // namespace granseg
