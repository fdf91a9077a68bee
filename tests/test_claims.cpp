// Each figure's claim against control tables written in the figure data's own format: a positive
// control with the paper's mechanism (the claim can pass) and negative controls without it (the
// claim must fail). The tables are synthetic: their numbers are chosen to have or lack the
// mechanism, at errors like the quick profile's, so each check is shown to separate the two.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "analysis/tables.hpp"
#include "figures/pipeline/claims.hpp"
#include "figures/pipeline/figure_data.hpp"
#include "figures/pipeline/figure_tables.hpp"
#include "figures/pipeline/plan.hpp"
#include "figures/pipeline/verdict.hpp"

namespace {

using granseg::analysis::Table;
namespace layout = granseg::figures::layout;
namespace fs = std::filesystem;

const std::string kClaims = std::string(GRANSEG_SOURCE_DIR) + "/paper_params/claims.toml";

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

class Controls : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("granseg_claims_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write(const std::string& name, const std::vector<Table>& tables) {
    granseg::analysis::write_tables((dir_ / name).string(), tables);
  }
  granseg::figures::ClaimResult check(const std::string& id, const std::string& profile = "quick") {
    return granseg::figures::check_claim(id, dir_.string(), profile, kClaims);
  }
  bool condition(const granseg::figures::ClaimResult& r, const std::string& id) {
    return outcome(r, id) == granseg::figures::Outcome::kHolds;
  }
  granseg::figures::Outcome outcome(const granseg::figures::ClaimResult& r, const std::string& id) {
    for (const auto& c : r.conditions)
      if (c.id == id) return c.outcome;
    ADD_FAILURE() << "no condition " << id << " in " << r.measured;
    return granseg::figures::Outcome::kHolds;
  }
  fs::path dir_;
};

Table with_holds(const std::string& holds) {
  Table t;
  t.keys.emplace_back(layout::kBlock, holds);
  return t;
}

// A saturation series: x, late, late_error, start, start_error, one_cluster per point.
struct Point {
  double x, late, late_error, start, start_error, one_cluster;
};
Table series(const std::string& name, const std::vector<Point>& points) {
  Table t = with_holds(layout::kSeriesBlock);
  t.keys.emplace_back(layout::kSeries, name);
  t.columns = {"x", "late", "late_error", "start", "start_error", "one_cluster"};
  for (const auto& p : points) t.rows.push_back({p.x, p.late, p.late_error, p.start, p.start_error, p.one_cluster});
  granseg::figures::add_segregation_index(t);
  return t;
}

// Available area on the quick profile's scale: a mixed start of 0.55, one cluster at 0.75, errors
// of 0.003; `rise` is the fraction of that range the late value has gone.
Point area_point(double x, double rise) { return {x, 0.55 + 0.2 * rise, 0.003, 0.55, 0.003, 0.75}; }

// A run's domain block (snapshot figures): the available area's start and late values, and each
// domain measure's start and late window means with their errors.
struct Measure {
  std::string name;
  double start, late, error;
};
Table domains(double c, double area_rise, const std::vector<Measure>& measures) {
  Table t = with_holds(layout::kDomainsBlock);
  auto key = [&](const std::string& k, double v) { t.keys.emplace_back(k, fmt(v)); };
  key(layout::kC, c);
  key(layout::kGroupSizeKey, 5);
  key(layout::kStart, 0.55);
  key(layout::kStartError, 0.003);
  key(layout::kLate, 0.55 + 0.2 * area_rise);
  key(layout::kLateError, 0.003);
  key(layout::kOneCluster, 0.75);
  for (const auto& m : measures) {
    key(m.name + "_start", m.start);
    key(m.name + "_start_error", m.error);
    key(m.name + "_late", m.late);
    key(m.name + "_late_error", m.error);
  }
  t.columns = {"time_s", "available_area"};
  t.rows.push_back({0.0, 0.55});
  return t;
}

// W's resolution, the pixel of its image: 0.5 R_c (m).
constexpr double kWResolution = 3.75e-4;

Table w_block(double start, double late, double error) {
  Table t = with_holds(layout::kWBlock);
  t.keys.emplace_back(layout::kResolution, fmt(kWResolution));
  t.keys.emplace_back(layout::kStart, fmt(start));
  t.keys.emplace_back(layout::kStartError, fmt(error));
  t.keys.emplace_back(layout::kLate, fmt(late));
  t.keys.emplace_back(layout::kLateError, fmt(error));
  t.columns = {"time_s", "W_m"};
  t.rows.push_back({0.0, start});
  return t;
}

// A time-series curve of Figs. 3 and 4 (only its keys are judged), with its one-cluster value
// (Fig. 4's available area) and W's resolution (Fig. 3).
Table curve(double c, double start, double late, double error, double one_cluster) {
  Table t = with_holds(layout::kCurveBlock);
  t.keys.emplace_back(layout::kOneCluster, fmt(one_cluster));
  t.keys.emplace_back(layout::kResolution, fmt(kWResolution));
  t.keys.emplace_back(layout::kC, fmt(c));
  t.keys.emplace_back(layout::kStart, fmt(start));
  t.keys.emplace_back(layout::kStartError, fmt(error));
  t.keys.emplace_back(layout::kLate, fmt(late));
  t.keys.emplace_back(layout::kLateError, fmt(error));
  t.columns = {"time_s", "value"};
  t.rows.push_back({0.0, start});
  return t;
}

