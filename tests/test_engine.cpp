// Engine behaviour: collapse and the TC model, no overlaps, determinism, the reference path and
// resuming from a checkpoint.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "sim/engine.hpp"
#include "sim/h5md_writer.hpp"
#include "sim/initial.hpp"
#include "sim/neighbours.hpp"
#include "sim/run_lock.hpp"
#include "tests/invariants.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;
using namespace granseg::testing;

namespace {

// p's only, densely packed, r_pp = 0.1: the classic set-up for inelastic collapse.
Scene dense_inelastic_p(bool tc_model) {
  Scene s = standard_scene(0.02, 0.02, 0, 0, 0.3);
  s.species[kP].count = static_cast<int>(0.78 * 0.02 * 0.02 / (M_PI * 5.4e-4 * 5.4e-4));
  s.tray.driving = false;
  s.timing.tc_model = tc_model;
  s.timing.t_takedata = 0.1;
  return s;
}

bool same_state(const ParticleState& a, const ParticleState& b) {
  return a.x == b.x && a.y == b.y && a.vx == b.vx && a.vy == b.vy && a.t_vel == b.t_vel;
}

using Loop = EngineOptions::ForceFreeLoop;
EngineOptions options_for(Loop loop, bool reference_path = false) {
  EngineOptions o;
  o.force_free_loop = loop;
  o.reference_path = reference_path;
  return o;
}

// Runs the scene to its end twice from the same start, with `one` and with `other`.
struct TwoRuns {
  Engine usual, other;
};
TwoRuns run_with(const Scene& s, const EngineOptions& one, const EngineOptions& other) {
  const ParticleState initial = make_initial_state(s);
  TwoRuns both{Engine(s, initial, one), Engine(s, initial, other)};
  NullObserver none;
  both.usual.run_until(s.timing.duration, none);
  both.other.run_until(s.timing.duration, none);
  return both;
}
// The fast path and the reference path, both in the given loop for a scene without forces.
TwoRuns run_both_paths(const Scene& s, Loop loop = Loop::kAdaptiveWindows) {
  return run_with(s, options_for(loop), options_for(loop, true));
}
// A scene without forces in `loop` and in windows of t_minupdate/2.
TwoRuns run_against_scene_windows(const Scene& s, Loop loop) {
  return run_with(s, options_for(loop), options_for(Loop::kSceneWindows));
}

// Runs the scene to t_end in one go, and again stopped at t_split and resumed from a checkpoint.
struct WholeAndResumed {
  Engine whole, resumed;
};
WholeAndResumed run_whole_and_resumed(const Scene& s, double t_split, double t_end, const EngineOptions& o = {}) {
  const ParticleState initial = make_initial_state(s);
  NullObserver none;
  Engine whole(s, initial, o), first(s, initial, o);
  whole.run_until(t_end, none);
  first.run_until(t_split, none);
  Engine resumed(s, first.checkpoint(), o);
  resumed.run_until(t_end, none);
  return {std::move(whole), std::move(resumed)};
}

}  // namespace

TEST(Collapse, WithoutTheTcModelTheEngineStopsWithAnErrorNamingTimeAndParticles) {
  const Scene s = dense_inelastic_p(false);
  Engine engine(s, make_initial_state(s));
  NullObserver none;
  try {
    engine.run_until(s.timing.duration, none);
    FAIL() << "expected inelastic collapse";
  } catch (const CollapseError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("Most active particles: #"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Enable the TC model (timing.tc_model = true)"), std::string::npos) << msg;
  }
}

// The advice follows the scene: with the TC model on, enabling it is no remedy. A collapse with
// the model on needs a limit of events a window below what the TC model's elastic collisions
// leave: one event per particle.
TEST(Collapse, WithTheTcModelOnTheAdviceDoesNotAskToEnableIt) {
  Scene s = dense_inelastic_p(true);
  s.timing.max_events_per_particle_per_window = 0.5;
  Engine engine(s, make_initial_state(s));
  NullObserver none;
  try {
    engine.run_until(s.timing.duration, none);
    FAIL() << "expected the event limit to stop the run";
  } catch (const CollapseError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find("Enable the TC model"), std::string::npos) << msg;
    EXPECT_NE(msg.find("The TC model is on (timing.t_icolmin = "), std::string::npos) << msg;
  }
}

