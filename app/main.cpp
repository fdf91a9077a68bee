// The `granseg` command: configuration and files at the edge, the engine in the middle.
#include <hdf5.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "analysis/insitu.hpp"
#include "analysis/measures.hpp"
#include "app/analysis_commands.hpp"
#include "sim/engine.hpp"
#include "sim/granseg_version.hpp"
#include "sim/h5md_writer.hpp"
#include "sim/initial.hpp"
#include "sim/run_lock.hpp"
#include "sim/scene.hpp"
#include "sim/storage.hpp"

namespace {

using namespace granseg;
using Clock = std::chrono::steady_clock;

struct RunArgs {
  std::string scene_path, output;
  std::int64_t seed = -1;
  double duration = -1;
  double checkpoint_every = 0;  // simulated s; 0 = duration / 50
  double skin = 0;              // m; 0 = engine default
  bool output_given = false;    // -o on the command line (an empty name is refused, not defaulted)
  bool reference = false, resume = false, quiet = false, force = false;
  std::string measure;                              // in-situ measures, comma list (analysis/insitu.hpp)
  std::string author = H5mdWriter::kDefaultAuthor;  // H5MD's /h5md/author/name
};

// The run file: -o, or <scene>.h5 in the working directory when -o is not given.
std::string run_file_of(const RunArgs& a) {
  return a.output_given ? a.output : std::filesystem::path(a.scene_path).stem().string() + ".h5";
}

// Makes the output's directories (as the README's `-o runs/c060.h5` expects of a fresh clone)
// and takes the output's lock, since a second run to the same file would write the same .part.
// False if another run holds it.
bool claim_output(const std::string& out, RunLock& lock) {
  const std::filesystem::path directory = std::filesystem::path(out).parent_path();
  if (!directory.empty()) std::filesystem::create_directories(directory);
  switch (lock.try_acquire(out)) {
    case RunLock::Outcome::kHeld: return true;
    case RunLock::Outcome::kUnsupported:
      std::fprintf(stderr,
                   "granseg: warning: this file system keeps no locks (%s): a second run to %s would not be stopped\n",
                   RunLock::lock_path(out).c_str(), out.c_str());
      return true;
    case RunLock::Outcome::kBusy: break;
  }
  std::fprintf(stderr,
               "granseg: error: another granseg is writing %s (it holds %s); wait for it to end, or write elsewhere\n",
               out.c_str(), RunLock::lock_path(out).c_str());
  return false;
}

// A command line that cannot be carried out (exit 2, as a bad scene).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The run file must be a file: found out before simulating, not when its .part is renamed over
// whatever the name holds at the end. Nothing but a regular file is replaced (not a FIFO, a device
// or a directory), and never the scene or a file it extends.
void check_output_path(const std::string& out, const Scene& scene) {
  if (out.empty()) throw UsageError("-o \"\": the run file needs a name (leave -o out for <scene>.h5)");
  if (out.back() == '/') throw UsageError("-o " + out + ": the run file needs a file name, not a directory");
  namespace fs = std::filesystem;
  for (const std::string& path : {out, H5mdWriter::part_path(out), H5mdWriter::checkpoint_path(out)}) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) continue;
    if (fs::is_directory(status))
      throw UsageError("-o " + out + ": " + path + " is a directory; give the run file's name");
    if (!fs::is_regular_file(status))
      throw UsageError("-o " + out + ": " + path +
                       " exists and is not a regular file (a FIFO, device or socket); a run replaces only regular "
                       "files: give another name");
    for (const std::string& input : scene.files)
      if (fs::equivalent(path, input, ec))
        throw UsageError("-o " + out + ": " + path + " is the scene " + input +
                         (input == scene.files.front() ? "" : " (extended by " + scene.files.front() + ")") +
                         ", which the run would replace: give another name");
  }
}

// What a scene asks of the machine, refused beyond stated bounds unless --force: a value that is
// valid on its own (a mass of 5e-324 kg, t_takedata = 1e-300 s) can ask for a run that never
// ends or fills the disk. The bounds are far beyond every paper scene (the dearest, Fig. 15 at
// the paper's interval, has 3.7e7 update windows).
constexpr double kMaxWindows = 1e9, kMaxFrames = 1e8, kMaxOutputBytes = 1e11;

