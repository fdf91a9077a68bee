// What a figure needs: its runs, each a resolved scene with a cache key. Reads
// paper_params/figures.toml (the figures' scenes and scans) and a profile
// (paper_params/profiles/<name>.toml); knows nothing of running or plotting.
#pragma once
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scene.hpp"

namespace granseg::figures {

// A manifest or profile that cannot be used: names the file and the key.
struct PlanError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Kind { kSnapshots, kTimeSeries, kSaturation, kVoronoi, kVoronoiPeaks };
const char* kind_name(Kind k);

struct RunSpec {
  std::string label;           // e.g. "fig5 C=0.401 #1", for progress lines
  std::string scene_text;      // TOML that extends the family scene with the overrides
  std::string hash;            // cache key: resolved scene + model version (16 hex digits)
  std::string resolved_scene;  // the resolved scene as a run file stores it (scene_to_toml)
  double value = 0;            // the scanned value (compacity or noise scale; 0 if no scan)
  int replica = 1;             // run number within the point, from 1
  std::int64_t seed = 1;       // first_seed + replica - 1
  double compacity = 0;        // of the resolved scene
  int particles = 0;           // N_c + N_p
  double duration = 0;         // simulated s
  double cost = 0;             // estimated core-seconds (estimated_core_seconds): the dearest runs start first
};

// The measured cost model (docs/performance.md, refitted by bench/fit_cost_model.py): core-seconds
// of a run on this project's machine, from its update windows and the events its compacity gives.
double estimated_core_seconds(const Scene& scene);
// Core-seconds as plan, make and the report page show them: seconds below 100, then minutes or hours.
std::string core_time_text(double seconds);
// The wall time of runs of these core-seconds, `jobs` at a time, dearest first into the slot that
// frees first (as the local runner starts them).
double estimated_wall_seconds(std::vector<double> core_seconds, int jobs);

struct Point {
  double value = 0;           // scanned value
  std::vector<RunSpec> runs;  // runs_per_point runs with seeds first_seed, first_seed + 1, ...
};

struct Series {
  std::string name;        // legend ("" for the figure's main series)
  std::string scene_file;  // family scene, relative to paper_params/
  std::string scan;        // "compacity", "noise_scale" or "" (a single point)
  std::vector<Point> points;
};

struct FigurePlan {
  std::string id;  // "fig5"
  std::string title;
  Kind kind = Kind::kSnapshots;
  std::string measure;  // "W" or "area" (time_series, saturation)
  std::string profile;  // "quick" or "paper"
  int runs_per_point = 1;
  std::vector<double> times;  // snapshots: s
  int frames = 45;            // voronoi: stored frames at the end of each run
  bool transition_fits = false;
  std::vector<double> experimental_transition;  // {C_t, error}
  std::vector<Series> series;
  std::string control;  // "" for the figure itself, else the control whose scenes replace its own
  std::vector<const RunSpec*> all_runs() const;
};

struct PlanPaths;
// The profile's `description` (its own, else the profile it extends).
std::string profile_description(const std::string& profile, const PlanPaths& paths);

struct PlanPaths {
  std::string params_dir;  // paper_params/
  std::string cache_dir;   // runs/cache/
};

std::vector<std::string> figure_ids(const PlanPaths& paths);  // fig1 ... fig15, in order
// Sensitivity studies (paper_params/studies.toml, same schema): study5, study10, ..., in order.
std::vector<std::string> study_ids(const PlanPaths& paths);
bool is_study(const std::string& id);
std::string manifest_path(const std::string& id, const PlanPaths& paths);  // figures.toml or studies.toml
// first_seed picks the realisation: run k of each point gets seed first_seed + k - 1.
// A control of a figure: the figure's scans with the paper's mechanism removed (figures.toml:
// [[figN.control]] name, removes, sentence, scenes = { "figure's scene" = "control's scene" }).
struct Control {
  std::string name;
  std::string removes;   // what the control scenes take away
  std::string sentence;  // the paper's sentence naming that mechanism
  std::map<std::string, std::string> scenes;
};
std::vector<Control> figure_controls(const std::string& id, const PlanPaths& paths);
// A control's tables sit beside the figure's, in <data_dir>/control-<name>/.
std::string control_data_dir(const std::string& data_dir, const std::string& control);
// The profile a profile extends ("" when none): its committed outcomes stand for the profile's
// where it has none of its own.
std::string profile_base(const std::string& profile, const PlanPaths& paths);

// control: "" for the figure, or one of figure_controls(id)'s names (its scenes replace the
// figure's; everything else, the profile's overrides and the seeds included, is the figure's).
FigurePlan plan_figure(const std::string& id, const std::string& profile, const PlanPaths& paths,
                       std::int64_t first_seed = 1, const std::string& control = "");

// Cache layout: <cache_dir>/<hash>.toml (the scene), .h5 (the run), .log (its progress).
std::string run_scene_path(const PlanPaths& paths, const RunSpec& run);
std::string run_file_path(const PlanPaths& paths, const RunSpec& run);
std::string run_log_path(const PlanPaths& paths, const RunSpec& run);

// Writes text to path whole or not at all (a temporary of this process's, renamed): another
// granseg-figure on the same cache, or a granseg it started, may be reading the file.
void write_atomically(const std::string& path, const std::string& text);

}  // namespace granseg::figures