TEST(Collapse, TheTcModelRunsTheSameSceneThrough) {
  const Scene s = dense_inelastic_p(true);
  Engine engine(s, make_initial_state(s));
  NullObserver none;
  EXPECT_NO_THROW(engine.run_until(s.timing.duration, none));
  EXPECT_GE(engine.time(), s.timing.duration);
  expect_engine_invariants(engine, s);
}

TEST(StandardScene, NoOverlapAtCompacity074AndReplayIsBitIdentical) {
  // Quarter tray, N_c = 400, N_p = 2500 (C = 0.740, docs/paper.md).
  Scene s = standard_scene(0.09, 0.045, 400, 2500, 0.5);
  s.initial.generator = InitialGenerator::kPaperReplicas;  // as the paper starts its runs
  ASSERT_NEAR(s.compacity(), 0.740, 0.001);
  const ParticleState initial = make_initial_state(s);
  Engine a(s, initial), b(s, initial);
  NullObserver none;
  for (double t = 0.1; t <= 0.5 + 1e-9; t += 0.1) {
    a.run_until(t, none);
    // Contact is computed to round-off: 1e-12 m is a millionth of a radius.
    ASSERT_LE(a.max_overlap(), 1e-12) << "t = " << a.time();
  }
  b.run_until(0.5, none);
  EXPECT_TRUE(same_state(a.state(), b.state()));
  EXPECT_GT(a.observables().collisions[kCP], 1000u);
  expect_engine_invariants(a, s);
}

TEST(ReferencePath, FastAndReferencePathsGiveBitIdenticalTrajectories) {
  const Scene s = standard_scene(0.03, 0.015, 40, 250, 0.2);
  const auto [fast, slow] = run_both_paths(s);
  EXPECT_TRUE(same_state(fast.state(), slow.state()));
  EXPECT_EQ(fast.observables().collisions, slow.observables().collisions);
  EXPECT_GT(fast.observables().collisions[kPP], 100u);
  expect_engine_invariants(fast, s);
  expect_engine_invariants(slow, s);
}

TEST(ReferencePath, ElasticGasAgreesBitForBit) {
  const Scene s = elastic_gas(300, 0.5, 5.0);
  const auto [fast, slow] = run_both_paths(s);
  EXPECT_TRUE(same_state(fast.state(), slow.state()));
  expect_engine_invariants(fast, s);
  // Elastic disks and static elastic walls, no Langevin forces: the kinetic energy is conserved.
  Engine start(s, make_initial_state(s));
  EXPECT_NEAR(kinetic_energy(fast, s), kinetic_energy(start, s), 1e-9 * kinetic_energy(start, s));
}

// The AVX-512 scan of the neighbour rows must keep exactly the partners the scalar loop keeps:
// both species, rows longer and shorter than eight, the collision partner skipped, in update
// windows and in adaptive windows.
TEST(VectorScan, GivesTheSameBitsAsTheScalarScan) {
  if (!vector_scan_available()) GTEST_SKIP() << "no AVX-512 F and VL on this CPU (or in this build)";
  // Update windows (the standard scene, and the elastic gas in scene windows) and adaptive windows.
  for (Loop loop : {Loop::kAdaptiveWindows, Loop::kSceneWindows}) {
    EngineOptions scalar = options_for(loop);
    scalar.vector_scan = false;
    for (const Scene& s : {standard_scene(0.03, 0.015, 40, 250, 0.2), elastic_gas(300, 0.6, 5.0)}) {
      const auto [vector, plain] = run_with(s, options_for(loop), scalar);
      EXPECT_TRUE(same_state(vector.state(), plain.state())) << s.source << " loop " << static_cast<int>(loop);
      EXPECT_EQ(vector.observables().collisions, plain.observables().collisions) << s.source;
      EXPECT_GT(vector.observables().events, 1000u) << s.source;
    }
  }
}

