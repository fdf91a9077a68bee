// A run file's stored frames in text formats that other tools read: extended XYZ (OVITO, ASE)
// and the LAMMPS text dump (OVITO, VMD, MDAnalysis). Both are plain text with a published
// layout; Debian 12 packages no C++ library that writes them, so they are written here.
#pragma once
#include <cstddef>
#include <ostream>
#include <string>

#include "analysis/run_file.hpp"

namespace granseg::analysis {

enum class ExportFormat { kExtendedXyz, kLammpsDump };

// Stored frames first, first + stride, ... up to last (inclusive), 0-based.
struct FrameRange {
  std::size_t first = 0;
  std::size_t last = 0;
  std::size_t stride = 1;
  std::size_t count() const { return last < first ? 0 : (last - first) / stride + 1; }
};

// "A:B" or "A:B:S" (either end may be empty: the first or last frame); "" is every frame.
// Throws std::invalid_argument naming the option and the run's allowed range.
FrameRange parse_frame_range(const std::string& text, std::size_t stored_frames);

ExportFormat parse_export_format(const std::string& name);  // "extxyz" or "lammps-dump"

// Writes the frames to out, positions in m and velocities in m/s (2D: z = 0, v_z = 0), the
// box [0, Lx] x [0, Ly] with walls, each particle's species (c or p) and radius.
void export_frames(const RunFile& run, ExportFormat format, const FrameRange& frames, std::ostream& out);

}  // namespace granseg::analysis
