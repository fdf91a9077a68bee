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
    const std::string data = (work / "frames.dat").string(), times = (work / "times.dat").string();
    {
      std::ofstream d(data), t(times);
      std::vector<double> x, y, vx, vy;
      for (std::size_t k = range.first; k <= range.last; k += range.stride) {
        run.read_frame(k, &x, &y, &vx, &vy);
        for (std::size_t i = 0; i < x.size(); ++i)
          d << x[i] << ' ' << y[i] << ' ' << run.radius()[run.species()[i]] << ' ' << int(run.species()[i]) << '\n';
        d << "\n\n";
        t << run.times()[k] << '\n';
      }
      if (!d || !t) throw PlanError("cannot write the frames to " + work.string());
    }
    // Even pixel counts: H.264 in yuv420p needs them.
    const int width = o.width / 2 * 2;
    const int height = std::max(64, static_cast<int>(width * run.box().length_y / run.box().length_x) / 2 * 2 + 80);
    char vars[1024];
    std::snprintf(vars, sizeof vars,
                  "dir='%s/figures/'; data='%s'; times='%s'; frames_dir='%s'; frame_count=%zu; width=%d; height=%d; "
                  "box_x=%.17g; box_y=%.17g; stamp='%s'",
                  o.source_dir.c_str(), data.c_str(), times.c_str(), work.c_str(), range.count(), width, height,
                  run.box().length_x * 1e3, run.box().length_y * 1e3, o.stamp.c_str());
    run_tool("gnuplot -e \"" + std::string(vars) + "\" '" + o.source_dir + "/figures/movie.gp'", "gnuplot");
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