TEST(Checkpoint, ResumingContinuesBitIdentically) {
  for (RandomStreamKind stream : {RandomStreamKind::kGslMt19937, RandomStreamKind::kBoostMt19937_64}) {
    Scene s = standard_scene(0.03, 0.015, 40, 250, 0.2);
    s.random_stream = stream;
    const auto [whole, resumed] = run_whole_and_resumed(s, 0.1, 0.2);
    EXPECT_TRUE(same_state(whole.state(), resumed.state())) << "stream " << static_cast<int>(stream);
    expect_engine_invariants(resumed, s);
  }
}

TEST(Seeds, TheTwoRandomStreamsGiveDifferentRealisations) {
  Scene s = standard_scene(0.03, 0.015, 40, 250, 0.05);
  const ParticleState initial = make_initial_state(s);
  s.random_stream = RandomStreamKind::kBoostMt19937_64;
  Engine a(s, initial);
  s.random_stream = RandomStreamKind::kGslMt19937;
  Engine b(s, initial);
  NullObserver none;
  a.run_until(0.05, none);
  b.run_until(0.05, none);
  EXPECT_FALSE(same_state(a.state(), b.state()));
}

TEST(Seeds, DifferentSeedsGiveDifferentTrajectories) {
  Scene s = standard_scene(0.03, 0.015, 40, 250, 0.05);
  const ParticleState initial = make_initial_state(s);
  Engine a(s, initial);
  s.seed = 2;
  Engine b(s, initial);
  NullObserver none;
  a.run_until(0.05, none);
  b.run_until(0.05, none);
  EXPECT_FALSE(same_state(a.state(), b.state()));
}

TEST(VelocityUpdate, FirstOrderSchemeRunsAndStaysCloseToExactInTemperature) {
  // Free p's: the first-order update's stationary variance is sigma^2/(m gamma) / (1 - dt/(2 tau))
  // for dt = t_minupdate/2 = 0.005 tau: 0.25% above the exact value, below the 4% sampling error here.
  Scene s = standard_scene(4.0, 4.0, 0, 500, 0.5);
  s.species[kP].radius = 1e-10;
  s.timing.velocity_update = VelocityUpdate::kFirstOrder;
  Engine e(s, make_initial_state(s));
  NullObserver none;
  e.run_until(0.5, none);
  double v2 = 0;
  for (double v : e.state().vy) v2 += v * v;
  v2 /= 500;
  const double expected = 1e-14 / (5.2e-7 * 1e-5);
  EXPECT_NEAR(v2 / expected, 1.0, 4 * std::sqrt(2.0 / 500));
}

namespace {

// Compares every list with a brute-force look at all centres (symmetric, complete, nothing out
// of reach, the upper parts above their particle) and returns the number of pairs in reach.
std::size_t expect_lists_hold_pairs_in_reach(const ShellLists& lists, const std::vector<double>& cx,
                                             const std::vector<double>& cy, const std::vector<std::uint8_t>& sp,
                                             const std::vector<double>& radius, double shell) {
  const int n = static_cast<int>(cx.size());
  std::size_t expected = 0, found = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<std::uint32_t> partners;
    lists.for_each_neighbour(static_cast<std::uint32_t>(i), [&](std::uint32_t j) { partners.push_back(j); });
    std::sort(partners.begin(), partners.end());
    std::vector<std::uint32_t> in_reach;
    for (int j = 0; j < n; ++j) {
      const double reach = radius[sp[i]] + radius[sp[j]] + 2 * shell;
      if (j != i && (cx[i] - cx[j]) * (cx[i] - cx[j]) + (cy[i] - cy[j]) * (cy[i] - cy[j]) < reach * reach)
        in_reach.push_back(static_cast<std::uint32_t>(j));
    }
    EXPECT_EQ(partners, in_reach) << "particle " << i;
    lists.for_each_upper_neighbour(static_cast<std::uint32_t>(i), [&](std::uint32_t j) {
      EXPECT_GT(j, static_cast<std::uint32_t>(i));
      ++found;
    });
    expected += in_reach.size();
  }
  EXPECT_EQ(2 * found, expected);
  return expected / 2;
}

}  // namespace