void check_cost(const Scene& s, const std::string& measures) {
  const double windows = s.timing.duration / (0.5 * s.timing.t_minupdate);
  const double initial_windows = initial_condition_windows(s);
  const double frames = s.timing.duration / s.timing.t_takedata;
  const int insitu = measures.empty() ? 0 : analysis::scalar_measure_count(analysis::parse_insitu_measures(measures));
  const double bytes = H5mdWriter::estimated_bytes(s, insitu);
  char m[512];
  if (!(initial_windows <= kMaxWindows))
    std::snprintf(m, sizeof m,
                  "%s: key 'initial.equilibration_time' = %.3g s asks the initial condition for %.3g update windows, "
                  "beyond %.0e; lower it, or run with --force",
                  s.source.c_str(), s.initial.equilibration_time, initial_windows, kMaxWindows);
  else if (!(windows <= kMaxWindows))
    std::snprintf(m, sizeof m,
                  "%s: timing.duration / (t_minupdate / 2) = %.3g update windows (t_minupdate = %.3g s), beyond %.0e; "
                  "check the masses and dampings (tau = m / gamma), or run with --force",
                  s.source.c_str(), windows, s.timing.t_minupdate, kMaxWindows);
  else if (!(frames <= kMaxFrames))
    std::snprintf(
        m, sizeof m,
        "%s: timing.duration / t_takedata = %.3g frames, beyond %.0e; raise timing.t_takedata, or run with --force",
        s.source.c_str(), frames, kMaxFrames);
  else if (!(bytes <= kMaxOutputBytes))
    std::snprintf(m, sizeof m,
                  "%s: the run file would hold about %.3g GB (positions, velocities and each frame's observables), "
                  "beyond %.0f GB; raise "
                  "timing.position_every or timing.t_takedata, or run with --force",
                  s.source.c_str(), bytes / 1e9, kMaxOutputBytes / 1e9);
  else
    return;
  throw UsageError(m);
}

// Simulated seconds between checkpoints: --checkpoint-every, or duration / 50, never below one
// update window (a shorter one would checkpoint every window; one below the time's own
// resolution would never advance).
double checkpoint_interval(double requested, double duration, double update_window) {
  if (requested > 0 && requested < update_window) {
    char m[256];
    std::snprintf(m, sizeof m,
                  "--checkpoint-every %.3g s is shorter than one update window (t_minupdate / 2 = %.3g s): "
                  "allowed >= %.3g s",
                  requested, update_window, update_window);
    throw UsageError(m);
  }
  return requested > 0 ? requested : std::max(duration / 50, update_window);
}

// The neighbour skin is tuning: beyond the box's smaller side every disk already neighbours every
// other, and larger values only lose precision (a squared skin past the doubles' range).
void check_skin(double skin, const Scene& scene) {
  const double most = std::min(scene.box.length_x, scene.box.length_y);
  if (skin > most) {
    char m[256];
    std::snprintf(m, sizeof m, "--skin %.3g m is out of range: allowed (0, %.3g] m, the box's smaller side", skin,
                  most);
    throw UsageError(m);
  }
}

