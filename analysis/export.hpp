// A run file's stored frames in text formats that other tools read: extended XYZ (OVITO, ASE)
// and the LAMMPS text dump (OVITO, VMD, MDAnalysis). Both are plain text with a published
// layout; Debian 12 packages no C++ library that writes them, so they are written here.
#pragma once
#include <cstddef>
#include <ostream>
#include <string>

#include "analysis/run_file.hpp"

namespace granseg::analysis {

// kLammpsData: one stored frame as a LAMMPS data file (box, Masses, Atoms in the molecular
// style), the topology from which MDAnalysis takes the masses (a dump carries none it reads).
enum class ExportFormat { kExtendedXyz, kLammpsDump, kLammpsData };

// Lengths in the exported files: the clients assume Angstrom-sized units (ASE's neighbour bins are
// at least 3 units wide, MDAnalysis's RDF range defaults to 15), so mm, in which a disk's radius is
// 0.54-0.75, suits them; m remains for tools that read SI.
struct LengthUnit {
  std::string name;  // "m", "mm" or "um"
  double per_metre;  // 1, 1e3, 1e6
};
LengthUnit parse_length_unit(const std::string& name);  // throws std::invalid_argument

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

ExportFormat parse_export_format(const std::string& name);  // "extxyz", "lammps-dump", "lammps-data"

// Writes the frames to out, lengths in `unit` and velocities in unit/s (2D: z = 0, v_z = 0),
// masses in kg, time in s, the box [0, Lx] x [0, Ly] with walls, each particle's species (c or p)
// and radius; extended XYZ also each particle's mass and momentum (ASE's get_velocities divides
// them); a LAMMPS data file the first frame of the range only.
void export_frames(const RunFile& run, ExportFormat format, const FrameRange& frames, const LengthUnit& unit,
                   std::ostream& out);

}  // namespace granseg::analysis