TEST(ShellLists, AfterManyRecentringsTheListsHoldExactlyThePairsInReach) {
  // Shells moved one at a time, as the fast path moves them, must leave the same lists as a
  // brute-force look at all centres.
  std::mt19937_64 gen(5);
  const int n = 800;
  const double lx = 0.06, ly = 0.03, shell = 1.5e-4;
  const std::vector<double> radius = {7.5e-4, 5.4e-4};
  std::uniform_real_distribution<double> ux(0, lx), uy(0, ly), step(-3 * shell, 3 * shell);
  std::vector<double> cx(n), cy(n);
  std::vector<std::uint8_t> sp(n);
  for (int i = 0; i < n; ++i) {
    cx[i] = ux(gen);
    cy[i] = uy(gen);
    sp[i] = i % 5 == 0 ? kC : kP;
  }
  ShellLists lists;
  lists.build(cx, cy, sp, {lx, ly, &radius}, shell);
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int k = 0; k < 20 * n; ++k) {
    const int i = pick(gen);
    cx[i] = std::clamp(cx[i] + step(gen), 0.0, lx);
    cy[i] = std::clamp(cy[i] + step(gen), 0.0, ly);
    lists.recentre(static_cast<std::uint32_t>(i), cx[i], cy[i]);
  }
  EXPECT_GT(expect_lists_hold_pairs_in_reach(lists, cx, cy, sp, radius, shell), 500u);
}

TEST(ShellLists, ShellsCrowdedIntoOneCellAndOutAgainAreAllListed) {
  // The cells hold their members in blocks sized for the fullest cell at the build: sixty
  // shells moved into one cell make the blocks widen (several times), and moved out again they
  // must leave no trace in the old cell.
  std::mt19937_64 gen(9);
  const int n = 300;
  const double lx = 0.06, ly = 0.03, shell = 1.5e-4;
  const std::vector<double> radius = {7.5e-4, 5.4e-4};
  std::uniform_real_distribution<double> ux(0, lx), uy(0, ly), near(0.0301, 0.0306);
  std::vector<double> cx(n), cy(n);
  std::vector<std::uint8_t> sp(n);
  for (int i = 0; i < n; ++i) {
    cx[i] = ux(gen);
    cy[i] = uy(gen);
    sp[i] = i % 5 == 0 ? kC : kP;
  }
  ShellLists lists;
  lists.build(cx, cy, sp, {lx, ly, &radius}, shell);
  for (int i = 0; i < 60; ++i) {
    cx[i] = near(gen);
    cy[i] = near(gen) - 0.015;
    lists.recentre(static_cast<std::uint32_t>(i), cx[i], cy[i]);
  }
  // All sixty lie within 0.7 mm of each other, so each pair of them is in reach.
  EXPECT_GE(expect_lists_hold_pairs_in_reach(lists, cx, cy, sp, radius, shell), 60u * 59 / 2);
  for (int i = 0; i < 60; i += 2) {
    cx[i] = ux(gen);
    cy[i] = uy(gen);
    lists.recentre(static_cast<std::uint32_t>(i), cx[i], cy[i]);
  }
  EXPECT_GE(expect_lists_hold_pairs_in_reach(lists, cx, cy, sp, radius, shell), 30u * 29 / 2);
}

// ---- scenes without Langevin forces: adaptive windows (the default) and scene windows ----
namespace {

// The same p's as dense_inelastic_p, without damping, noise, driving or moving walls.
Scene dense_inelastic_p_force_free(bool tc_model) {
  Scene s = dense_inelastic_p(tc_model);
  s.species[kP].damping = 0;
  s.species[kP].noise_x = s.species[kP].noise_y = 0;
  s.tray.end_walls_move = false;
  s.initial.velocity_rms = 0.05;  // m/s, the p's thermal speed in the standard scene
  return s;
}

double position_gap(const Engine& a, const Engine& b) {
  double gap = 0;
  const ParticleState &sa = a.state(), &sb = b.state();
  for (std::size_t i = 0; i < sa.size(); ++i)
    gap = std::max(
        {gap, std::abs(sa.x[i] + sa.vx[i] * (a.time() - sa.t_pos[i]) - (sb.x[i] + sb.vx[i] * (b.time() - sb.t_pos[i]))),
         std::abs(sa.y[i] + sa.vy[i] * (a.time() - sa.t_pos[i]) - (sb.y[i] + sb.vy[i] * (b.time() - sb.t_pos[i])))});
  return gap;
}

}  // namespace