int run(const RunArgs& a) {
  Scene scene = load_scene(a.scene_path);
  if (a.seed >= 0) scene.seed = static_cast<std::uint64_t>(a.seed);
  if (a.duration > 0) scene.timing.duration = a.duration;
  const std::string out = run_file_of(a);
  check_output_path(out, scene);
  if (!a.force) check_cost(scene, a.measure);
  check_skin(a.skin, scene);
  // Checked before any file is made: an update window is t_minupdate / 2 (Engine::update_window).
  const double chunk = checkpoint_interval(a.checkpoint_every, scene.timing.duration, 0.5 * scene.timing.t_minupdate);
  // Held until the run file is complete or the run has failed.
  RunLock lock;
  if (!claim_output(out, lock)) return RunLock::kBusyExitCode;
  EngineOptions options;
  options.reference_path = a.reference;
  options.skin = a.skin;

  Checkpoint cp;
  std::optional<H5mdWriter> writer;
  std::optional<Engine> engine;
  if (a.resume) {
    writer.emplace(H5mdWriter::resume(out, scene, &cp, a.measure));
    engine.emplace(scene, cp, options);
    std::fprintf(stderr, "granseg: resuming %s at t = %.6g s\n", out.c_str(), engine->time());
  } else {
    // The initial condition of a large scene takes a while (compression, equilibration): say so.
    const auto setup = Clock::now();
    if (!a.quiet)
      std::fprintf(stderr, "granseg: making the initial condition (%d particles)...\n", scene.particle_count());
    ParticleState initial = make_initial_state(scene);
    if (!a.quiet)
      std::fprintf(stderr, "granseg: initial condition made in %.1f s\n",
                   std::chrono::duration<double>(Clock::now() - setup).count());
    writer.emplace(out, scene, initial, a.measure, a.author);
    engine.emplace(scene, std::move(initial), options);
  }
  analysis::RunObserver observer(scene, a.measure, *writer);
  const double duration = scene.timing.duration;
  const auto start = Clock::now();
  const double t0 = engine->time();
  const std::uint64_t events0 = engine->observables().events;
  try {
    while (engine->time() < duration) {
      const double before = engine->time();
      engine->run_until(std::min(duration, before + chunk), observer);
      if (!(engine->time() > before))  // a loop that cannot advance must stop, not spin
        throw std::runtime_error("simulated time did not advance past t = " + std::to_string(before) + " s");
      writer->write_checkpoint(engine->checkpoint());
      if (!a.quiet) {
        const double wall = std::chrono::duration<double>(Clock::now() - start).count();
        const double done = engine->time() - t0;
        const double rate = done / std::max(wall, 1e-9);
        std::fprintf(stderr, "granseg: t = %.4g / %.4g s  %.3g sim s/wall s  %.3g events/wall s  ETA %.0f s\n",
                     engine->time(), duration, rate, (engine->observables().events - events0) / std::max(wall, 1e-9),
                     (duration - engine->time()) / std::max(rate, 1e-12));
      }
    }
  } catch (const CollapseError&) {
    writer.reset();
    H5mdWriter::remove_unfinished(out);
    throw;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  writer->finish(wall);
  const Observables& totals = engine->observables();
  std::fprintf(stderr,
               "granseg: wrote %s (%.6g s simulated in %.2f s wall, %llu events = %.4g per simulated s, %llu windows, "
               "%llu list rebuilds)\n",
               out.c_str(), engine->time(), wall, static_cast<unsigned long long>(totals.events),
               engine->time() > 0 ? static_cast<double>(totals.events) / engine->time() : 0.0,
               static_cast<unsigned long long>(totals.windows), static_cast<unsigned long long>(totals.rebuilds));
  return 0;
}

int info(const std::string& path) {
  const Scene s = load_scene(path);
  std::printf("%s", scene_to_toml(s).c_str());
  std::printf("# N_c = %d, N_p = %d, C = %.4f, tau_c = %.4g s, tau_p = %.4g s, t_minupdate = %.4g s\n",
              s.species[kC].count, s.species[kP].count, s.compacity(), s.species[kC].relaxation_time(),
              s.species[kP].relaxation_time(), s.timing.t_minupdate);
  return 0;
}

// CLI11's own PositiveNumber names its bound as 309 digits; this says what is allowed.
CLI::Validator positive(const std::string& unit) {
  return CLI::Validator(
      [unit](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != 0 || !(v > 0) || !std::isfinite(v))
          return "'" + text + "' is not allowed (a positive number of " + unit + ")";
        return std::string();
      },
      "POSITIVE");
}

CLI::Validator seed_range() {
  return CLI::Validator(
      [](std::string& text) {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || text.size() > 19 || std::stoull(text) > (1ull << 62))
          return "'" + text + "' is not allowed (integers 0 ... 4611686018427387904, as the scene's seed)";
        return std::string();
      },
      "SEED");
}

