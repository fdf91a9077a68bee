// Unit tests of the pure physics rules and of the data structures against their references.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sim/collision.hpp"
#include "sim/event_queue.hpp"
#include "sim/langevin.hpp"
#include "sim/langevin_drive.hpp"
#include "sim/neighbours.hpp"
#include "sim/pair_prediction.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;

TEST(TimeToContact, HeadOnIsExactAndSymmetric) {
  const Vec2 ri(0, 0), rj(3, 0), vi(1, 0), vj(-1, 0);
  // Gap 3 - 1 = 2 closed at relative speed 2: contact after 1 s.
  EXPECT_DOUBLE_EQ(time_to_contact(ri - rj, vi - vj, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(time_to_contact(rj - ri, vj - vi, 1.0), 1.0);
}

TEST(TimeToContact, WithinAHorizonAgreesWithTheUnboundedTime) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec2 dr(3 * u(gen), 3 * u(gen)), dv(u(gen), u(gen));
    const double t = time_to_contact(dr, dv, 1.0), h = 2.0;
    const double tw = time_to_contact_within(dr, dv, 1.0, h);
    if (t <= h) {
      EXPECT_EQ(tw, t);
      ++hits;
    } else {
      EXPECT_EQ(tw, kNever);
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(TimeToContact, GrazingAndMissing) {
  // Offset by exactly the contact distance: touches tangentially at x-separation 0.
  EXPECT_NEAR(time_to_contact(Vec2(-2, 1), Vec2(1, 0), 1.0), 2.0, 1e-7);
  EXPECT_EQ(time_to_contact(Vec2(-2, 1.01), Vec2(1, 0), 1.0), kNever);
  EXPECT_EQ(time_to_contact(Vec2(2, 0), Vec2(1, 0), 1.0), kNever);    // receding
  EXPECT_EQ(time_to_contact(Vec2(0.999, 0), Vec2(-1, 0), 1.0), 0.0);  // overlapping and approaching
}

class PairRule : public ::testing::TestWithParam<double> {};

TEST_P(PairRule, ConservesMomentumAndScalesNormalVelocity) {
  const double r = GetParam();
  const double mi = 1.68e-5, mj = 5.2e-7;
  const Vec2 dr = Vec2(0.6, 0.8) * 1.29e-3, vi(0.01, -0.02), vj(-0.03, 0.004);
  for (int order = 0; order < 2; ++order) {
    const bool swap = order == 1;
    const PairImpulse imp = swap ? collide_pair(-dr, vj - vi, mj, mi, r) : collide_pair(dr, vi - vj, mi, mj, r);
    const Vec2 vi2 = vi + (swap ? imp.dv_j : imp.dv_i), vj2 = vj + (swap ? imp.dv_i : imp.dv_j);
    const Vec2 p0 = mi * vi + mj * vj, p1 = mi * vi2 + mj * vj2;
    EXPECT_NEAR((p1 - p0).norm(), 0.0, 1e-22);
    const Vec2 n = dr.normalized(), t(-n.y(), n.x());
    EXPECT_NEAR((vi2 - vj2).dot(n), -r * (vi - vj).dot(n), 1e-15);
    EXPECT_NEAR((vi2 - vj2).dot(t), (vi - vj).dot(t), 1e-15);
    const double e0 = 0.5 * (mi * vi.squaredNorm() + mj * vj.squaredNorm());
    const double e1 = 0.5 * (mi * vi2.squaredNorm() + mj * vj2.squaredNorm());
    // Energy lost: (1 - r^2) mu v_n^2 / 2.
    const double mu = mi * mj / (mi + mj), vn = (vi - vj).dot(n);
    EXPECT_NEAR(e0 - e1, 0.5 * (1 - r * r) * mu * vn * vn, 1e-18);
  }
}
INSTANTIATE_TEST_SUITE_P(Restitutions, PairRule, ::testing::Values(0.0, 0.1, 0.2, 0.9, 1.0));

TEST(Walls, EndWallsPushOnlyInwards) {
  const double w = 2 * M_PI * 12, a1 = 1.74e-4;
  const double quarter = 0.25 / 12;  // sin = 1
  EXPECT_NEAR(wall_velocity(kLeftWall, w, a1, quarter), w * a1, 1e-15);
  EXPECT_EQ(wall_velocity(kRightWall, w, a1, quarter), 0.0);
  EXPECT_EQ(wall_velocity(kLeftWall, w, a1, 3 * quarter), 0.0);
  EXPECT_NEAR(wall_velocity(kRightWall, w, a1, 3 * quarter), -w * a1, 1e-15);
  EXPECT_EQ(wall_velocity(kTopWall, w, a1, quarter), 0.0);
  // Relative velocity reverses and shrinks by r in the wall's frame.
  EXPECT_NEAR(bounce_off_wall(-0.1, 0.02, 0.9), 0.02 + 0.9 * 0.12, 1e-15);
  int upper = -1;
  EXPECT_NEAR(time_to_wall(0.5, -0.1, 0.1, 1.0, &upper), 4.0, 1e-12);
  EXPECT_EQ(upper, 0);
  EXPECT_NEAR(time_to_wall(0.5, 0.2, 0.1, 1.0, &upper), 2.0, 1e-12);
  EXPECT_EQ(upper, 1);
}

namespace {
AxisLangevin p_axis_x() { return {5.2e-7 / 1.0e-5, 1.0e-7 / 5.2e-7, 2 * M_PI * 12 * 1.74e-3, 2 * M_PI * 12}; }
}  // namespace

TEST(Langevin, PeriodicResponseSolvesTheDrivenDampedEquation) {
  // tau du/dt = -(u - v_tray): checked by central differences at several phases.
  const AxisLangevin a = p_axis_x();
  for (double t : {0.0, 0.013, 0.04, 0.077}) {
    const double h = 1e-6;
    const double du = (periodic_response(a, t + h) - periodic_response(a, t - h)) / (2 * h);
    EXPECT_NEAR(a.tau * du, -(periodic_response(a, t) - tray_velocity(a, t)), 1e-8);
  }
  // Position amplitude A / sqrt(1 + omega^2 tau^2) = 4.3e-4 m for the p's (Sec. IV A).
  const double wt = a.omega * a.tau;
  EXPECT_NEAR(1.74e-3 / std::sqrt(1 + wt * wt), 4.3e-4, 0.05e-4);
}

TEST(Langevin, ExactUpdateComposesOverSplitIntervals) {
  // Mean: one step of 2 dt equals two steps of dt. Variance: sd(2dt)^2 = sd(dt)^2 e^(-2dt/tau) + sd(dt)^2.
  const AxisLangevin a = p_axis_x();
  const double t0 = 0.01, dt = 2.6e-4, v0 = 0.03;
  const double one =
      exact_update(v0, periodic_response(a, t0), periodic_response(a, t0 + 2 * dt), decay_factor(a, 2 * dt), 0, 0);
  const double half =
      exact_update(v0, periodic_response(a, t0), periodic_response(a, t0 + dt), decay_factor(a, dt), 0, 0);
  const double two =
      exact_update(half, periodic_response(a, t0 + dt), periodic_response(a, t0 + 2 * dt), decay_factor(a, dt), 0, 0);
  EXPECT_NEAR(one, two, 1e-15);
  const double s1 = exact_noise_sd(a, dt), s2 = exact_noise_sd(a, 2 * dt), d = decay_factor(a, dt);
  EXPECT_NEAR(s2 * s2, s1 * s1 * d * d + s1 * s1, 1e-15);
  // Long intervals reach the stationary variance sigma^2 / (m gamma).
  EXPECT_NEAR(exact_noise_sd(a, 100.0) * exact_noise_sd(a, 100.0), stationary_variance(a), 1e-18);
  EXPECT_NEAR(std::sqrt(stationary_variance(a)), 4.39e-2, 0.01e-2);  // docs/paper.md
  // Without damping the exact update is free Brownian motion of the velocity.
  AxisLangevin free = a;
  free.tau = INFINITY;
  EXPECT_NEAR(exact_noise_sd(free, dt), a.noise_over_mass * std::sqrt(2 * dt), 1e-18);
}

TEST(Langevin, FirstOrderAgreesWithExactToFirstOrder) {
  const AxisLangevin a = p_axis_x();
  const double t0 = 0.02, v0 = 0.05;
  for (double dt : {1e-4, 1e-5}) {
    const double exact =
        exact_update(v0, periodic_response(a, t0), periodic_response(a, t0 + dt), decay_factor(a, dt), 0, 0);
    const double euler = first_order_update(a, v0, tray_velocity(a, t0), dt, 0);
    EXPECT_LT(std::abs(exact - euler), 2 * (dt / a.tau) * (dt / a.tau) * 1.0 + 1e-3 * dt);
  }
}

// The series that replace libm inside a window must agree with libm to round-off: a few ulp
// of the result, over the whole range where they are used and at the switch to libm.
TEST(Langevin, SmallArgumentSeriesAgreeWithLibmToRoundOff) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double ulp = std::numeric_limits<double>::epsilon();
  for (int k = 0; k < 20000; ++k) {
    // Arguments spread over decades down to 1e-12, and up to just past the switch.
    const double u = (k == 0 ? kSmallArgument * (1 - ulp) : 1.05 * kSmallArgument * std::pow(1e-10, unit(gen)));
    EXPECT_NEAR(one_minus_exp_minus(u), -std::expm1(-u), 4 * ulp * u) << u;
    // The exact update's factors against their closed forms with libm (tau = 1 s, sigma/m = 1).
    const ExactFactors f = exact_factors(AxisLangevin{1.0, 1.0, 0.0, 0.0}, u);
    EXPECT_NEAR(f.decay, std::exp(-u), 2 * ulp) << u;
    EXPECT_NEAR(f.noise_sd, std::sqrt(-std::expm1(-2 * u)), 4 * ulp * f.noise_sd) << u;
    for (double x : {u, -u}) {
      const Phase p = sin_cos_small(x);
      EXPECT_NEAR(p.sin, std::sin(x), 4 * ulp * std::abs(x)) << x;
      EXPECT_NEAR(p.cos, std::cos(x), 2 * ulp) << x;
    }
  }
}

TEST(Langevin, PhaseTurnedByASmallAngleMatchesTheDirectPhase) {
  const double omega = 2 * M_PI * 12.0;  // rad/s
  for (double t0 : {0.0, 1.3, 57.9, 199.7})
    for (double dt : {0.0, 1e-7, 2.6e-4, -2.6e-4, 5.2e-4}) {
      const Phase turned = phase_after(phase_of(omega, t0), omega * dt), direct = phase_of(omega, t0 + dt);
      // The direct phase rounds omega t (up to 1.5e4 rad): its own error is ~ulp(omega t).
      const double tol = 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, omega * (t0 + std::abs(dt)));
      EXPECT_NEAR(turned.sin, direct.sin, tol) << t0 << " " << dt;
      EXPECT_NEAR(turned.cos, direct.cos, tol) << t0 << " " << dt;
    }
}

// The calendar queue must pop what the plain sorted list pops, in the same order, as the event
// loops use it: pops advance the time, each pop pushes later events, the rate of events changes
// by seven decades (so the day adapts both ways: as pushes come, and after the first clear only at
// each clear), some events lie far beyond the binned days (and once nothing lies near),
// superseded events are dropped (the list never holds them), and four times everything is
// cleared and a fresh batch pushed (as at a window's end). Coarse times force ties.
TEST(EventQueues, CalendarPopsWhatTheSortedListPops) {
  struct Kept {
    bool operator()(const Event& e) const { return e.ci % 5 != 0; }
  };
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(0, 1);
  CalendarQueue<Kept> calendar(1e-3, Kept{}, 4);  // few days binned: the far events' rebinning is busy
  SortedListQueue list;
  auto push = [&](const Event& e) {
    calendar.push(e);
    if (Kept{}(e)) list.push(e);
  };
  std::uint32_t serial = 0;
  for (int k = 0; k < 500; ++k) push({u(gen), serial % 97, 0, serial++, 0});
  double now = 0;
  for (int pops = 0; pops < 200000; ++pops) {
    // The calendar drops superseded events when it can, not always: the loop checks each again.
    while (!calendar.empty() && !Kept{}(calendar.top())) calendar.pop();
    ASSERT_EQ(calendar.empty(), list.empty()) << "pop " << pops;
    if (list.empty()) break;
    const Event& c = calendar.top();
    const Event& l = list.top();
    ASSERT_EQ(c.time, l.time) << "pop " << pops;
    ASSERT_EQ(c.ci, l.ci) << "pop " << pops;
    ASSERT_GE(c.time, now);
    now = c.time;
    calendar.pop();
    list.pop();
    if (pops == 5000 || pops == 11000 || pops == 13000 || pops == 20000) {  // a window's end: all goes, anew
      calendar.clear();
      list.clear();
      for (int k = 0; k < 500; ++k, ++serial) push({now + std::floor(u(gen) * 1e4) / 1e6, serial % 97, 0, serial, 0});
    }
    // Children lie a mean 5 ms ahead, except after pops 10000-12000 (14 h: nothing near, the
    // calendar jumps), and one in ten up to 10 s ahead (beyond the binned days). Times on a
    // 1 us grid force ties, which must break as in the list.
    const double mean_ahead = (pops > 10000 && pops < 12000) ? 5e4 : 5e-3;
    const int children = 1 + static_cast<int>(u(gen) * 1.999);
    for (int k = 0; k < children && serial < 40000; ++k) {
      const double ahead = u(gen) < 0.1 ? u(gen) * 10.0 : -std::log(1 - u(gen)) * mean_ahead;
      const double later = now + std::floor(ahead * 1e6) / 1e6;
      push({later, serial % 97, serial % 13, serial, 0});
      ++serial;
    }
  }
  EXPECT_TRUE(list.empty());
  EXPECT_TRUE(calendar.empty());
  EXPECT_GT(serial, 20000u);
}

TEST(Neighbours, VerletListHoldsExactlyThePairsWithinTheSkin) {
  std::mt19937_64 gen(3);
  const int n = 1500;
  const double lx = 0.09, ly = 0.045, skin = 1e-4;
  std::vector<double> radius = {7.5e-4, 5.4e-4};
  std::vector<double> x(n), y(n);
  std::vector<std::uint8_t> sp(n);
  std::uniform_real_distribution<double> ux(0, lx), uy(0, ly);
  for (int i = 0; i < n; ++i) {
    x[i] = ux(gen);
    y[i] = uy(gen);
    sp[i] = i % 5 == 0 ? 0 : 1;
  }
  VerletList list;
  list.build(x, y, sp, {lx, ly, &radius}, skin);
  std::size_t expected = 0, found = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double reach = radius[sp[i]] + radius[sp[j]] + skin;
      if ((x[i] - x[j]) * (x[i] - x[j]) + (y[i] - y[j]) * (y[i] - y[j]) < reach * reach) ++expected;
    }
  list.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
    EXPECT_LT(i, j);
    const double reach = radius[sp[i]] + radius[sp[j]] + skin;
    EXPECT_LT((x[i] - x[j]) * (x[i] - x[j]) + (y[i] - y[j]) * (y[i] - y[j]), reach * reach);
    ++found;
  });
  EXPECT_EQ(found, expected);
  EXPECT_GT(expected, 100u);
}

