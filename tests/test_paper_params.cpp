// Every scene in paper_params/ loads, states what the paper's caption says, and starts from its
// initial condition (the paper's replica protocol) without overlaps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "sim/engine.hpp"
#include "sim/initial.hpp"
#include "sim/scene.hpp"

using namespace granseg;
namespace fs = std::filesystem;

namespace {

std::string scene_path(const std::string& name) { return std::string(GRANSEG_SOURCE_DIR) + "/paper_params/" + name; }

std::vector<std::string> scene_files() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(std::string(GRANSEG_SOURCE_DIR) + "/paper_params"))
    // Every scene; figures.toml, studies.toml, claims.toml and outcomes.toml describe the figures,
    // not a scene.
    if (e.path().extension() == ".toml" && e.path().filename() != "figures.toml" &&
        e.path().filename() != "claims.toml" && e.path().filename() != "studies.toml" &&
        e.path().filename() != "outcomes.toml")
      names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

class PaperScene : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(PaperScene, StartsFromItsInitialConditionWithoutOverlap) {
  const Scene s = load_scene(scene_path(GetParam()));
  EXPECT_EQ(s.initial.generator, InitialGenerator::kPaperReplicas);
  Engine engine(s, make_initial_state(s));
  EXPECT_LT(engine.max_overlap(), 0.0);
  NullObserver none;
  engine.run_until(20 * engine.update_window(), none);
  EXPECT_LE(engine.max_overlap(), 1e-12);  // contact to round-off: a millionth of a radius
}