// Command-line errors exit 2, as bad scenes do (CLI11's own codes are 100 and up); a word that
// is no subcommand is named.
int parse_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == word;
    }
    if (!known) {
      std::fprintf(stderr, "granseg: error: unknown command '%s' (commands: %s)\n", word.c_str(), names.c_str());
      return 2;
    }
  }
  app.exit(e);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  // Files are closed by the code that opened them. HDF5's own exit handler would close again
  // what failed to close (a .part on a full disk) and crash (SIGSEGV in H5F__close_cb): without
  // it, such a file is left as a kill leaves it, and the exit code stays the documented one.
  H5dont_atexit();
  // HDF5's own error stack (tens of kilobytes for one failed write) is not for users: each call
  // that fails is reported by the code that made it, in a line.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  CLI::App app{"granseg: event-driven simulation of Ehrhardt, Stephenson & Reis, PRE 71, 041301 (2005)"};
  app.set_version_flag("--version",
                       std::string(GRANSEG_VERSION) + " (model " + std::to_string(GRANSEG_MODEL_VERSION) + ")");
  app.require_subcommand(1);
  RunArgs ra;
  auto* run_cmd = app.add_subcommand("run", "simulate a scene and write an H5MD run file");
  run_cmd->add_option("scene", ra.scene_path, "scene file (TOML), e.g. paper_params/table1.toml")
      ->required()
      ->check(CLI::ExistingFile);
  auto* output_opt = run_cmd->add_option("-o,--output", ra.output, "run file (default: <scene>.h5)");
  // The scene file's range for seeds; a larger number is refused, not clamped.
  run_cmd->add_option("--seed", ra.seed, "override the scene's seed (0 ... 2^62)")->check(seed_range());
  run_cmd->add_option("--duration", ra.duration, "override timing.duration, s")->check(positive("s"));
  run_cmd->add_option("--checkpoint-every", ra.checkpoint_every, "simulated s between checkpoints/progress lines")
      ->check(positive("s"));
  run_cmd->add_option("--skin", ra.skin, "neighbour-list skin, m (tuning; results do not depend on it)")
      ->check(positive("m"));
  run_cmd
      ->add_option("--measure", ra.measure,
                   "measure on every frame into /observables: comma list of W, area, temperature")
      ->check(app::insitu_measure_validator());
  run_cmd->add_option("--author", ra.author, "the run file's H5MD author (/h5md/author/name)")->capture_default_str();
  run_cmd->add_flag("--reference", ra.reference, "use the slow reference path (all pairs, sorted list)");
  run_cmd->add_flag("--resume", ra.resume, "continue from <output>.part");
  run_cmd->add_flag("-q,--quiet", ra.quiet, "no progress lines");
  run_cmd->add_flag("--force", ra.force,
                    "run a scene beyond the bounds on update windows (1e9), frames (1e8) and output (100 GB)");
  std::string info_path;
  auto* info_cmd = app.add_subcommand("info", "print the resolved scene and derived quantities");
  info_cmd->add_option("scene", info_path, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  app::AnalysisCommands analysis_cmds(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return parse_error(app, e, argc, argv); }
  try {
    ra.output_given = output_opt->count() > 0;
    if (*run_cmd) return run(ra);
    if (*info_cmd) return info(info_path);
    if (analysis_cmds.parsed()) return analysis_cmds.run();
  } catch (const SceneError& e) {
    std::fprintf(stderr, "granseg: error: %s\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "granseg: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {  // analyze, fit, export: an option or input they cannot use
    std::fprintf(stderr, "granseg: error: %s\n", e.what());
    return 2;
  } catch (const StorageError& e) {
    const bool resumable = std::filesystem::exists(H5mdWriter::checkpoint_path(run_file_of(ra)));
    std::fprintf(stderr, "granseg: error: %s; %s\n", e.what(),
                 resumable
                     ? "the run is kept up to its last checkpoint: make room, then run the same command with --resume"
                     : "no checkpoint was written yet: make room, then run it again");
    return 1;
  } catch (const CollapseError& e) {
    std::fprintf(stderr, "granseg: error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granseg: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