TEST(ForceFree, AdaptiveWindowsFollowTheSceneWindowsCollisionForCollision) {
  // Elastic disks of diameter 1 m: the loops run the same collisions, and differ only by the
  // round-off of the windows' drifts (1e-16 m), which the collisions amplify about threefold per
  // 0.1 s here (measured up to t = 3 s): by t = 1 s (5 collisions per disk) it is ~1e-11 m.
  for (Loop loop : {Loop::kAdaptiveWindows}) {
    const auto [one, windowed] = run_against_scene_windows(elastic_gas(300, 0.5, 1.0), loop);
    EXPECT_EQ(one.observables().collisions, windowed.observables().collisions) << static_cast<int>(loop);
    EXPECT_GT(one.observables().collisions[kPP], 1000u);
    EXPECT_LT(position_gap(one, windowed), 1e-9) << static_cast<int>(loop);
    expect_engine_invariants(one, elastic_gas(300, 0.5, 1.0));
  }
}

TEST(ForceFree, AdaptiveWindowsFollowTheSceneWindowsWithInelasticDisksAndTheTcModel) {
  // Dense p's of radius 5.4e-4 m, r_pp = 0.1 with the TC model, over 0.03 s (19000 collisions):
  // the drifts' round-off grows to ~5e-15 m (measured), and the tolerance is 200 times that.
  Scene s = dense_inelastic_p_force_free(true);
  s.timing.duration = 0.03;
  for (Loop loop : {Loop::kAdaptiveWindows}) {
    const auto [one, windowed] = run_against_scene_windows(s, loop);
    EXPECT_EQ(one.observables().collisions, windowed.observables().collisions) << static_cast<int>(loop);
    EXPECT_LT(position_gap(one, windowed), 1e-12) << static_cast<int>(loop);
    expect_engine_invariants(one, s);
  }
}

TEST(ForceFree, ReferencePathAgreesBitForBitWithInelasticDisksAndTheTcModel) {
  Scene s = dense_inelastic_p_force_free(true);
  s.timing.duration = 0.1;
  for (Loop loop : {Loop::kAdaptiveWindows, Loop::kSceneWindows}) {
    const auto [fast, slow] = run_both_paths(s, loop);
    EXPECT_TRUE(same_state(fast.state(), slow.state())) << static_cast<int>(loop);
    EXPECT_EQ(fast.observables().collisions, slow.observables().collisions) << static_cast<int>(loop);
    EXPECT_GT(fast.observables().collisions[kPP], 1000u);
    expect_engine_invariants(fast, s);
  }
}

TEST(ForceFree, ResumingContinuesBitIdentically) {
  for (Loop loop : {Loop::kAdaptiveWindows, Loop::kSceneWindows})
    for (const Scene& s :
         {elastic_gas(300, 0.5, 2.0), elastic_gas(300, 0.1, 2.0), dense_inelastic_p_force_free(true)}) {
      const auto [whole, resumed] = run_whole_and_resumed(s, 0.1, 0.2, options_for(loop));
      EXPECT_TRUE(same_state(whole.state(), resumed.state())) << s.source << " loop " << static_cast<int>(loop);
      EXPECT_EQ(whole.observables().collisions, resumed.observables().collisions) << s.source;
      expect_engine_invariants(resumed, s);
    }
}