const std::vector<double> kScan = {0.401, 0.446, 0.491, 0.536, 0.582, 0.627, 0.672, 0.717};

// ---- Fig. 1: coarsening ------------------------------------------------------------------------

// Fig. 1's run: the area rises by `rise` of its range (0.55 -> 0.75), `quarter` of the way by a
// quarter of the run (t = 10 s of 40 s; windows centred at 2, 10 and 35 s).
Table coarsening(double rise, double quarter) {
  Table t = domains(0.672, rise, {{"available_area", 0.55, 0.55 + 0.2 * rise, 0.003}});
  auto key = [&](const std::string& k, double v) { t.keys.emplace_back(k, fmt(v)); };
  key("available_area_quarter", 0.55 + 0.2 * rise * quarter);
  key("available_area_quarter_error", 0.003);
  key("start_time_s", 2.0);
  key("quarter_time_s", 10.0);
  key("late_time_s", 35.0);
  return t;
}
TEST_F(Controls, Fig1CoarseningPasses) {
  write("fig1.summary.dat", {coarsening(0.3, 0.7), w_block(1.2e-3, 2.5e-3, 5e-5)});
  EXPECT_TRUE(check("fig1").passed) << check("fig1").measured;
}
TEST_F(Controls, Fig1FailsWithoutCoarsening) {
  // No driving: W and the area stay at their start.
  write("fig1.summary.dat", {coarsening(0.005, 0.5), w_block(1.2e-3, 1.21e-3, 5e-5)});
  const auto r = check("fig1");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(outcome(r, "segregated"), granseg::figures::Outcome::kFails);
  EXPECT_EQ(outcome(r, "W_grows"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig1FailsWhenTheCoarseningIsNotFastThenSlow) {
  // A steady rise: a quarter of it in the first quarter of the run (rates 0.0019 and 0.0018 per s
  // over 2-10 s and 10-35 s), not the paper's rapid start.
  write("fig1.summary.dat", {coarsening(0.3, 0.2), w_block(1.2e-3, 2.5e-3, 5e-5)});
  EXPECT_NE(outcome(check("fig1"), "fast_then_slow"), granseg::figures::Outcome::kHolds) << check("fig1").measured;
}

// ---- Fig. 2: gas, liquid, stripes --------------------------------------------------------------

std::vector<Table> three_states(double gas_rise, double liquid_anisotropy, double stripe_anisotropy) {
  return {domains(0.446, gas_rise, {{"anisotropy", 1.0, 1.0, 0.02}}),
          domains(0.582, 0.2, {{"anisotropy", 1.0, liquid_anisotropy, 0.03}}),
          domains(0.717, 0.4, {{"anisotropy", 1.0, stripe_anisotropy, 0.1}})};
}
TEST_F(Controls, Fig2ThreeStatesPass) {
  write("fig2.summary.dat", three_states(0.02, 1.3, 3.0));
  EXPECT_TRUE(check("fig2").passed) << check("fig2").measured;
}
TEST_F(Controls, Fig2FailsOnIsotropicClusters) {
  // Segregated at the top compacity, but into round clusters: no stripes.
  write("fig2.summary.dat", three_states(0.02, 1.3, 1.05));
  const auto r = check("fig2");
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(condition(r, "stripes"));
}
TEST_F(Controls, Fig2FailsWhenTheGasSegregates) {
  write("fig2.summary.dat", three_states(0.3, 1.3, 3.0));
  EXPECT_FALSE(condition(check("fig2"), "gas_mixed"));
}
TEST_F(Controls, Fig2FailsOnAnIsotropicLiquid) {
  write("fig2.summary.dat", three_states(0.02, 1.0, 3.0));
  EXPECT_FALSE(condition(check("fig2"), "liquid_slightly_anisotropic"));
}

// ---- Figs. 3 and 4: time series ----------------------------------------------------------------

std::vector<Table> curves(double base, double top_rise, double low_rise, double error, double one_cluster) {
  std::vector<Table> out;
  for (std::size_t i = 0; i < kScan.size(); ++i) {
    const double rise = i == 0 ? low_rise : top_rise * static_cast<double>(i) / (kScan.size() - 1);
    out.push_back(curve(kScan[i], base, base + rise, error, one_cluster));
  }
  return out;
}
TEST_F(Controls, Fig3FlatThenRisingPasses) {
  write("fig3.dat", curves(1.2e-3, 1.5e-3, 0.0, 5e-5, NAN));
  EXPECT_TRUE(check("fig3").passed) << check("fig3").measured;
}
TEST_F(Controls, Fig3FailsWithoutDriving) {
  write("fig3.dat", curves(1.2e-3, 0.0, 0.0, 5e-5, NAN));
  EXPECT_EQ(outcome(check("fig3"), "highest_rises"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig3FailsWhenTheLowestCoarsens) {
  // A rise at the lowest C of two thirds of the top's: the gas coarsens, which the paper denies.
  write("fig3.dat", curves(1.2e-3, 1.5e-3, 1e-3, 5e-5, NAN));
  EXPECT_EQ(outcome(check("fig3"), "lowest_flat"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig3IsUnresolvedWhereTheRiseIsWithinItsErrorsOfTheResolution) {
  // The lowest C's W rises by 0.50 +- 0.07 mm against the 0.375 mm resolution: within 2 errors.
  write("fig3.dat", curves(1.2e-3, 1.5e-3, 5e-4, 5e-5, NAN));
  const auto r = check("fig3");
  EXPECT_EQ(outcome(r, "lowest_flat"), granseg::figures::Outcome::kUnresolved) << r.measured;
  EXPECT_FALSE(r.passed);
}
TEST_F(Controls, Fig3FailsWhenTheLateWDoesNotIncreaseWithC) {
  // Coarsened at the highest C only, the others all at one late value above the start: the
  // trend over C is carried by one point and the rest fall, so no rise with C is resolved.
  auto t = curves(1.2e-3, 1.5e-3, 0.0, 5e-5, NAN);
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    for (auto& [k, v] : t[i].keys)
      if (k == layout::kLate) v = fmt(2.6e-3 - 1e-4 * static_cast<double>(i));
  write("fig3.dat", t);
  EXPECT_NE(outcome(check("fig3"), "increases_with_C"), granseg::figures::Outcome::kHolds) << check("fig3").measured;
}
TEST_F(Controls, Fig4FlatThenRisingInOrderPasses) {
  write("fig4.dat", curves(0.55, 0.1, 0.0, 0.003, 0.75));
  EXPECT_TRUE(check("fig4").passed) << check("fig4").measured;
}
TEST_F(Controls, Fig4FailsWithoutDriving) {
  // The no-oscillation control's picture: the area flat at every C, so neither coarsening at the
  // top nor a rise with C.
  write("fig4.dat", curves(0.55, 0.0, 0.0, 0.003, 0.75));
  const auto r = check("fig4");
  EXPECT_EQ(outcome(r, "highest_rises"), granseg::figures::Outcome::kFails);
  EXPECT_NE(outcome(r, "increases_with_C"), granseg::figures::Outcome::kHolds);
}
TEST_F(Controls, Fig4FailsWhenTheOrderOfCIsLost) {
  auto t = curves(0.55, 0.1, 0.0, 0.003, 0.75);
  for (auto& [k, v] : t[5].keys)
    if (k == layout::kLate) v = "0.56";  // far below its neighbours (0.621, 0.636)
  write("fig4.dat", t);
  EXPECT_FALSE(condition(check("fig4"), "ordered"));
}
TEST_F(Controls, Fig4PaperRiseAtTheTopIsJudgedAtThePaperProfileOnly) {
  write("fig4.dat", curves(0.55, 0.05, 0.0, 0.003, 0.75));  // a rise of 0.05 where the paper has 0.15
  EXPECT_EQ(outcome(check("fig4", "paper"), "rise_at_0.717"), granseg::figures::Outcome::kFails);
  for (const auto& c : check("fig4", "quick").conditions) EXPECT_NE(c.id, "rise_at_0.717");
  write("fig4.dat", curves(0.55, 0.15, 0.0, 0.001, 0.75));
  EXPECT_TRUE(condition(check("fig4", "paper"), "rise_at_0.717"));
  // The paper's 0.15 to its two digits: a rise of 0.103 (the paper profile's) does not agree.
  write("fig4.dat", curves(0.55, 0.103, 0.0, 0.004, 0.75));
  EXPECT_EQ(outcome(check("fig4", "paper"), "rise_at_0.717"), granseg::figures::Outcome::kFails);
  // Our error above the paper's resolution: an agreement is unresolved.
  write("fig4.dat", curves(0.55, 0.15, 0.0, 0.01, 0.75));
  EXPECT_EQ(outcome(check("fig4", "paper"), "rise_at_0.717"), granseg::figures::Outcome::kUnresolved);
}

// ---- Fig. 5: W_sat(C), the onset and the shape -------------------------------------------------

// W_sat (m) at the scan's points and two more above, from a given shape, with a 3 % error.
Table w_sat(const std::function<double(double)>& shape) {
  std::vector<double> xs = kScan;
  xs.push_back(0.740);
  xs.push_back(0.762);
  std::vector<Point> ps;
  for (double x : xs) ps.push_back({x, shape(x), 0.03 * shape(x), 1.2e-3, 5e-5, NAN});
  Table t = series(layout::kMainSeries, ps);
  t.keys.emplace_back(layout::kResolution, fmt(kWResolution));
  granseg::figures::add_transition_fits(t, {0.647, 0.049});
  return t;
}
double logistic(double x, double midpoint, double width) {
  return 1.2e-3 + 3.0e-3 / (1 + std::exp(-(x - midpoint) / width));
}
TEST_F(Controls, Fig5SigmoidWithTheOnsetAtTheRapidIncreasePasses) {
  // Midpoint 0.63 and width 0.025: the slope reaches half its maximum at 0.63 - 1.763 x 0.025 = 0.586.
  write("fig5.dat", {w_sat([](double x) { return logistic(x, 0.63, 0.025); })});
  const auto r = check("fig5");
  EXPECT_TRUE(r.passed) << r.measured;
}
TEST_F(Controls, Fig5FailsOnAFlatWsat) {
  write("fig5.dat", {w_sat([](double) { return 1.2e-3; })});
  const auto r = check("fig5");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(outcome(r, "rises"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig5FailsOnTheSquareRootForm) {
  // Ref. [7]'s form with its onset at the paper's 0.58: the onset agrees, the shape does not.
  write("fig5.dat", {w_sat([](double x) { return x < 0.58 ? 1.2e-3 : 1.2e-3 + 6e-3 * std::sqrt(x - 0.58); })});
  const auto r = check("fig5");
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(condition(r, "sigmoid_better"));
}
TEST_F(Controls, Fig5FailsOnALateOnset) {
  // The same sigmoid moved up by 0.07 in C: its onset (0.656) is where the experiment has its
  // transition, not the simulation's 0.58.
  write("fig5.dat", {w_sat([](double x) { return logistic(x, 0.70, 0.025); })});
  const auto r = check("fig5");
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(condition(r, "half_slope_onset"));
}
TEST_F(Controls, Fig5FailsWhenTheTopIsNotSeen) {
  // Still steepening at the last point: no slowing "again for large C".
  write("fig5.dat", {w_sat([](double x) { return 1.2e-3 + 0.1 * std::pow(std::max(0.0, x - 0.45), 3.0); })});
  EXPECT_FALSE(condition(check("fig5"), "slow_fast_slow"));
}

// ---- Fig. 6: the oscillatory driving ------------------------------------------------------------

std::vector<Table> fig6_tables(double undriven_rise) {
  std::vector<Point> ps;
  for (std::size_t i = 0; i < kScan.size(); ++i) ps.push_back(area_point(kScan[i], 0.5 * i / (kScan.size() - 1.0)));
  return {series(layout::kMainSeries, ps), series("no oscillation", {area_point(0.717, undriven_rise)})};
}
TEST_F(Controls, Fig6UndrivenStaysMixedPasses) {
  write("fig6.dat", fig6_tables(0.02));
  EXPECT_TRUE(check("fig6").passed) << check("fig6").measured;
}
TEST_F(Controls, Fig6FailsWhenTheLateAreaDoesNotRiseWithC) {
  std::vector<Point> ps;
  for (double x : kScan) ps.push_back(area_point(x, 0.02));
  write("fig6.dat", {series(layout::kMainSeries, ps), series("no oscillation", {area_point(0.717, 0.02)})});
  const auto r = check("fig6");
  EXPECT_NE(outcome(r, "rises"), granseg::figures::Outcome::kHolds) << r.measured;
  EXPECT_EQ(outcome(r, "segregated_driven"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig6FailsWhenTheUndrivenSceneSegregatesToo) {
  write("fig6.dat", fig6_tables(0.5));
  EXPECT_FALSE(condition(check("fig6"), "still_mixed"));
}

// ---- Figs. 7 and 8: Voronoi histograms ---------------------------------------------------------

// A histogram block and its peaks for both cell rules (the same here): peaks as (position,
// significance); the main peak is given.
struct Hist {
  double c;
  std::vector<std::pair<double, double>> peaks;
  double main_peak;
};
std::vector<Table> voronoi_tables(const std::vector<Hist>& hs, bool peaks_first) {
  Table peaks = with_holds(layout::kPeaksBlock);
  peaks.columns = {"C", "rule", "peak_index", "position", "height", "width_3/4", "width_status", "significance"};
  std::vector<Table> blocks;
  for (const auto& h : hs) {
    Table t = with_holds(layout::kHistogramBlock);
    t.keys.emplace_back(layout::kC, fmt(h.c));
    for (const char* suffix : {"", "_clipped"}) {
      t.keys.emplace_back(std::string(layout::kMainPeak) + suffix, fmt(h.main_peak));
      t.keys.emplace_back(std::string(layout::kMainPeakShare) + suffix, "0.6");
    }
    t.columns = {"rho", "density", "density_clipped"};
    t.rows.push_back({0.5, 1.0, 1.0});
    blocks.push_back(t);
    for (int rule = 0; rule < 2; ++rule)
      for (std::size_t i = 0; i < h.peaks.size(); ++i)
        peaks.rows.push_back({h.c, double(rule), double(i), h.peaks[i].first, 2.0, 0.1, 0.0, h.peaks[i].second});
  }
  if (peaks_first)
    blocks.insert(blocks.begin(), peaks);
  else
    blocks.push_back(peaks);
  return blocks;
}
// The paper's picture: one low peak at low C, two in between, the main one high at high C, and a
// low-density peak at every C.
std::vector<Hist> crossover() {
  return {{0.401, {{0.18, 12}}, 0.18},
          {0.582, {{0.14, 9}, {0.6, 4}}, 0.14},
          {0.627, {{0.1, 8}, {0.7, 5}}, 0.7},
          {0.740, {{0.06, 10}, {0.78, 6}}, 0.78}};
}
// No segregation: every histogram peaked at low density.
std::vector<Hist> mixed_everywhere() {
  return {
      {0.401, {{0.18, 12}}, 0.18}, {0.582, {{0.2, 11}}, 0.2}, {0.627, {{0.22, 11}}, 0.22}, {0.740, {{0.25, 10}}, 0.25}};
}
TEST_F(Controls, Fig7CrossoverPasses) {
  write("fig7.dat", voronoi_tables(crossover(), false));
  EXPECT_TRUE(check("fig7").passed) << check("fig7").measured;
}
TEST_F(Controls, Fig7FailsWithoutSegregation) {
  write("fig7.dat", voronoi_tables(mixed_everywhere(), false));
  EXPECT_FALSE(check("fig7").passed);
}
TEST_F(Controls, Fig7FailsWhenTheSecondPeakIsNoise) {
  // The high-density bumps stand only 2 standard errors out of the histogram.
  auto h = crossover();
  for (auto& x : h)
    for (auto& p : x.peaks)
      if (p.first > 0.5) p.second = 2.0;
  h.back().main_peak = 0.06;
  write("fig7.dat", voronoi_tables(h, false));
  EXPECT_FALSE(check("fig7").passed);
}
TEST_F(Controls, Fig8LowDensityPeakAtEveryCPasses) {
  write("fig8.dat", voronoi_tables(crossover(), true));
  EXPECT_TRUE(check("fig8").passed) << check("fig8").measured;
}
TEST_F(Controls, Fig8FailsWhenTheLowPeakIsTheWallCellsAlone) {
  // The low-density peak at the highest C only under the paper's cell rule: with the cells
  // clipped to the box it is gone, so it is made by the open wall cells, not by isolated c's.
  auto t = voronoi_tables(crossover(), true);
  Table& peaks = t.front();
  std::erase_if(peaks.rows, [](const std::vector<double>& r) { return r[0] == 0.740 && r[1] == 1 && r[3] < 0.5; });
  write("fig8.dat", t);
  EXPECT_EQ(outcome(check("fig8"), "low_peak_always"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig8FailsOnTheExperimentsSinglePeakMovingRight) {
  // The experiment's Fig. 8: one maximum that moves steadily to the right, no isolated c's.
  write("fig8.dat", voronoi_tables({{0.401, {{0.18, 12}}, 0.18},
                                    {0.582, {{0.4, 9}}, 0.4},
                                    {0.627, {{0.6, 8}}, 0.6},
                                    {0.740, {{0.78, 10}}, 0.78}},
                                   true));
  const auto r = check("fig8");
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(condition(r, "low_peak_always"));
}

// ---- Figs. 9-12: late available area -----------------------------------------------------------

TEST_F(Controls, Fig9LowNoiseSegregatesEverywherePasses) {
  write("fig9.dat", {series("sigma -> 0.1 sigma", {area_point(0.401, 0.25), area_point(0.491, 0.35),
                                                   area_point(0.582, 0.45), area_point(0.672, 0.55)}),
                     series("standard", {area_point(0.401, 0.0), area_point(0.672, 0.25)})});
  EXPECT_TRUE(check("fig9").passed) << check("fig9").measured;
}
TEST_F(Controls, Fig9FailsWhenLowNoiseChangesNothing) {
  // The low-noise curve equal to the standard parameters' (mixed at low C, as the standard).
  write("fig9.dat", {series("sigma -> 0.1 sigma", {area_point(0.401, 0.0), area_point(0.491, 0.05),
                                                   area_point(0.582, 0.15), area_point(0.672, 0.25)}),
                     series("standard", {area_point(0.401, 0.0), area_point(0.672, 0.25)})});
  EXPECT_FALSE(condition(check("fig9"), "all_segregated"));
}
TEST_F(Controls, Fig9FailsWhenTheStandardNoiseSegregatesToo) {
  // Noise without effect: the standard parameters segregate at the lowest C as well.
  write("fig9.dat", {series("sigma -> 0.1 sigma", {area_point(0.401, 0.25), area_point(0.491, 0.35),
                                                   area_point(0.582, 0.45), area_point(0.672, 0.55)}),
                     series("standard", {area_point(0.401, 0.25), area_point(0.672, 0.55)})});
  EXPECT_FALSE(condition(check("fig9"), "noise_prevents"));
}

std::vector<Table> scan(const std::vector<double>& rises) {
  std::vector<Point> ps;
  const std::vector<double> xs = {0.35, 0.45, 0.55, 0.65};
  for (std::size_t i = 0; i < rises.size(); ++i) ps.push_back(area_point(xs[i], rises[i]));
  return {series(layout::kMainSeries, ps)};
}
TEST_F(Controls, Fig10MixedThenSegregatedPasses) {
  write("fig10.dat", scan({0.0, 0.02, 0.1, 0.3}));
  EXPECT_TRUE(check("fig10").passed) << check("fig10").measured;
}
TEST_F(Controls, Fig10FailsWithBothSpeciesUndriven) {
  // Without the p's driving, identical species do not segregate: a rise of a few thousandths.
  write("fig10.dat", scan({0.0, 0.005, 0.01, 0.02}));
  EXPECT_FALSE(check("fig10").passed);
}
TEST_F(Controls, Fig10FailsWhenTheIndexFallsWithC) {
  // Segregated at the highest C but more so at the lowest: not "as for the standard parameters".
  write("fig10.dat", scan({0.5, 0.4, 0.3, 0.2}));
  EXPECT_EQ(outcome(check("fig10"), "increases_with_C"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig10FailsOnARiseSignificantButSmall) {
  // A rise of 0.0045 in the available area, 15 errors of 0.0003 but 2 % of the way to one
  // cluster: significant, not segregated.
  Table t = series(layout::kMainSeries, {{0.35, 0.55, 3e-4, 0.55, 3e-4, 0.75}, {0.65, 0.5545, 3e-4, 0.55, 3e-4, 0.75}});
  write("fig10.dat", {t});
  EXPECT_FALSE(check("fig10").passed);
}
TEST_F(Controls, Fig12MixedThenSegregatedPasses) {
  write("fig12.dat", scan({0.0, 0.02, 0.1, 0.3}));
  EXPECT_TRUE(check("fig12").passed) << check("fig12").measured;
}
TEST_F(Controls, Fig12FailsWithBothSpeciesUndriven) {
  write("fig12.dat", scan({0.0, 0.0, 0.01, 0.01}));
  EXPECT_FALSE(check("fig12").passed);
}
TEST_F(Controls, Fig11SegregatedAtLowNoiseMixedAtHighPasses) {
  write("fig11.dat", {series(layout::kMainSeries,
                             {area_point(0.1, 0.4), area_point(0.3, 0.35), area_point(1, 0.07), area_point(3, -0.1)})});
  EXPECT_TRUE(check("fig11").passed) << check("fig11").measured;
}
TEST_F(Controls, Fig11FailsWhenNoiseDoesNotMatter) {
  write("fig11.dat", {series(layout::kMainSeries,
                             {area_point(0.1, 0.3), area_point(0.3, 0.3), area_point(1, 0.3), area_point(3, 0.3)})});
  const auto r = check("fig11");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(outcome(r, "falls"), granseg::figures::Outcome::kHolds);
  EXPECT_EQ(outcome(r, "mixed_high_noise"), granseg::figures::Outcome::kFails);
}

// ---- Figs. 13-15: where the c's go -------------------------------------------------------------

Table walls(double rise, double x_late, double y_late) {
  return domains(0.604, rise,
                 {{"wall_density_x", 1.0, x_late, 0.1},
                  {"wall_density_y", 1.0, y_late, 0.1},
                  {"groups", 1.0, 4.0, 0.5},
                  {"wall_attached_fraction", 0.1, 0.3, 0.03}});
}
TEST_F(Controls, Fig13CongregationAtTheWallsPasses) {
  write("fig13.summary.dat", {walls(0.3, 2.7, 3.2)});
  EXPECT_TRUE(check("fig13").passed) << check("fig13").measured;
}
TEST_F(Controls, Fig13FailsOnSegregationInTheBulk) {
  // Domains in the middle of the tray, the wall strips no denser than the bulk.
  write("fig13.summary.dat", {walls(0.3, 0.6, 0.8)});
  const auto r = check("fig13");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(outcome(r, "at_walls"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig13IsJudgedWhereTheScanSegregates) {
  // Mixed at C = 0.50 (its walls uncrowded), segregated at the walls at 0.60: holds; segregated in
  // the bulk at 0.70 as well: fails.
  const Table mixed = domains(0.50, 0.01, {{"wall_density_x", 1.0, 1.0, 0.1}, {"wall_density_y", 1.0, 1.1, 0.1}});
  const Table walls = domains(0.60, 0.3, {{"wall_density_x", 1.0, 2.8, 0.1}, {"wall_density_y", 1.0, 3.2, 0.1}});
  const Table bulk = domains(0.70, 0.3, {{"wall_density_x", 1.0, 0.8, 0.1}, {"wall_density_y", 1.0, 0.9, 0.1}});
  write("fig13.summary.dat", {mixed, walls});
  EXPECT_TRUE(check("fig13").passed) << check("fig13").measured;
  write("fig13.summary.dat", {mixed, walls, bulk});
  EXPECT_EQ(outcome(check("fig13"), "at_walls"), granseg::figures::Outcome::kFails);
  // Nothing segregates: nothing to place at the walls.
  write("fig13.summary.dat", {mixed});
  EXPECT_EQ(outcome(check("fig13"), "at_walls"), granseg::figures::Outcome::kUnresolved);
}
TEST_F(Controls, Fig13DoesNotCountWallsTheStartAlreadyCrowds) {
  // The wall strips dense from the start (the replica initial condition) and no denser late.
  write("fig13.summary.dat",
        {domains(0.604, 0.3, {{"wall_density_x", 2.8, 2.8, 0.1}, {"wall_density_y", 2.9, 2.9, 0.1}})});
  EXPECT_FALSE(condition(check("fig13"), "at_walls"));
}
TEST_F(Controls, Fig14SegregationAwayFromTheWallsPasses) {
  write("fig14.summary.dat", {walls(0.2, 0.5, 0.5)});
  EXPECT_TRUE(check("fig14").passed) << check("fig14").measured;
}
TEST_F(Controls, Fig14FailsOnAFig13State) {
  // The c's at the top and bottom walls, as Fig. 13 shows them.
  write("fig14.summary.dat", {walls(0.3, 0.8, 3.2)});
  const auto r = check("fig14");
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(condition(r, "not_at_y_walls"));
}
TEST_F(Controls, Fig14IsJudgedWhereTheScanSegregates) {
  // Mixed at C = 0.60 (its walls do not matter), segregated at 0.70 off the walls: holds; the same
  // with the c's at the y walls at 0.70: fails.
  write("fig14.summary.dat",
        {domains(0.60, 0.02, {{"wall_density_x", 1.0, 0.9, 0.1}, {"wall_density_y", 1.0, 3.0, 0.1}}),
         domains(0.70, 0.3, {{"wall_density_x", 1.0, 0.5, 0.1}, {"wall_density_y", 1.0, 0.6, 0.1}})});
  EXPECT_TRUE(check("fig14").passed) << check("fig14").measured;
  write("fig14.summary.dat",
        {domains(0.60, 0.02, {{"wall_density_x", 1.0, 0.9, 0.1}, {"wall_density_y", 1.0, 1.0, 0.1}}),
         domains(0.70, 0.3, {{"wall_density_x", 1.0, 0.5, 0.1}, {"wall_density_y", 1.0, 3.0, 0.1}})});
  EXPECT_EQ(outcome(check("fig14"), "not_at_y_walls"), granseg::figures::Outcome::kFails);
}
TEST_F(Controls, Fig14FailsWithoutSegregation) {
  write("fig14.summary.dat", {walls(0.02, 0.9, 0.9)});
  EXPECT_FALSE(condition(check("fig14"), "segregated"));
}
TEST_F(Controls, Fig15GroupsSomeAtTheWallsPasses) {
  write("fig15.summary.dat", {walls(0.3, 1.5, 1.5)});
  EXPECT_TRUE(check("fig15").passed) << check("fig15").measured;
}
TEST_F(Controls, Fig15FailsOnOneClusterAtTheWall) {
  // Everything in one group attached to a wall: no groups in the centre.
  write("fig15.summary.dat",
        {domains(0.604, 0.5, {{"groups", 1.0, 1.0, 0.1}, {"wall_attached_fraction", 0.1, 1.0, 0.01}})});
  const auto r = check("fig15");
  EXPECT_FALSE(condition(r, "groups"));
  EXPECT_FALSE(condition(r, "some_at_walls"));
}
TEST_F(Controls, Fig15DoesNotCountTheMixedStartsChanceGroups) {
  // Three chance groups at the start, as many late: a mixed state's, not coagulation's.
  write("fig15.summary.dat",
        {domains(0.604, 0.3, {{"groups", 3.0, 3.2, 0.1}, {"wall_attached_fraction", 0.1, 0.3, 0.03}})});
  EXPECT_FALSE(condition(check("fig15"), "groups"));
}
TEST_F(Controls, Fig15FailsWithoutCoagulation) {
  write("fig15.summary.dat",
        {domains(0.604, 0.01, {{"groups", 0.5, 0.5, 0.2}, {"wall_attached_fraction", 0.0, 0.0, 0.01}})});
  EXPECT_FALSE(check("fig15").passed);
}

// ---- The claims file and the code agree --------------------------------------------------------

TEST_F(Controls, AMissingTableFailsTheClaimAndSaysWhich) {
  const auto r = check("fig5");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.measured.find("fig5.dat"), std::string::npos) << r.measured;
}
TEST_F(Controls, AClaimsFileWithAConditionTheCodeDoesNotCheckIsAnError) {
  const fs::path claims = dir_ / "claims.toml";
  {
    std::ofstream f(claims);
    f << "[defaults]\nz_rise = 3.0\nsegregation_index = 0.1\n"
         "[fig10]\nquote = \"q\"\nconditions = [ { id = \"mixed_low\" }, { id = \"segregated_high\" }, { id = \"typo\" "
         "} ]\n";
  }
  write("fig10.dat", scan({0.0, 0.02, 0.1, 0.3}));
  EXPECT_THROW(granseg::figures::check_claim("fig10", dir_.string(), "quick", claims.string()), std::runtime_error);
}

// ---- The figure's outcome: data and controls, through the command line's judge ----------------

namespace gf = granseg::figures;

// A claims file of one figure whose control must fail `segregated_high`.
class Outcomes : public Controls {
 protected:
  std::string claims() {
    const fs::path claims = dir_ / "claims.toml";
    std::ofstream f(claims);
    f << "[defaults]\nz_rise = 3.0\nz_resolve = 2.0\nsegregation_index = 0.1\n"
         "[fig10]\nquote = \"q\"\nconditions = [ { id = \"mixed_low\" }, { id = \"segregated_high\" }, "
         "{ id = \"increases_with_C\" } ]\ncontrols = { p_undriven = [\"segregated_high\"] }\n";
    return claims.string();
  }
  void write_control(const std::vector<Table>& tables) {
    fs::create_directories(dir_ / "control-p_undriven");
    granseg::analysis::write_tables((dir_ / "control-p_undriven" / "fig10.dat").string(), tables);
  }
  gf::Verdict judge() { return gf::judge_figure("fig10", dir_.string(), "quick", claims(), {"p_undriven"}); }
};

TEST_F(Outcomes, ReproducedWhenTheDataHoldAndTheControlFails) {
  write("fig10.dat", scan({0.0, 0.02, 0.1, 0.3}));
  write_control(scan({0.0, 0.0, 0.01, 0.01}));
  const gf::Verdict v = judge();
  EXPECT_EQ(v.outcome, gf::FigureOutcome::kReproduced) << v.why();
}
TEST_F(Outcomes, NotResolvedWhenTheControlMeetsTheMechanismToo) {
  write("fig10.dat", scan({0.0, 0.02, 0.1, 0.3}));
  write_control(scan({0.0, 0.02, 0.1, 0.3}));
  const gf::Verdict v = judge();
  EXPECT_EQ(v.outcome, gf::FigureOutcome::kNotResolved) << v.why();
  EXPECT_EQ(v.of(*v.claim.condition("segregated_high")), gf::Outcome::kUnresolved);
}
TEST_F(Outcomes, NotResolvedWithoutTheControlsTable) {
  write("fig10.dat", scan({0.0, 0.02, 0.1, 0.3}));
  EXPECT_EQ(judge().outcome, gf::FigureOutcome::kNotResolved);
}
TEST_F(Outcomes, NotReproducedWhenAConditionFails) {
  // The paper-scale picture of Fig. 10: mixed at every C.
  write("fig10.dat", scan({0.0, 0.0, 0.01, 0.02}));
  write_control(scan({0.0, 0.0, 0.01, 0.01}));
  const gf::Verdict v = judge();
  EXPECT_EQ(v.outcome, gf::FigureOutcome::kNotReproduced) << v.why();
  EXPECT_NE(v.why().find("segregated_high"), std::string::npos) << v.why();
}
TEST_F(Outcomes, ClaimsAndFiguresMustNameTheSameControls) {
  write("fig10.dat", scan({0.0, 0.02, 0.1, 0.3}));
  EXPECT_THROW(gf::judge_figure("fig10", dir_.string(), "quick", claims(), {}), std::runtime_error);
  EXPECT_THROW(gf::judge_figure("fig10", dir_.string(), "quick", claims(), {"p_undriven", "other"}),
               std::runtime_error);
}
TEST_F(Outcomes, TheCommittedOutcomeIsReadWithWhereItIsWritten) {
  const fs::path file = dir_ / "outcomes.toml";
  {
    std::ofstream f(file);
    f << "[quick]\nfig10 = { outcome = \"not reproduced\", measured = \"index 0.02 +- 0.03\" }\n"
         "fig11 = { outcome = \"passes\", measured = \"x\" }\nfig12 = { outcome = \"reproduced\" }\n";
  }
  const gf::ExpectedOutcome e = gf::expected_outcome("fig10", "quick", file.string());
  EXPECT_TRUE(e.found);
  EXPECT_EQ(e.outcome, gf::FigureOutcome::kNotReproduced);
  EXPECT_NE(e.where.find("outcomes.toml:2"), std::string::npos) << e.where;
  EXPECT_FALSE(gf::expected_outcome("fig10", "paper", file.string()).found);
  EXPECT_THROW(gf::expected_outcome("fig11", "quick", file.string()), std::runtime_error);  // not an outcome word
  EXPECT_THROW(gf::expected_outcome("fig12", "quick", file.string()), std::runtime_error);  // no numbers
}
// Every figure of the real files: each control of figures.toml has its conditions in claims.toml,
// each naming a condition the figure judges, and every profile has an expectation per figure.
TEST(RealClaims, EveryFigureHasControlsWhoseConditionsItJudges) {
  const gf::PlanPaths paths{std::string(GRANSEG_SOURCE_DIR) + "/paper_params", fs::temp_directory_path().string()};
  for (const auto& id : gf::figure_ids(paths)) {
    const auto controls = gf::figure_controls(id, paths);
    EXPECT_FALSE(controls.empty()) << id << " has no control";
    const auto named = gf::claim_controls(id, kClaims);
    for (const auto& c : controls) {
      const auto it = named.find(c.name);
      EXPECT_TRUE(it != named.end() && !it->second.empty()) << id << " control " << c.name;
    }
    const auto e = gf::expected_outcome(id, "quick", std::string(GRANSEG_SOURCE_DIR) + "/paper_params/outcomes.toml");
    EXPECT_TRUE(e.found) << id << " has no expected outcome at the quick profile";
  }
}

}  // namespace
