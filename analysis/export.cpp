#include "analysis/export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <vector>

namespace granseg::analysis {
namespace {

std::size_t frame_index(const std::string& text, std::size_t fallback, std::size_t stored_frames,
                        const std::string& whole) {
  if (text.empty()) return fallback;
  std::size_t used = 0;
  long long v = -1;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) { used = 0; }
  if (used != text.size() || v < 0 || static_cast<std::size_t>(v) >= stored_frames)
    throw std::invalid_argument("--frames '" + whole + "': '" + text + "' is not a stored frame (allowed 0 ... " +
                                std::to_string(stored_frames - 1) + ")");
  return static_cast<std::size_t>(v);
}

// Round-trip precision for doubles, so that a reader recovers the stored value.
void put(std::ostream& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out << buf;
}

// The largest radius present (a species with no particle has a NaN radius).
double largest_radius(const RunFile& run) {
  double r = 0;
  for (double ri : run.radius())
    if (!std::isnan(ri)) r = std::max(r, ri);
  return r;
}

// Values separated by single spaces, each as put writes it.
void put_row(std::ostream& out, std::initializer_list<double> values) {
  bool first = true;
  for (double v : values) {
    if (!first) out << ' ';
    put(out, v);
    first = false;
  }
}

// A stored frame with its lengths in the export's unit.
struct Frame {
  double time = 0;
  std::int64_t step = 0;
  std::vector<double> x, y, vx, vy;
};

// The run's box and radii in the export's unit.
struct Geometry {
  double length_x, length_y, largest_radius;
  std::array<double, 2> radius;
};
Geometry geometry_of(const RunFile& run, double scale) {
  return {run.box().length_x * scale,
          run.box().length_y * scale,
          largest_radius(run) * scale,
          {run.radius()[0] * scale, run.radius()[1] * scale}};
}

void write_extended_xyz(const RunFile& run, const Geometry& g, const LengthUnit& unit, const Frame& f,
                        std::ostream& out) {
  const std::size_t n = run.species().size();
  // The z extent is one diameter, so that viewers draw a flat cell around the disks.
  out << n << "\n";
  out << "Lattice=\"";
  put_row(out, {g.length_x, 0, 0, 0, g.length_y, 0, 0, 0, 2 * g.largest_radius});
  out << "\" Origin=\"0 0 0\" pbc=\"F F F\" Time=";
  put(out, f.time);
  out << " step=" << f.step << " length_unit=" << unit.name << " time_unit=s mass_unit=kg"
      << " Properties=species:S:1:pos:R:3:radius:R:1:vel:R:3:masses:R:1:momenta:R:3\n";
  for (std::size_t i = 0; i < n; ++i) {
    const int sp = run.species()[i];
    const double m = run.mass()[sp];
    out << (sp == kC ? "c " : "p ");
    put_row(out, {f.x[i], f.y[i], 0, g.radius[sp], f.vx[i], f.vy[i], 0, m, m * f.vx[i], m * f.vy[i], 0});
    out << '\n';
  }
}

void write_lammps_data(const RunFile& run, const Geometry& g, const LengthUnit& unit, const Frame& f,
                       std::ostream& out) {
  const std::size_t n = run.species().size();
  out << "granseg export: stored frame at t = ";
  put(out, f.time);
  out << " s (step " << f.step << "); lengths in " << unit.name << ", masses in kg; types 1 = c, 2 = p\n\n"
      << n << " atoms\n2 atom types\n\n";
  put_row(out, {0, g.length_x});
  out << " xlo xhi\n";
  put_row(out, {0, g.length_y});
  out << " ylo yhi\n";
  put_row(out, {-g.largest_radius, g.largest_radius});
  out << " zlo zhi\n\nMasses\n\n";
  // A species without particles has no mass in the run file: 0 stands in.
  for (int sp = 0; sp < 2; ++sp) {
    out << sp + 1 << ' ';
    put(out, std::isnan(run.mass()[sp]) ? 0.0 : run.mass()[sp]);
    out << '\n';
  }
  // The molecular style (id molecule type x y z), which MDAnalysis reads without an atom_style.
  out << "\nAtoms # molecular\n\n";
  for (std::size_t i = 0; i < n; ++i) {
    out << i + 1 << " 1 " << (run.species()[i] == kC ? 1 : 2) << ' ';
    put_row(out, {f.x[i], f.y[i], 0});
    out << '\n';
  }
}

void write_lammps_dump(const RunFile& run, const Geometry& g, const Frame& f, std::ostream& out) {
  const std::size_t n = run.species().size();
  const double r = g.largest_radius;
  // LAMMPS's "ff" bounds: fixed, non-periodic, as the tray's walls are. Types: 1 = c, 2 = p.
  // No "ITEM: TIME" (LAMMPS's optional time line): MDAnalysis reads the items at fixed lines.
  // The timestep is the stored frame's step, the frame index of every t_takedata.
  out << "ITEM: TIMESTEP\n" << f.step << "\nITEM: NUMBER OF ATOMS\n" << n << "\nITEM: BOX BOUNDS ff ff ff\n";
  put_row(out, {0, g.length_x});
  out << '\n';
  put_row(out, {0, g.length_y});
  out << '\n';
  put_row(out, {-r, r});
  out << "\nITEM: ATOMS id type x y z vx vy vz radius mass\n";
  for (std::size_t i = 0; i < n; ++i) {
    const int sp = run.species()[i];
    out << i + 1 << ' ' << (sp == kC ? 1 : 2) << ' ';
    put_row(out, {f.x[i], f.y[i], 0, f.vx[i], f.vy[i], 0, g.radius[sp], run.mass()[sp]});
    out << '\n';
  }
}

}  // namespace

