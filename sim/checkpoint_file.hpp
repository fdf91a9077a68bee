// The checkpoint file beside a run's .part (docs/output.md): the state to continue from, and the
// checks that a .part and a checkpoint continue the run a command asks for, before anything in
// either file changes.
#pragma once
#include <hdf5.h>

#include <string>

#include "sim/engine.hpp"
#include "sim/scene.hpp"

namespace granseg {

// Writes the checkpoint file at file_path: the scene and model it belongs to, and /checkpoint.
void write_checkpoint_file(const std::string& file_path, const std::string& scene_text, const Checkpoint& cp);

// Reads checkpoint_file into *cp after checking, both files opened read-only, that it and the
// .part continue the same run (the scene with the command's options, the model version, the
// in-situ measures). Returns the .part's scene text. Throws std::runtime_error naming the file
// and the item at fault.
std::string read_checkpoint(const std::string& part, const std::string& checkpoint_file, const Scene& scene,
                            const std::string& insitu_measures, Checkpoint* cp);

// Cuts every time series of the .part (open as `file`) back to the rows before next_frame.
void cut_series_back(hid_t file, const std::string& part, long long next_frame);

}  // namespace granseg
