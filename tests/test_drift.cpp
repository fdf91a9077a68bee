// The nightly: its profile (the paper's with one setting changed, and the paper's notes), and its
// drift check (figures/pipeline/drift.*): what it reads from a figure's tables, the Bonferroni
// threshold against exact normal quantiles, a false-drift rate no higher than stated on
// simulated undrifted nights, and the drifts it must catch (a shifted value, a lost measure, a
// moved peak).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "analysis/tables.hpp"
#include "figures/pipeline/drift.hpp"
#include "figures/pipeline/figure_tables.hpp"
#include "figures/pipeline/plan.hpp"

namespace {

using namespace granseg::figures;
using granseg::analysis::Table;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("granseg_test_drift_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A saturation table: one series of `n` points whose late values carry errors, and a fit
// parameter with its error, as figure_data.cpp writes them.
std::vector<Table> saturation_tables(int n, double shift_of_point_2 = 0) {
  Table t;
  t.keys = {{layout::kBlock, layout::kSeriesBlock},
            {layout::kSeries, "no oscillation"},
            {"sqrt_C_t", "0.58"},
            {"sqrt_C_t_err", "0.001"}};
  t.columns = {"x", "late", "late_error", "fits_failed"};
  for (int i = 0; i < n; ++i) t.rows.push_back({0.4 + 0.01 * i, 1.0 + i + (i == 2 ? shift_of_point_2 : 0), 0.1, 0});
  return {t};
}

Measure find(const std::vector<Measure>& ms, const std::string& name) {
  for (const auto& m : ms)
    if (m.name == name) return m;
  ADD_FAILURE() << "no measure " << name;
  return {};
}

PlanPaths source_paths() { return {std::string(GRANSEG_SOURCE_DIR) + "/paper_params", scratch("cache").string()}; }

std::string resolved(const std::string& fig, const std::string& profile) {
  return plan_figure(fig, profile, source_paths(), 1).all_runs().front()->resolved_scene;
}

std::string line_with(const std::string& text, const std::string& key) {
  const auto at = text.find("\n" + key + " = ");
  if (at == std::string::npos) return "";
  return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
}

TEST(NightlyProfile, IsThePaperProfileWithTheChartsUpdateInterval) {
  for (const char* fig : {"fig1", "fig5", "fig15"}) {
    const std::string nightly = resolved(fig, "nightly"), paper = resolved(fig, "paper");
    // The resolved scene holds t_minupdate in s: 0.02 min tau against the paper's 0.01.
    const auto seconds = [](const std::string& line) { return std::stod(line.substr(line.find('=') + 1)); };
    ASSERT_FALSE(line_with(paper, "t_minupdate").empty()) << paper;
    EXPECT_NEAR(seconds(line_with(nightly, "t_minupdate")), 2 * seconds(line_with(paper, "t_minupdate")), 1e-15) << fig;
    for (const char* key : {"length_x", "length_y", "duration", "count", "position_every", "replicas_per_side"})
      EXPECT_EQ(line_with(nightly, key), line_with(paper, key)) << fig << " " << key;
  }
  EXPECT_EQ(plan_figure("fig5", "nightly", source_paths(), 1).runs_per_point,
            plan_figure("fig5", "paper", source_paths(), 1).runs_per_point);
  // The paper profile's notes on its known discrepancies hold for the nightly too.
  EXPECT_EQ(profile_notes("fig10", "nightly", source_paths()).known_discrepancy,
            profile_notes("fig10", "paper", source_paths()).known_discrepancy);
  EXPECT_FALSE(profile_notes("fig10", "nightly", source_paths()).known_discrepancy.empty());
}

TEST(NightlyProfile, AnUnknownProfileListsTheProfiles) {
  try {
    plan_figure("fig1", "nighty", source_paths(), 1);
    FAIL() << "an unknown profile was planned";
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("nightly, paper, quick"), std::string::npos) << e.what();
  }
}

TEST(Bonferroni, ThresholdsAreTheNormalQuantiles) {
  // Two-sided 1 % for one comparison: the 0.995 quantile, 2.5758293; for 100, the 1 - 5e-5 one.
  EXPECT_NEAR(bonferroni_z(1, 0.01), 2.5758293, 1e-6);
  EXPECT_NEAR(bonferroni_z(100, 0.01), 3.8905919, 1e-6);
}

TEST(Measures, ColumnsAndKeysWithTheirErrors) {
  const fs::path dir = scratch("measures");
  granseg::analysis::write_tables((dir / "fig5.dat").string(), saturation_tables(3));
  const auto ms = figure_measures("fig5", dir.string());
  ASSERT_EQ(ms.size(), 4u);  // three late values and the fit parameter; fits_failed has no error
  const Measure late = find(ms, "series:no_oscillation/x=0.42/late");
  EXPECT_DOUBLE_EQ(late.value, 3.0);
  EXPECT_DOUBLE_EQ(late.error, 0.1);
  EXPECT_FALSE(late.resolution);
  EXPECT_DOUBLE_EQ(find(ms, "series:no_oscillation/sqrt_C_t").error, 0.001);
  EXPECT_THROW(figure_measures("fig6", dir.string()), std::runtime_error);  // no table
}

TEST(Measures, FileRoundTripAndBadRowNamesItsLine) {
  const fs::path dir = scratch("file");
  const std::vector<Measure> ms = {{"a/late", 1.0 / 3.0, 0.01, false}, {"peaks/C=0.4/main_position", 0.18, 0.04, true}};
  write_measures((dir / "m.dat").string(), ms, {"provenance line"});
  const auto back = read_measures((dir / "m.dat").string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].value, ms[0].value);  // 17 digits: exact
  EXPECT_TRUE(back[1].resolution);
  std::ofstream((dir / "bad.dat").string()) << "# header\nname 1 0.1 sometimes\n";
  try {
    read_measures((dir / "bad.dat").string());
    FAIL() << "a bad kind was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.dat:2:"), std::string::npos) << e.what();
  }
}

