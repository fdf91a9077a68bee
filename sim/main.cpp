// The `granseg` command: configuration and files at the edge, the engine in the middle.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "engine.hpp"
#include "granseg_version.hpp"
#include "h5md_writer.hpp"
#include "initial.hpp"
#include "insitu.hpp"
#include "run_lock.hpp"
#include "scene.hpp"

namespace {

using namespace granseg;
using Clock = std::chrono::steady_clock;

struct RunArgs {
  std::string scene_path, output;
  std::int64_t seed = -1;
  double duration = -1;
  double checkpoint_every = 0;  // simulated s; 0 = duration / 50
  double skin = 0;              // m; 0 = engine default
  bool reference = false, resume = false, quiet = false;
  std::string measure;          // in-situ measures, comma list (analysis/insitu.hpp)
};

// Makes the output's directories (as the README's `-o runs/c060.h5` expects of a fresh clone)
// and takes the output's lock, since a second run to the same file would write the same .part.
// False if another run holds it.
bool claim_output(const std::string& out, RunLock& lock) {
  const std::filesystem::path directory = std::filesystem::path(out).parent_path();
  if (!directory.empty()) std::filesystem::create_directories(directory);
  switch (lock.try_acquire(out)) {
    case RunLock::Outcome::kHeld:
      return true;
    case RunLock::Outcome::kUnsupported:
      std::fprintf(stderr, "granseg: warning: this file system keeps no locks (%s): a second run to %s would not be stopped\n",
                   RunLock::lock_path(out).c_str(), out.c_str());
      return true;
    case RunLock::Outcome::kBusy:
      break;
  }
  std::fprintf(stderr, "granseg: error: another granseg is writing %s (it holds %s); wait for it to end, or write elsewhere\n",
               out.c_str(), RunLock::lock_path(out).c_str());
  return false;
}

int run(const RunArgs& a) {
  Scene scene = load_scene(a.scene_path);
  if (a.seed >= 0) scene.seed = static_cast<std::uint64_t>(a.seed);
  if (a.duration > 0) scene.timing.duration = a.duration;
  const std::string out = a.output.empty() ? std::filesystem::path(a.scene_path).stem().string() + ".h5" : a.output;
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
    ParticleState initial = make_initial_state(scene);
    writer.emplace(out, scene, initial, a.measure);
    engine.emplace(scene, std::move(initial), options);
  }
  analysis::RunObserver observer(scene, a.measure, *writer);
  const double duration = scene.timing.duration;
  const double chunk = a.checkpoint_every > 0 ? a.checkpoint_every : duration / 50;
  const auto start = Clock::now();
  const double t0 = engine->time();
  const std::uint64_t events0 = engine->observables().events;
  try {
    while (engine->time() < duration) {
      engine->run_until(std::min(duration, engine->time() + chunk), observer);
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
  std::fprintf(stderr, "granseg: wrote %s (%.6g s simulated in %.2f s wall, %llu events = %.4g per simulated s, %llu windows, %llu list rebuilds)\n",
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granseg: event-driven simulation of Ehrhardt, Stephenson & Reis, PRE 71, 041301 (2005)"};
  app.set_version_flag("--version", std::string(GRANSEG_VERSION) + " (model " + std::to_string(GRANSEG_MODEL_VERSION) + ")");
  app.require_subcommand(1);
  RunArgs ra;
  auto* run_cmd = app.add_subcommand("run", "simulate a scene and write an H5MD run file");
  run_cmd->add_option("scene", ra.scene_path, "scene file (TOML), e.g. paper_params/table1.toml")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("-o,--output", ra.output, "run file (default: <scene>.h5)");
  run_cmd->add_option("--seed", ra.seed, "override the scene's seed")->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--duration", ra.duration, "override timing.duration, s")->check(CLI::PositiveNumber);
  run_cmd->add_option("--checkpoint-every", ra.checkpoint_every, "simulated s between checkpoints/progress lines")->check(CLI::PositiveNumber);
  run_cmd->add_option("--skin", ra.skin, "neighbour-list skin, m (tuning; results do not depend on it)")->check(CLI::PositiveNumber);
  run_cmd->add_option("--measure", ra.measure, "measure on every frame into /observables: comma list of W, area, temperature")
      ->check(analysis::insitu_measure_validator());
  run_cmd->add_flag("--reference", ra.reference, "use the slow reference path (all pairs, sorted list)");
  run_cmd->add_flag("--resume", ra.resume, "continue from <output>.part");
  run_cmd->add_flag("-q,--quiet", ra.quiet, "no progress lines");
  std::string info_path;
  auto* info_cmd = app.add_subcommand("info", "print the resolved scene and derived quantities");
  info_cmd->add_option("scene", info_path, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  analysis::AnalysisCommands analysis_cmds(app);
  CLI11_PARSE(app, argc, argv);
  try {
    if (*run_cmd) return run(ra);
    if (*info_cmd) return info(info_path);
    if (analysis_cmds.parsed()) return analysis_cmds.run();
  } catch (const SceneError& e) {
    std::fprintf(stderr, "granseg: error: %s\n", e.what());
    return 2;
  } catch (const CollapseError& e) {
    std::fprintf(stderr, "granseg: error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granseg: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
