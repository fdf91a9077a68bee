// A run's stored frames as a movie: each frame drawn as Fig. 1 draws its panels (c's bronze,
// p's black, to scale, the time in the title) by gnuplot, the frames joined by ffmpeg.
#pragma once
#include <string>

namespace granseg::figures {

struct MovieOptions {
  std::string run_file;    // an H5MD run file
  std::string output;      // .mp4 (H.264) or .gif
  std::string source_dir;  // the source tree, for figures/movie.gp and style.gp
  double frames_per_second = 10;
  int width = 1280;    // pixels; the height follows the box's aspect ratio
  std::string frames;  // FIRST:LAST[:STRIDE] of the stored frames, "" = all
  std::string stamp;   // provenance line drawn in a corner
  int jobs = 1;        // gnuplot processes drawing frames at a time
};

// The measured cost of drawing one disk of one frame with one gnuplot, s (docs/output.md: 0.7 s
// a full-tray frame of 9200 disks), for the estimate before a long movie.
inline constexpr double kSecondsPerDiskFrame = 7.6e-5;

// Writes options.output whole or not at all; returns the number of frames. Throws PlanError
// on a bad option or a tool that fails (naming it).
int make_movie(const MovieOptions& options);

}  // namespace granseg::figures