TEST(ForceFree, AdaptiveWindowsGrowWhereCollisionsAreRareWithinTheFlightLimit) {
  // A dilute gas (area fraction 0.05, a few hundredths of a collision per disk per 0.05 s
  // interval): the windows lengthen until the rms flight over one would pass the radius (0.5 m at
  // about 1.4 m/s: four intervals). A dense gas in intervals of 0.5 s (about three collisions per
  // disk each) keeps single intervals.
  const Scene dilute = elastic_gas(400, 0.05, 3.0, 0.05), dense = elastic_gas(400, 0.6, 3.0, 0.5);
  NullObserver none;
  Engine a(dilute, make_initial_state(dilute)), b(dense, make_initial_state(dense));
  a.run_until(2.0, none);
  b.run_until(2.0, none);
  EXPECT_GT(a.window_length(), a.update_window());
  double speed2 = 0;
  for (std::size_t i = 0; i < a.state().size(); ++i)
    speed2 += a.state().vx[i] * a.state().vx[i] + a.state().vy[i] * a.state().vy[i];
  EXPECT_LE(std::sqrt(speed2 / a.state().size()) * a.window_length(), 0.5);
  EXPECT_EQ(b.window_length(), b.update_window());
  expect_engine_invariants(a, dilute);
  expect_engine_invariants(b, dense);
}

TEST(ForceFree, InelasticCollapseStopsWithAnErrorAndTheTcModelRunsThrough) {
  for (Loop loop : {Loop::kAdaptiveWindows, Loop::kSceneWindows}) {
    const Scene s = dense_inelastic_p_force_free(false);
    Engine engine(s, make_initial_state(s), options_for(loop));
    NullObserver none;
    EXPECT_THROW(engine.run_until(s.timing.duration, none), CollapseError) << static_cast<int>(loop);
  }
  const Scene s = dense_inelastic_p_force_free(true);
  Engine engine(s, make_initial_state(s));
  NullObserver none;
  EXPECT_NO_THROW(engine.run_until(s.timing.duration, none));
  EXPECT_LE(engine.max_overlap(), 1e-12);
}