FrameRange parse_frame_range(const std::string& text, std::size_t stored_frames) {
  if (stored_frames == 0) throw std::invalid_argument("the run file stores no frames (timing.position_every)");
  FrameRange r{0, stored_frames - 1, 1};
  if (text.empty()) return r;
  const auto first_colon = text.find(':');
  if (first_colon == std::string::npos)
    throw std::invalid_argument("--frames '" + text +
                                "': expected FIRST:LAST or FIRST:LAST:STRIDE (stored frames 0 ... " +
                                std::to_string(stored_frames - 1) + ")");
  const auto second_colon = text.find(':', first_colon + 1);
  r.first = frame_index(text.substr(0, first_colon), 0, stored_frames, text);
  const std::string last = text.substr(
      first_colon + 1, second_colon == std::string::npos ? std::string::npos : second_colon - first_colon - 1);
  r.last = frame_index(last, stored_frames - 1, stored_frames, text);
  if (second_colon != std::string::npos) {
    const std::string stride = text.substr(second_colon + 1);
    std::size_t used = 0;
    long long s = 0;
    try {
      s = std::stoll(stride, &used);
    } catch (const std::exception&) { used = 0; }
    if (used != stride.size() || s < 1)
      throw std::invalid_argument("--frames '" + text + "': stride '" + stride + "' must be a whole number >= 1");
    r.stride = static_cast<std::size_t>(s);
  }
  if (r.last < r.first) throw std::invalid_argument("--frames '" + text + "': the last frame comes before the first");
  return r;
}

ExportFormat parse_export_format(const std::string& name) {
  if (name == "extxyz") return ExportFormat::kExtendedXyz;
  if (name == "lammps-dump") return ExportFormat::kLammpsDump;
  if (name == "lammps-data") return ExportFormat::kLammpsData;
  throw std::invalid_argument("--format '" + name + "' (allowed: extxyz, lammps-dump, lammps-data)");
}

LengthUnit parse_length_unit(const std::string& name) {
  if (name == "m") return {name, 1.0};
  if (name == "mm") return {name, 1e3};
  if (name == "um") return {name, 1e6};
  throw std::invalid_argument("--length-unit '" + name + "' (allowed: m, mm, um)");
}

void export_frames(const RunFile& run, ExportFormat format, const FrameRange& frames, const LengthUnit& unit,
                   std::ostream& out) {
  const Geometry g = geometry_of(run, unit.per_metre);
  Frame f;
  for (std::size_t k = frames.first; k <= frames.last; k += frames.stride) {
    run.read_frame(k, &f.x, &f.y, &f.vx, &f.vy);
    for (auto* column : {&f.x, &f.y, &f.vx, &f.vy})
      for (double& v : *column) v *= unit.per_metre;
    f.time = run.times()[k];
    f.step = run.steps()[k];
    switch (format) {
      case ExportFormat::kExtendedXyz: write_extended_xyz(run, g, unit, f, out); break;
      case ExportFormat::kLammpsDump: write_lammps_dump(run, g, f, out); break;
      case ExportFormat::kLammpsData: write_lammps_data(run, g, unit, f, out); return;  // one frame
    }
  }
}

}  // namespace granseg::analysis