// ---- the engine's parts, alone ----

// The sweep and a collision update a particle by one rule (langevin_drive.hpp's apply_step): a
// particle last updated at the previous window start gets, from the sweep and from
// update_velocity with the same noise draws, the same velocity, to the round-off of the drive's
// phase (the sweep remembers the response at the window start, update_velocity turns the phase
// from the new one). Exact update, and first-order (no phase involved: the same bits).
TEST(LangevinDrive, SweepAndCollisionUpdateApplyTheSameStep) {
  for (VelocityUpdate rule : {VelocityUpdate::kExact, VelocityUpdate::kFirstOrder}) {
    Scene scene = granseg::testing::standard_scene(0.03, 0.015, 4, 20, 1.0);
    scene.timing.velocity_update = rule;
    const double h = 0.5 * scene.timing.t_minupdate;
    const std::int64_t k = 1234;  // a window start where the drive's phase is far from zero
    const double t_prev = static_cast<double>(k - 1) * h, t = static_cast<double>(k) * h;
    for (std::uint8_t species : {std::uint8_t{kC}, std::uint8_t{kP}}) {
      const ParticleRecord start{0.01, 0.005, 0.03, -0.02, t_prev, t_prev, -1e300, 0, species};
      Particles swept = {start};
      LangevinDrive by_sweep(scene);
      by_sweep.start_window(t_prev);
      RandomStream rng_sweep(scene.random_stream, 7);
      by_sweep.sweep(swept, k, 1, h, rng_sweep);
      ParticleRecord collided = start;
      LangevinDrive by_collision(scene);
      by_collision.start_window(t);
      RandomStream rng_collision(scene.random_stream, 7);
      by_collision.update_velocity(collided, t, rng_collision);
      const double tolerance = rule == VelocityUpdate::kExact ? 1e-15 : 0.0;  // m/s, against |v| ~ 0.04
      EXPECT_NEAR(swept[0].vx, collided.vx, tolerance) << "species " << int(species);
      EXPECT_NEAR(swept[0].vy, collided.vy, tolerance) << "species " << int(species);
      EXPECT_NE(swept[0].vx, start.vx);  // updated at all
      EXPECT_EQ(swept[0].t_vel, t);
      EXPECT_EQ(collided.t_vel, t);
      EXPECT_EQ(swept[0].x, start.x + start.vx * (t - t_prev));  // and drifted
    }
  }
}

