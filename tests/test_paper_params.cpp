// Every scene in paper_params/ loads, states what the paper's caption says, and starts from its
// initial condition (the paper's replica protocol) without overlaps.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine.hpp"
#include "initial.hpp"
#include "scene.hpp"

using namespace granseg;
namespace fs = std::filesystem;

namespace {

std::string scene_path(const std::string& name) { return std::string(GRANSEG_SOURCE_DIR) + "/paper_params/" + name; }

std::vector<std::string> scene_files() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(std::string(GRANSEG_SOURCE_DIR) + "/paper_params"))
    // Every scene; figures.toml and claims.toml describe the figures, not a scene.
    if (e.path().extension() == ".toml" && e.path().filename() != "figures.toml" && e.path().filename() != "claims.toml")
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
