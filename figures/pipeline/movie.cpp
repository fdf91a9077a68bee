#include "figures/pipeline/movie.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include <unistd.h>

#include "analysis/export.hpp"
#include "analysis/run_file.hpp"
#include "figures/pipeline/plan.hpp"

namespace granseg::figures {
namespace fs = std::filesystem;
namespace {

std::string extension_of(const std::string& path) { return fs::path(path).extension().string(); }

void run_tool(const std::string& command, const std::string& tool) {
  if (std::system(command.c_str()) != 0) throw PlanError(tool + " failed (command: " + command + ")");
}

}  // namespace

int make_movie(const MovieOptions& o) {
  const std::string ext = extension_of(o.output);
  if (ext != ".mp4" && ext != ".gif") throw PlanError("-o " + o.output + ": a movie is .mp4 or .gif");
  if (!(o.frames_per_second > 0 && o.frames_per_second <= 120))
    throw PlanError("--fps " + std::to_string(o.frames_per_second) + " (allowed (0, 120])");
  if (o.width < 64 || o.width > 7680) throw PlanError("--width " + std::to_string(o.width) + " (allowed 64 ... 7680)");
  const analysis::RunFile run(o.run_file);
  if (const fs::path parent = fs::path(o.output).parent_path(); !parent.empty()) fs::create_directories(parent);
  analysis::FrameRange range;
  try {
    range = analysis::parse_frame_range(o.frames, run.times().size());
  } catch (const std::invalid_argument& e) { throw PlanError(o.run_file + ": " + e.what()); }
  const fs::path work = fs::temp_directory_path() / ("granseg-movie-" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const std::string temporary = o.output + ".tmp" + std::to_string(::getpid());
  try {
    // One data file per frame and, per worker, the list of its frames: no worker reads more than
    // its own frames (one file scanned to frame k for every k grew as the square of the frames).
    const int workers = std::max(1, std::min<int>(o.jobs, static_cast<int>(range.count())));
    std::vector<std::ofstream> parts;
    for (int w = 0; w < workers; ++w) parts.emplace_back((work / ("part" + std::to_string(w) + ".gp")).string());
    std::vector<double> x, y, vx, vy;
    std::size_t index = 0;
    for (std::size_t k = range.first; k <= range.last; k += range.stride, ++index) {
      run.read_frame(k, &x, &y, &vx, &vy);
      char name[32];
      std::snprintf(name, sizeof name, "frame%06zu", index);
      const std::string frame = (work / (std::string(name) + ".dat")).string();
      std::ofstream d(frame);
      for (std::size_t i = 0; i < x.size(); ++i)
        d << x[i] << ' ' << y[i] << ' ' << run.radius()[run.species()[i]] << ' ' << int(run.species()[i]) << '\n';
      if (!d) throw PlanError("cannot write the frames to " + work.string());
      char line[512];
      std::snprintf(line, sizeof line, "FRAME = '%s'; TIME = %.17g; OUTPUT = '%s'; @draw\n", frame.c_str(),
                    run.times()[k], (work / (std::string(name) + ".png")).string().c_str());
      parts[index * workers / range.count()] << line;  // contiguous runs of frames per worker
    }
    for (auto& p : parts) p.close();
    // Even pixel counts: H.264 in yuv420p needs them.
    const int width = o.width / 2 * 2;
    const int height = std::max(64, static_cast<int>(width * run.box().length_y / run.box().length_x) / 2 * 2 + 80);
    const double estimate = kSecondsPerDiskFrame * static_cast<double>(run.species().size() * range.count()) / workers;
    std::fprintf(stderr, "granseg-figure: drawing %zu frames of %zu disks with %d gnuplot at a time, about %.0f s%s\n",
                 range.count(), run.species().size(), workers, estimate,
                 estimate > 60 ? " (--frames FIRST:LAST:STRIDE draws fewer, --jobs N draws faster)" : "");
    // The workers side by side, from a script that fails when any of them fails.
    const std::string script = (work / "draw.sh").string();
    std::ofstream draw(script);
    draw << "set -e\npids=()\n";
    for (int w = 0; w < workers; ++w) {
      char vars[1024];
      std::snprintf(vars, sizeof vars,
                    "dir='%s/figures/'; width=%d; height=%d; box_x=%.17g; box_y=%.17g; stamp='%s'; part='%s'",
                    o.source_dir.c_str(), width, height, run.box().length_x * 1e3, run.box().length_y * 1e3,
                    o.stamp.c_str(), (work / ("part" + std::to_string(w) + ".gp")).string().c_str());
      draw << "gnuplot -e \"" << vars << "\" '" << o.source_dir << "/figures/movie.gp' & pids+=($!)\n";
    }
    draw << "for p in \"${pids[@]}\"; do wait \"$p\"; done\n";
    draw.close();
    run_tool("bash '" + script + "'", "gnuplot");
    const std::string codec = ext == ".mp4" ? "-f mp4 -c:v libx264 -pix_fmt yuv420p" : "-f gif";
    char fps[32];
    std::snprintf(fps, sizeof fps, "%g", o.frames_per_second);
    run_tool("ffmpeg -loglevel error -y -framerate " + std::string(fps) + " -i '" + work.string() + "/frame%06d.png' " +
                 codec + " '" + temporary + "'",
             "ffmpeg");
    fs::rename(temporary, o.output);
  } catch (...) {
    fs::remove_all(work);
    fs::remove(temporary);
    throw;
  }
  fs::remove_all(work);
  return static_cast<int>(range.count());
}

}  // namespace granseg::figures