// Pair prediction is a pure function of the two records, the same to the bit in either order.
TEST(PairPrediction, ContactTimeIsSymmetricAndMatchesTheHeadOnCase) {
  const Radii radius = {0.75e-3, 0.54e-3};
  // c at x = 2 mm moving right at 1 m/s, p at x = 10 mm at rest, both clocks at 0.5 s.
  const ParticleRecord c{0.002, 0.005, 1.0, 0.0, 0.5, 0.5, -1e300, 0, kC},
      p{0.01, 0.005, 0.0, 0.0, 0.5, 0.5, -1e300, 0, kP};
  const double expected = 0.5 + (0.008 - radius[kC] - radius[kP]) / 1.0;
  EXPECT_NEAR(predict_contact(c, p, radius, 1.0), expected, 1e-15);
  EXPECT_EQ(predict_contact(c, p, radius, 1.0), predict_contact(p, c, radius, 1.0));
  EXPECT_EQ(predict_contact(c, p, radius, 0.505), kNever);  // after the horizon
  int wall = -1;
  EXPECT_NEAR(wall_contact_time(c, radius[kC], Box{0.02, 0.01}, &wall), 0.5 + (0.018 - radius[kC]) / 1.0, 1e-15);
  EXPECT_EQ(wall, kRightWall);
}