INSTANTIATE_TEST_SUITE_P(AllScenes, PaperScene, ::testing::ValuesIn(scene_files()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string n = fs::path(param_info.param).stem();
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// The captions' parameters, as docs/paper.md reads them.
TEST(PaperScenes, CaptionParameters) {
  const Scene fig1 = load_scene(scene_path("fig01_coarsening.toml"));
  EXPECT_EQ(fig1.species[kC].count, 400);
  EXPECT_EQ(fig1.species[kP].count, 2200);
  EXPECT_DOUBLE_EQ(fig1.box.length_x, 0.09);

  const Scene fig9 = load_scene(scene_path("fig09_low_noise.toml"));
  const Scene standard = load_scene(scene_path("quarter_tray.toml"));
  for (int sp = 0; sp < 2; ++sp) EXPECT_NEAR(fig9.species[sp].noise_x, 0.1 * standard.species[sp].noise_x, 1e-20);

  const Scene fig10 = load_scene(scene_path("fig10_identical_p_driven.toml"));
  EXPECT_EQ(fig10.species[kC].mass, fig10.species[kP].mass);
  EXPECT_EQ(fig10.species[kC].radius, fig10.species[kP].radius);
  EXPECT_FALSE(fig10.species[kC].feels_tray);
  EXPECT_TRUE(fig10.species[kP].feels_tray);
  EXPECT_EQ(fig10.restitution.pp, 1.0);

  const Scene fig11 = load_scene(scene_path("fig11_noise_scan.toml"));
  EXPECT_EQ(fig11.species[kP].count, 1800);
  EXPECT_NEAR(fig11.species[kP].damping, 2 * fig10.species[kP].damping, 1e-20);

  EXPECT_EQ(load_scene(scene_path("fig12_identical_inelastic.toml")).restitution.cc, 0.1);

  const Scene fig14 = load_scene(scene_path("fig14_asymmetric_noise.toml"));
  EXPECT_FALSE(fig14.tray.driving);
  EXPECT_TRUE(fig14.tray.end_walls_move);
  EXPECT_NEAR(fig14.species[kC].noise_x, 0.05 * standard.species[kC].noise_x, 1e-20);
  EXPECT_NEAR(fig14.species[kP].noise_x, 2 * standard.species[kP].noise_x, 1e-20);

  // Fig. 15: T_p / T_c = (sigma_p / sigma_c)^2 = 1600 at equal mass and damping.
  const Scene fig15 = load_scene(scene_path("fig15_hot_p.toml"));
  const double ratio = fig15.species[kP].noise_x / fig15.species[kC].noise_x;
  EXPECT_NEAR(ratio * ratio, 1600, 1e-9);
  EXPECT_NEAR(fig15.species[kP].relaxation_time(), 5.2e-4, 1e-12);
}

// The sensitivity studies' scenes (paper_params/studies/, docs/discrepancies.md): each changes
// its figure's scene in the one quantity its comment names, and in nothing else that matters.
namespace {

void expect_same_noise(const Scene& a, const Scene& b, double factor_c_x, double factor_c_y, double factor_p_x,
                       double factor_p_y) {
  // Factors of 1/sqrt(2) are written to three digits in the scene files.
  EXPECT_NEAR(a.species[kC].noise_x, factor_c_x * b.species[kC].noise_x, 2e-3 * b.species[kC].noise_x);
  EXPECT_NEAR(a.species[kC].noise_y, factor_c_y * b.species[kC].noise_y, 2e-3 * b.species[kC].noise_y);
  EXPECT_NEAR(a.species[kP].noise_x, factor_p_x * b.species[kP].noise_x, 2e-3 * b.species[kP].noise_x);
  EXPECT_NEAR(a.species[kP].noise_y, factor_p_y * b.species[kP].noise_y, 2e-3 * b.species[kP].noise_y);
}

void expect_same_drive(const Scene& a, const Scene& b) {
  for (int sp = 0; sp < 2; ++sp) {
    EXPECT_EQ(a.species[sp].damping, b.species[sp].damping);
    EXPECT_EQ(a.species[sp].feels_tray, b.species[sp].feels_tray);
  }
  EXPECT_EQ(a.tray.driving, b.tray.driving);
  EXPECT_EQ(a.tray.end_walls_move, b.tray.end_walls_move);
  EXPECT_EQ(a.restitution.cp, b.restitution.cp);
  EXPECT_EQ(a.timing.velocity_update, b.timing.velocity_update);
}

}  // namespace

TEST(StudyScenes, EachChangesTheQuantityItNames) {
  const double half_power = 1 / std::sqrt(2.0);
  for (const std::string fig : {"fig10", "fig12"}) {
    SCOPED_TRACE(fig);
    const Scene base =
        load_scene(scene_path(fig == "fig10" ? "fig10_identical_p_driven.toml" : "fig12_identical_inelastic.toml"));
    const auto study = [&](const std::string& what) {
      return load_scene(scene_path("studies/" + fig + "_" + what + ".toml"));
    };

    const Scene dot = study("noise_dot_product");
    expect_same_noise(dot, base, half_power, half_power, half_power, half_power);
    expect_same_drive(dot, base);

    const Scene damped = study("double_damping");
    for (int sp = 0; sp < 2; ++sp) EXPECT_NEAR(damped.species[sp].damping, 2 * base.species[sp].damping, 1e-20);
    expect_same_noise(damped, base, 1, 1, 1, 1);

    const Scene walls = study("static_end_walls");
    EXPECT_TRUE(base.tray.end_walls_move);
    EXPECT_FALSE(walls.tray.end_walls_move);
    expect_same_noise(walls, base, 1, 1, 1, 1);

    const Scene first = study("first_order");
    EXPECT_EQ(first.timing.velocity_update, VelocityUpdate::kFirstOrder);
    EXPECT_EQ(base.timing.velocity_update, VelocityUpdate::kExact);

    const Scene longer = study("long");
    EXPECT_DOUBLE_EQ(longer.timing.duration, 3 * base.timing.duration);
    expect_same_drive(longer, base);

    const Scene walls_table1 = study("table1_walls");
    EXPECT_EQ(walls_table1.restitution.cw, 0.9);
    EXPECT_EQ(walls_table1.restitution.pw, 0.2);
    EXPECT_EQ(walls_table1.restitution.cp, base.restitution.cp);
    expect_same_noise(walls_table1, base, 1, 1, 1, 1);

    const Scene threshold = study("noise_threshold");
    expect_same_noise(threshold, base, 1, 1, 1, 1);  // studies.toml scales it
    expect_same_drive(threshold, base);
    EXPECT_EQ(threshold.restitution.pp, base.restitution.pp);
  }

  const Scene fig14 = load_scene(scene_path("fig14_asymmetric_noise.toml"));
  const Scene standard = load_scene(scene_path("quarter_tray.toml"));
  const auto study14 = [&](const std::string& what) {
    return load_scene(scene_path("studies/fig14_" + what + ".toml"));
  };
  expect_same_noise(study14("noise_dot_product"), fig14, half_power, half_power, half_power, half_power);
  const Scene both = study14("p_both_axes");
  expect_same_noise(both, standard, 0.05, 1, 2, 2);
  expect_same_drive(both, fig14);
  expect_same_noise(study14("cold_c_both_axes"), standard, 0.05, 0.05, 2, 1);
  EXPECT_EQ(study14("first_order").timing.velocity_update, VelocityUpdate::kFirstOrder);
  EXPECT_DOUBLE_EQ(study14("long").timing.duration, 3 * fig14.timing.duration);

  const Scene dot_standard = load_scene(scene_path("studies/standard_noise_dot_product.toml"));
  expect_same_noise(dot_standard, standard, half_power, half_power, half_power, half_power);
  expect_same_drive(dot_standard, standard);
}
