// Runs the engine for every run of a plan that the cache lacks: `granseg run` child processes,
// up to `jobs` at a time, each logging to its cache entry; a line per run started and finished
// with its wall time, and the engines' own progress every few seconds while they run.
#pragma once
#include <string>
#include <vector>

#include "figures/pipeline/plan.hpp"

namespace granseg::figures {

struct RunnerOptions {
  std::string granseg;  // path of the granseg executable
  int jobs = 1;
  std::string insitu_measures;  // passed to `granseg run --measure`
  // "local": child processes here; "slurm": one job array through `sbatch --wait`, `jobs` tasks
  // at a time, for sweeps that outgrow one machine (the cache folder must be shared).
  std::string launcher = "local";
};

// Returns the number of runs simulated (0 when everything was cached). Throws PlanError naming
// the run and its log when a run fails.
int run_missing(const std::vector<const RunSpec*>& runs, const PlanPaths& paths, const RunnerOptions& options);

// True when the cache holds a run file at `run`'s key (see stale_reason for whether it is one).
bool is_cached(const PlanPaths& paths, const RunSpec& run);
// The in-situ measures every figure run records (figure_data reads W from /observables/W).
inline constexpr const char* kFigureInsituMeasures = "W";

// Why the file at `run`'s key cannot stand for the run ("" when it can, or when there is none):
// unreadable, not complete, made by another model version, of another scene (another seed, say:
// a file copied over the key), without one of `insitu_measures`, or damaged
// (analysis::run_file_damage: checksums, values, series lengths; read once, then trusted while a
// stamp <file>.verified records its size and time). run_missing moves such a file aside
// (<file>.stale) with a warning naming it and runs the run again.
std::string stale_reason(const PlanPaths& paths, const RunSpec& run, const std::string& insitu_measures);
// The stamp beside a run file that passed run_file_damage.
std::string verified_stamp_path(const std::string& run_file);

}  // namespace granseg::figures