TEST(Drift, IdenticalTablesDoNotDrift) {
  const fs::path dir = scratch("same");
  granseg::analysis::write_tables((dir / "fig5.dat").string(), saturation_tables(30));
  const auto ms = figure_measures("fig5", dir.string());
  const DriftResult d = compare_measures(ms, ms, 0.01);
  EXPECT_FALSE(d.drift()) << d.text();
  EXPECT_EQ(d.compared, 31);
}

// The negative control: one value of thirty moved by 6 combined errors (0.1 each, so 0.85)
// drifts, and the report names it; moved by 2 combined errors, it is within the threshold (3.6).
TEST(Drift, AShiftedValueDriftsAndIsNamed) {
  const fs::path ref = scratch("ref"), now = scratch("now"), near = scratch("near");
  granseg::analysis::write_tables((ref / "fig5.dat").string(), saturation_tables(30));
  granseg::analysis::write_tables((now / "fig5.dat").string(), saturation_tables(30, 6 * std::hypot(0.1, 0.1)));
  granseg::analysis::write_tables((near / "fig5.dat").string(), saturation_tables(30, 2 * std::hypot(0.1, 0.1)));
  const auto r = figure_measures("fig5", ref.string());
  const DriftResult d = compare_measures(figure_measures("fig5", now.string()), r, 0.01);
  ASSERT_TRUE(d.drift());
  ASSERT_EQ(d.drifted.size(), 1u);
  EXPECT_NE(d.drifted[0].find("x=0.42/late"), std::string::npos) << d.drifted[0];
  EXPECT_FALSE(compare_measures(figure_measures("fig5", near.string()), r, 0.01).drift());
}

TEST(Drift, AMeasureLostFromTheTablesDrifts) {
  const std::vector<Measure> ref = {{"a", 1, 0.1, false}, {"b", 2, 0.1, false}};
  const DriftResult d = compare_measures({ref[0]}, ref, 0.01);
  EXPECT_TRUE(d.drift());
  EXPECT_EQ(d.missing, 1);
}

TEST(Drift, APeakDriftsWhenItMovesMoreThanABin) {
  const std::vector<Measure> ref = {{"peaks/C=0.74/rule=0/main_position", 0.82, 0.04, true}};
  EXPECT_FALSE(compare_measures({{ref[0].name, 0.78, 0.04, true}}, ref, 0.01).drift());  // one bin
  EXPECT_TRUE(compare_measures({{ref[0].name, 0.74, 0.04, true}}, ref, 0.01).drift());   // two bins
}

// The error model: measures that scatter as their stated errors say. On 4000 simulated
// undrifted nights of 30 measures the false-drift fraction must not exceed the stated 1 % by
// more than three binomial standard errors (sqrt(0.01 * 0.99 / 4000) = 0.0016); Bonferroni
// makes it at most 1 % (here about 0.995 %, the measures being independent).
TEST(Drift, FalseDriftRateOfUndriftedNightsIsAtMostTheStatedOne) {
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> gauss;
  std::vector<Measure> ref;
  for (int i = 0; i < 30; ++i) {
    Measure m;
    m.name = std::to_string(i);  // (a literal prepended here trips GCC 12's -Wrestrict)
    m.value = 1.0;
    m.error = 0.1;
    ref.push_back(m);
  }
  const int nights = 4000;
  int false_drifts = 0;
  for (int night = 0; night < nights; ++night) {
    std::vector<Measure> now = ref, r = ref;
    for (int i = 0; i < 30; ++i) {
      now[i].value += 0.1 * gauss(rng);
      r[i].value += 0.1 * gauss(rng);
    }
    false_drifts += compare_measures(now, r, 0.01).drift() ? 1 : 0;
  }
  EXPECT_LE(static_cast<double>(false_drifts) / nights, 0.01 + 3 * 0.0016) << false_drifts << " of " << nights;
  EXPECT_GT(false_drifts, 0);  // the check is not simply blind
}

}  // namespace