// ---- resuming a run file ----
namespace {

// A run file's path in the temporary folder, of this process: "<stem>_<pid>.h5".
std::string temporary_run_path(const std::string& stem) {
  return (std::filesystem::temp_directory_path() / (stem + "_" + std::to_string(::getpid()) + ".h5")).string();
}

// What a killed run leaves (a .part, not finished): frames to killed_at, a checkpoint at
// checkpoint_at. Returns the run file's path.
std::string part_of_killed_run(const Scene& s, const std::string& stem, double checkpoint_at = 0.02,
                               double killed_at = 0.02) {
  const std::string path = temporary_run_path(stem);
  const ParticleState initial = make_initial_state(s);
  H5mdWriter writer(path, s, initial);
  Engine e(s, initial);
  e.run_until(checkpoint_at, writer);
  writer.write_checkpoint(e.checkpoint());
  e.run_until(killed_at, writer);
  return path;
}

// Edits the checkpoint group of a run's checkpoint file in place.
template <class Edit>
void damage_checkpoint(const std::string& path, Edit edit) {
  hid_t f = H5Fopen(H5mdWriter::checkpoint_path(path).c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t g = H5Gopen2(f, "checkpoint", H5P_DEFAULT);
  edit(g);
  H5Gclose(g);
  H5Fclose(f);
}

std::string resume_error(const std::string& path, const Scene& s) {
  Checkpoint cp;
  try {
    H5mdWriter::resume(path, s, &cp);
  } catch (const std::runtime_error& e) { return e.what(); }
  return "";
}

// The length of a series in a run file.
hsize_t series_length(const std::string& file, const std::string& dataset) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  hid_t space = H5Dget_space(d);
  hsize_t dims[3] = {0, 0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return dims[0];
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(RunFileResume, ADamagedSeriesStopsTheResumeBeforeAnySeriesIsCut) {
  // A run killed after frames past its last checkpoint: a resume cuts every series back to the
  // checkpoint. With one observable's step array gone it must refuse, naming that array, and
  // leave the file as it was (positions first in the cutting order, so a resume that cut as it
  // went would have shortened them before meeting the damage).
  Scene s = standard_scene(0.03, 0.015, 20, 80, 0.1);
  s.timing.t_takedata = 0.005;
  const std::string path = part_of_killed_run(s, "granseg_resume_series", 0.01, 0.03);
  const std::string part = H5mdWriter::part_path(path);
  const hsize_t frames = series_length(part, "/particles/all/position/step");
  hid_t f = H5Fopen(part.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  std::vector<std::string> observables;
  hid_t obs = H5Gopen2(f, "observables", H5P_DEFAULT);
  H5Literate(
      obs, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &observables);
  ASSERT_FALSE(observables.empty());
  const std::string damaged = "/observables/" + observables.back() + "/step";
  H5Ldelete(obs, (observables.back() + "/step").c_str(), H5P_DEFAULT);
  H5Gclose(obs);
  H5Fclose(f);
  const std::string before = file_bytes(part);

  Checkpoint cp;
  std::string error;
  try {
    H5mdWriter::resume(path, s, &cp);
  } catch (const std::runtime_error& e) { error = e.what(); }
  EXPECT_NE(error.find("cannot resume from " + part + ": " + damaged + " is missing"), std::string::npos) << error;
  EXPECT_GT(frames, static_cast<hsize_t>(cp.next_frame));  // there were frames to cut
  EXPECT_EQ(series_length(part, "/particles/all/position/step"), frames);
  EXPECT_TRUE(file_bytes(part) == before);
  H5mdWriter::remove_unfinished(path);
}

TEST(RunLock, OneHolderAtATimeAndTheLockFileGoesWithIt) {
  // Two locks in one process conflict as two processes' would: flock locks belong to the open
  // file, not the process.
  const std::string path = temporary_run_path("granseg_lock_test");
  RunLock first, second;
  EXPECT_FALSE(RunLock::held_elsewhere(path));
  ASSERT_EQ(first.try_acquire(path), RunLock::Outcome::kHeld);
  EXPECT_TRUE(std::filesystem::exists(RunLock::lock_path(path)));
  EXPECT_EQ(second.try_acquire(path), RunLock::Outcome::kBusy);
  EXPECT_TRUE(RunLock::held_elsewhere(path));
  first.release();
  EXPECT_FALSE(std::filesystem::exists(RunLock::lock_path(path)));
  EXPECT_FALSE(RunLock::held_elsewhere(path));
  EXPECT_EQ(second.try_acquire(path), RunLock::Outcome::kHeld);
  second.release();
}

TEST(RunFileResume, ACheckpointCutShortLeavesTheLastOneToResumeFrom) {
  // A run killed while writing a checkpoint: the frames after the last whole checkpoint are in
  // the .part, and half of the new checkpoint file lies under its temporary name. The resume
  // continues from the last whole checkpoint, bit for bit as the uninterrupted run.
  Scene s = standard_scene(0.03, 0.015, 20, 80, 0.1);
  s.timing.t_takedata = 0.005;
  const std::string path = temporary_run_path("granseg_resume_cut");
  const ParticleState initial = make_initial_state(s);
  NullObserver none;
  Engine whole(s, initial);
  whole.run_until(0.03, none);
  const std::string checkpoint = H5mdWriter::checkpoint_path(path), first = checkpoint + ".first";
  std::int64_t last_whole_window = 0;
  {
    H5mdWriter writer(path, s, initial);
    Engine e(s, initial);
    e.run_until(0.01, writer);
    writer.write_checkpoint(e.checkpoint());
    last_whole_window = e.checkpoint().window;
    std::filesystem::copy_file(checkpoint, first, std::filesystem::copy_options::overwrite_existing);
    e.run_until(0.02, writer);
    writer.write_checkpoint(e.checkpoint());
  }
  // The second checkpoint as the kill left it: half written under its temporary name, the
  // first still in place.
  std::filesystem::rename(checkpoint, checkpoint + ".tmp");
  std::filesystem::resize_file(checkpoint + ".tmp", std::filesystem::file_size(checkpoint + ".tmp") / 2);
  std::filesystem::rename(first, checkpoint);

  Checkpoint cp;
  H5mdWriter resumed = H5mdWriter::resume(path, s, &cp);
  EXPECT_EQ(cp.window, last_whole_window);
  Engine e(s, cp);
  e.run_until(0.03, resumed);
  resumed.finish(0);
  EXPECT_TRUE(same_state(whole.state(), e.state()));
  EXPECT_FALSE(std::filesystem::exists(checkpoint));
  EXPECT_FALSE(std::filesystem::exists(checkpoint + ".tmp"));
  EXPECT_TRUE(std::filesystem::exists(path));
  std::filesystem::remove(path);
}

TEST(RunFileResume, RefusesAnotherRunAndDamagedCheckpointsNamingTheItem) {
  Scene s = standard_scene(0.03, 0.015, 20, 80, 0.05);
  s.source = "resume-test scene";
  const std::string path = part_of_killed_run(s, "granseg_resume_test");
  const std::string part = H5mdWriter::part_path(path);
  Checkpoint cp;
  {
    H5mdWriter resumed = H5mdWriter::resume(path, s, &cp);
    EXPECT_EQ(cp.state.size(), 100u);
    EXPECT_GT(cp.window, 0);
  }
  Scene other_seed = s;
  other_seed.seed += 1;
  EXPECT_NE(resume_error(path, other_seed).find(part + ": parameters/scene differs from resume-test scene"),
            std::string::npos)
      << resume_error(path, other_seed);
  Scene moved = s;  // the same scene reached by another path resumes
  moved.source = "./resume-test scene";
  EXPECT_EQ(resume_error(path, moved), "");
  Scene longer = s;
  longer.timing.duration = 0.1;
  EXPECT_NE(resume_error(path, longer).find("parameters/scene differs"), std::string::npos);

  const std::string checkpoint = H5mdWriter::checkpoint_path(path);
  damage_checkpoint(path, [](hid_t g) { H5Adelete(g, "window"); });
  EXPECT_NE(resume_error(path, s).find(checkpoint + ": checkpoint/window is missing"), std::string::npos)
      << resume_error(path, s);
  damage_checkpoint(path, [](hid_t g) {
    const std::vector<double> wrong = {1.0, 2.0};
    H5Ldelete(g, "vx", H5P_DEFAULT);
    const hsize_t n = wrong.size();
    hid_t space = H5Screate_simple(1, &n, nullptr);
    hid_t d = H5Dcreate2(g, "vx", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, wrong.data());
    H5Dclose(d);
    H5Sclose(space);
  });
  EXPECT_NE(resume_error(path, s).find("checkpoint/vx holds 2 values, not 100"), std::string::npos)
      << resume_error(path, s);
  std::filesystem::remove(checkpoint);
  EXPECT_NE(resume_error(path, s).find(part + " has no checkpoint yet"), std::string::npos) << resume_error(path, s);
  {  // a .part of granseg 0.1.0, which kept its checkpoint inside
    hid_t f = H5Fopen(part.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Gclose(H5Gcreate2(f, "checkpoint", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Fclose(f);
  }
  EXPECT_NE(resume_error(path, s).find(part + " holds its checkpoint inside"), std::string::npos)
      << resume_error(path, s);
  std::filesystem::remove(part);
  EXPECT_NE(resume_error(path, s).find("there is no " + part + " (no run to this file was started)"), std::string::npos)
      << resume_error(path, s);
}

// The invariant checker fails where it should: a state with more particles than the scene says,
// or with particles outside the box the scene gives.
TEST(Invariants, TheCheckerReportsAWrongCountAndAParticleOutsideTheBox) {
  const Scene s = standard_scene(0.03, 0.015, 40, 250, 0.01);
  Engine e(s, make_initial_state(s));
  NullObserver none;
  e.run_until(0.01, none);
  Scene fewer = s;
  fewer.species[kP].count = 249;
  EXPECT_NONFATAL_FAILURE(expect_engine_invariants(e, fewer), "species 1");
  Scene smaller = s;
  smaller.box.length_x = 0.5 * s.box.length_x;
  EXPECT_NONFATAL_FAILURE(expect_engine_invariants(e, smaller), "outside the box");
}
