#include "analysis/export.hpp"

#include <algorithm>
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

struct Frame {
  double time = 0;
  std::int64_t step = 0;
  std::vector<double> x, y, vx, vy;
};

void write_extended_xyz(const RunFile& run, const Frame& f, std::ostream& out) {
  const Box box = run.box();
  const std::size_t n = run.species().size();
  // The z extent is one diameter, so that viewers draw a flat cell around the disks.
  const double lz = 2 * largest_radius(run);
  out << n << "\n";
  out << "Lattice=\"";
  put_row(out, {box.length_x, 0, 0, 0, box.length_y, 0, 0, 0, lz});
  out << "\" Origin=\"0 0 0\" pbc=\"F F F\" Time=";
  put(out, f.time);
  out << " step=" << f.step << " units=SI Properties=species:S:1:pos:R:3:radius:R:1:vel:R:3\n";
  for (std::size_t i = 0; i < n; ++i) {
    const int sp = run.species()[i];
    out << (sp == kC ? "c " : "p ");
    put_row(out, {f.x[i], f.y[i], 0, run.radius()[sp], f.vx[i], f.vy[i], 0});
    out << '\n';
  }
}

void write_lammps_dump(const RunFile& run, const Frame& f, std::ostream& out) {
  const Box box = run.box();
  const std::size_t n = run.species().size();
  const double r = largest_radius(run);
  // LAMMPS's "ff" bounds: fixed, non-periodic, as the tray's walls are. Types: 1 = c, 2 = p.
  // No "ITEM: TIME" (LAMMPS's optional time line): MDAnalysis reads the items at fixed lines.
  // The timestep is the stored frame's step, the frame index of every t_takedata.
  out << "ITEM: TIMESTEP\n" << f.step << "\nITEM: NUMBER OF ATOMS\n" << n << "\nITEM: BOX BOUNDS ff ff ff\n";
  put_row(out, {0, box.length_x});
  out << '\n';
  put_row(out, {0, box.length_y});
  out << '\n';
  put_row(out, {-r, r});
  out << "\nITEM: ATOMS id type x y z vx vy vz radius mass\n";
  for (std::size_t i = 0; i < n; ++i) {
    const int sp = run.species()[i];
    out << i + 1 << ' ' << (sp == kC ? 1 : 2) << ' ';
    put_row(out, {f.x[i], f.y[i], 0, f.vx[i], f.vy[i], 0, run.radius()[sp], run.mass()[sp]});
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
  throw std::invalid_argument("--format '" + name + "' (allowed: extxyz, lammps-dump)");
}

void export_frames(const RunFile& run, ExportFormat format, const FrameRange& frames, std::ostream& out) {
  Frame f;
  for (std::size_t k = frames.first; k <= frames.last; k += frames.stride) {
    run.read_frame(k, &f.x, &f.y, &f.vx, &f.vy);
    f.time = run.times()[k];
    f.step = run.steps()[k];
    if (format == ExportFormat::kExtendedXyz)
      write_extended_xyz(run, f, out);
    else
      write_lammps_dump(run, f, out);
  }
}

}  // namespace granseg::analysis
