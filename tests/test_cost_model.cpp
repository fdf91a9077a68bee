// The plan's cost model (figures/pipeline/plan.hpp): the wall-time schedule against schedules
// worked by hand, and the core-second estimate's form, linear in the particle-windows and rising
// with the compacity as the events do. (Its constants against measured runs:
// tests/test_plan_cost.sh and bench/fit_cost_model.py.)
#include <gtest/gtest.h>

#include "figures/pipeline/plan.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;
using namespace granseg::figures;
using granseg::testing::standard_scene_at;

TEST(CostModel, WallTimeIsTheDearestFirstScheduleWorkedByHand) {
  // Two slots: 5 | 4 then 3 joins the 4 (free first) and 3 the 5: 8 and 7, so 8.
  EXPECT_DOUBLE_EQ(estimated_wall_seconds({3, 4, 5, 3}, 2), 8.0);
  EXPECT_DOUBLE_EQ(estimated_wall_seconds({3, 4, 5, 3}, 1), 15.0);
  // More slots than runs: the longest run.
  EXPECT_DOUBLE_EQ(estimated_wall_seconds({3, 4, 5}, 8), 5.0);
  EXPECT_DOUBLE_EQ(estimated_wall_seconds({}, 2), 0.0);
  // A non-positive job count is one slot, as the runner starts at least one run at a time.
  EXPECT_DOUBLE_EQ(estimated_wall_seconds({1, 2}, 0), 3.0);
}

TEST(CostModel, CoreSecondsScaleWithDurationAndParticlesAndRiseWithCompacity) {
  const Scene base = standard_scene_at(0.045, 0.0225, 100, 0.60);
  Scene twice = base;
  twice.timing.duration *= 2;
  EXPECT_NEAR(estimated_core_seconds(twice), 2 * estimated_core_seconds(base), 1e-9 * estimated_core_seconds(base));
  const Scene denser = standard_scene_at(0.045, 0.0225, 100, 0.72);
  EXPECT_GT(estimated_core_seconds(denser) / denser.particle_count(),
            estimated_core_seconds(base) / base.particle_count());
  // A 1/16-tray run of 1 s at C = 0.60 (575 disks): about a tenth of a core-second, as measured.
  EXPECT_GT(estimated_core_seconds(base), 0.05);
  EXPECT_LT(estimated_core_seconds(base), 0.3);
}
