// The nightly: its profile (the paper's with one setting changed, and the paper's notes), and its
// drift check (figures/pipeline/drift.*): what it reads from a figure's tables, the Bonferroni
// threshold against exact normal and Student quantiles, the realisation scale recovered from
// simulated realisations, a false-drift rate no higher than stated on simulated undrifted nights
// (also where realisations scatter beyond their own errors), and the drifts it must catch (a
// shifted value, a lost measure, a moved or lost peak).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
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
  // The controls run at the nightly profile as at the paper's: the same scenes and sizes.
  for (const auto& c : figure_controls("fig10", source_paths()))
    EXPECT_EQ(plan_figure("fig10", "nightly", source_paths(), 1, c.name).all_runs().size(),
              plan_figure("fig10", "paper", source_paths(), 1, c.name).all_runs().size());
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

TEST(Bonferroni, WithAnEstimatedScaleThresholdsAreStudentQuantiles) {
  // Student's t, two-sided 1 %: 3.1692727 with 10 degrees of freedom, 2.7499957 with 30 (tables).
  EXPECT_NEAR(bonferroni_z(1, 0.01, 10), 3.1692727, 1e-6);
  EXPECT_NEAR(bonferroni_z(1, 0.01, 30), 2.7499957, 1e-6);
  EXPECT_GT(bonferroni_z(20, 0.01, 18), bonferroni_z(20, 0.01));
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
  write_measures((dir / "m.dat").string(), ms, {"provenance line"}, {{"a/late", {2.5, 17}}, {"*", {1.5, 4}}});
  const Reference back = read_measures((dir / "m.dat").string());
  ASSERT_EQ(back.measures.size(), 2u);
  EXPECT_EQ(back.measures[0].value, ms[0].value);  // 17 digits: exact
  EXPECT_TRUE(back.measures[1].resolution);
  ASSERT_EQ(back.scales.size(), 2u);
  EXPECT_DOUBLE_EQ(back.scales.at("a/late").factor, 2.5);
  EXPECT_EQ(back.scales.at("a/late").dof, 17);
  EXPECT_EQ(back.scales.at("*").dof, 4);
  write_measures((dir / "plain.dat").string(), ms, {});
  EXPECT_TRUE(read_measures((dir / "plain.dat").string()).scales.empty());  // no scale rows: errors as they are
  for (const char* bad : {"name 1 0.1 sometimes\n", "realisation_scale a 0.5 10\n", "realisation_scale a 2 1.5\n",
                          "realisation_scale 2 10\n"}) {
    std::ofstream((dir / "bad.dat").string()) << "# header\n" << bad;
    try {
      read_measures((dir / "bad.dat").string());
      FAIL() << "read: " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.dat:2:"), std::string::npos) << e.what();
    }
  }
}

TEST(Drift, IdenticalTablesDoNotDrift) {
  const fs::path dir = scratch("same");
  granseg::analysis::write_tables((dir / "fig5.dat").string(), saturation_tables(30));
  const auto ms = figure_measures("fig5", dir.string());
  const DriftResult d = compare_measures(ms, {ms, {}}, 0.01);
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
  const Reference r{figure_measures("fig5", ref.string()), {}};
  const DriftResult d = compare_measures(figure_measures("fig5", now.string()), r, 0.01);
  ASSERT_TRUE(d.drift());
  ASSERT_EQ(d.drifted.size(), 1u);
  EXPECT_NE(d.drifted[0].find("x=0.42/late"), std::string::npos) << d.drifted[0];
  EXPECT_FALSE(compare_measures(figure_measures("fig5", near.string()), r, 0.01).drift());
}

TEST(Drift, AMeasureLostFromTheTablesDrifts) {
  const std::vector<Measure> ref = {{"a", 1, 0.1, false}, {"b", 2, 0.1, false}};
  const DriftResult d = compare_measures({ref[0]}, {ref, {}}, 0.01);
  EXPECT_TRUE(d.drift());
  EXPECT_EQ(d.missing, 1);
}

// A peaks block as figure_data.cpp writes it (one compacity, the paper's rule) and a histogram
// block for the bin width (0.04): peaks at the given positions, heights and significances, each
// height's error 0.05.
std::vector<Table> peak_tables(const std::vector<std::array<double, 3>>& peaks) {
  Table h;
  h.keys = {{layout::kBlock, layout::kHistogramBlock}, {layout::kC, "0.717"}};
  h.columns = {"rho", "density", "density_clipped"};
  h.rows = {{0.02, 1, 1}, {0.06, 1, 1}};
  Table t;
  t.keys = {{layout::kBlock, layout::kPeaksBlock}};
  t.columns = {"C",         "rule",         "peak_index",   "position",    "height",
               "width_3/4", "width_status", "significance", "height_error"};
  for (std::size_t i = 0; i < peaks.size(); ++i)
    t.rows.push_back({0.717, 0, static_cast<double>(i), peaks[i][0], peaks[i][1], 0.1, 0, peaks[i][2], 0.05});
  return {t, h};
}

std::vector<Measure> peak_measures_of(const std::string& name, const std::vector<std::array<double, 3>>& peaks) {
  const fs::path dir = scratch(name);
  granseg::analysis::write_tables((dir / "fig8.dat").string(), peak_tables(peaks));
  return figure_measures("fig8", dir.string());
}

// Each significant peak (3 standard errors out) by position: position, height, and their number.
TEST(Measures, EverySignificantPeakWithItsHeight) {
  const auto ms = peak_measures_of("peaks", {{0.02, 2.07, 70}, {0.74, 1.80, 42}, {0.5, 0.2, 1}});
  ASSERT_EQ(ms.size(), 5u);  // the count, and two peaks' positions and heights; the third is not significant
  EXPECT_EQ(find(ms, "peaks/C=0.717/rule=0/count").value, 2);
  EXPECT_DOUBLE_EQ(find(ms, "peaks/C=0.717/rule=0/peak=2/position").value, 0.74);
  EXPECT_NEAR(find(ms, "peaks/C=0.717/rule=0/peak=2/position").error, 0.04, 1e-12);
  const Measure h = find(ms, "peaks/C=0.717/rule=0/peak=1/height");
  EXPECT_DOUBLE_EQ(h.value, 2.07);
  EXPECT_DOUBLE_EQ(h.error, 0.05);
  EXPECT_FALSE(h.resolution);
}

// The top of a plateau (Fig. 7's dense peak at C = 0.74: 1.51, 1.65, 1.65, 1.66, 1.56 at rho =
// 0.70 ... 0.86, each +- 0.026) could have been any bin within two combined errors (0.074) of it:
// 0.74-0.82, so the position's resolution is 0.08, two bins; a sharp peak's is one bin.
TEST(Measures, APlateausTopIsKnownToTheBinsWithinItsErrors) {
  std::vector<Table> tables = peak_tables({{0.82, 1.66, 40}});
  Table& h = tables[1];
  h.rows.clear();
  for (double rho = 0.02; rho < 1; rho += 0.04) h.rows.push_back({rho, 0.1, 0.1});
  const std::vector<double> plateau = {1.51, 1.65, 1.65, 1.66, 1.56};
  for (std::size_t k = 0; k < plateau.size(); ++k) h.rows[17 + k][1] = plateau[k];  // rho = 0.70 + 0.04 k
  tables[0].rows[0][8] = 0.026;
  const fs::path dir = scratch("plateau");
  granseg::analysis::write_tables((dir / "fig7.dat").string(), tables);
  EXPECT_NEAR(find(figure_measures("fig7", dir.string()), "peaks/C=0.717/rule=0/peak=1/position").error, 0.08, 1e-9);
  for (std::size_t k = 0; k < plateau.size(); ++k) h.rows[17 + k][1] = k == 3 ? 1.66 : 0.5;
  granseg::analysis::write_tables((dir / "fig7.dat").string(), tables);
  EXPECT_NEAR(find(figure_measures("fig7", dir.string()), "peaks/C=0.717/rule=0/peak=1/position").error, 0.04, 1e-9);
}

// Two peaks of near-equal height that swap which is higher have not drifted; a peak two bins
// away, or a peak gone, has.
TEST(Drift, PeaksAreJudgedByPositionAndHeightNotByWhichIsHighest) {
  const Reference ref{peak_measures_of("p_ref", {{0.06, 1.80, 60}, {0.74, 1.82, 40}}), {}};
  EXPECT_EQ(measure_group("peaks/C=0.717/rule=0/peak=2/height"), "peaks/rule=0/height");
  EXPECT_FALSE(compare_measures(peak_measures_of("p_swap", {{0.06, 1.84, 60}, {0.74, 1.79, 40}}), ref, 0.01).drift());
  EXPECT_TRUE(compare_measures(peak_measures_of("p_moved", {{0.06, 1.80, 60}, {0.66, 1.82, 40}}), ref, 0.01).drift());
  const DriftResult gone = compare_measures(peak_measures_of("p_gone", {{0.06, 1.80, 60}}), ref, 0.01);
  EXPECT_TRUE(gone.drift());
  EXPECT_NE(gone.text().find("count"), std::string::npos) << gone.text();
}

TEST(Drift, APeakDriftsWhenItMovesMoreThanABin) {
  const Reference ref{{{"peaks/C=0.74/rule=0/peak=2/position", 0.82, 0.04, true}}, {}};
  EXPECT_FALSE(compare_measures({{ref.measures[0].name, 0.78, 0.04, true}}, ref, 0.01).drift());  // one bin
  EXPECT_TRUE(compare_measures({{ref.measures[0].name, 0.74, 0.04, true}}, ref, 0.01).drift());   // two bins
}

// A peak one realisation shows and the other does not cannot judge drift: it is left out.
TEST(RealisationScale, PeaksTheRealisationsDisagreeOnAreNamed) {
  const auto a = peak_measures_of("r_a", {{0.06, 1.80, 60}, {0.74, 1.82, 40}});
  const auto b = peak_measures_of("r_b", {{0.06, 1.80, 60}, {0.66, 1.82, 40}});
  EXPECT_TRUE(realisation_dependent(a, a).empty());
  EXPECT_EQ(realisation_dependent(a, b), std::vector<std::string>{"peaks/C=0.717/rule=0/peak=2/position"});
}

// A realisation of `groups` quantities at `points` points ("q<g>/x=<p>/late"): each the truth
// 1 plus scatter[g] times a normal draw, stated error `error`.
std::vector<Measure> realisation(std::mt19937_64& rng, const std::vector<double>& scatter, int points, double error) {
  std::normal_distribution<double> gauss;
  std::vector<Measure> out;
  for (std::size_t g = 0; g < scatter.size(); ++g)
    for (int p = 0; p < points; ++p) {
      Measure m;
      m.name.assign(1, 'q');  // (built by appends: a literal prepended trips GCC 12's -Wrestrict)
      m.name.append(std::to_string(g)).append("/x=").append(std::to_string(p)).append("/late");
      m.value = 1.0 + scatter[g] * gauss(rng);
      m.error = error;
      out.push_back(m);
    }
  return out;
}

TEST(RealisationScale, AMeasuresGroupIsItsQuantityWithoutItsPoint) {
  EXPECT_EQ(measure_group("domains/C=0.717/largest_fraction_late"), "domains/largest_fraction_late");
  EXPECT_EQ(measure_group("series:main/x=0.627/late"), "series:main/late");
  EXPECT_EQ(measure_group("W/C=0.6722#2/late"), "W/late");
}

// Two quantities at 200 points, one scattering 3 times its errors and one as stated: each
// group's factor is recovered. factor^2 ~ f^2 chi2_200 / 200 has a standard deviation of
// f^2 sqrt(2 / 200), so the factor's is f sqrt(2 / 200) / 2 = 0.15 f; each must lie within 4 of
// them. Quantities at fewer than 3 points share one pooled factor; a measure with nothing
// random in it (the same value and error in both) carries no degree of freedom.
TEST(RealisationScale, RecoversEachQuantitysScatterBeyondItsErrors) {
  std::mt19937_64 rng(7);
  const RealisationScales s =
      realisation_scales(realisation(rng, {0.3, 0.1}, 200, 0.1), realisation(rng, {0.3, 0.1}, 200, 0.1));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.at("q0/late").dof, 200);
  EXPECT_NEAR(s.at("q0/late").factor, 3.0, 4 * 0.15 * 3);
  EXPECT_GE(s.at("q1/late").factor, 1.0);
  EXPECT_LT(s.at("q1/late").factor, 1.0 + 4 * 0.05);
  std::vector<Measure> a = realisation(rng, {0.1, 0.1, 0.1, 0.1}, 2, 0.1),
                       b = realisation(rng, {0.1, 0.1, 0.1, 0.1}, 2, 0.1);
  b[0] = a[0];
  const RealisationScales pooled = realisation_scales(a, b);
  ASSERT_EQ(pooled.size(), 1u);
  EXPECT_EQ(pooled.at(kPooledGroup).dof, 7);
  EXPECT_EQ(scale_of(pooled, "q3/x=1/late").dof, 7);
  EXPECT_EQ(scale_of({}, "q3/x=1/late").dof, 0);  // no scale: the errors as they are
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
    false_drifts += compare_measures(now, {r, {}}, 0.01).drift() ? 1 : 0;
  }
  EXPECT_LE(static_cast<double>(false_drifts) / nights, 0.01 + 3 * 0.0016) << false_drifts << " of " << nights;
  EXPECT_GT(false_drifts, 0);  // the check is not simply blind
}

// Single-run errors that leave out the realisations' scatter, by a different amount in each
// quantity (1, 3 and 15 times the errors, as the domain measures of Fig. 2 at its three
// compacities): with the errors as they are, nearly every undrifted night drifts (the negative
// control), and so does one in several with one factor for the whole figure; with each
// quantity's factor, estimated from two other realisations and judged by Student's t, the
// false-drift fraction on 4000 nights stays within 1 % plus three binomial standard errors
// (0.0016). Three points give each factor 3 degrees of freedom, so the threshold is Student's
// t_3 at 1 % over 9 comparisons, 12.5 scaled errors, and a factor estimated low can hide a
// drift: every value of the first two quantities moved by 25 combined standard deviations
// (of the realisations' true scatter) is caught on 95 % of nights or more.
TEST(Drift, ScaledByEachQuantitysScatterUndriftedNightsPassAndDriftIsCaught) {
  std::mt19937_64 rng(2024);
  const std::vector<double> scatter = {0.1, 0.3, 1.5};
  const int nights = 4000, points = 3;
  int unscaled = 0, one_factor = 0, scaled = 0, caught = 0;
  for (int night = 0; night < nights; ++night) {
    const auto a = realisation(rng, scatter, points, 0.1), b = realisation(rng, scatter, points, 0.1);
    auto now = realisation(rng, scatter, points, 0.1);
    const Reference ref{a, realisation_scales(a, b)};
    unscaled += compare_measures(now, {a, {}}, 0.01).drift() ? 1 : 0;
    RealisationScales one = {{kPooledGroup, {0, 0}}};  // every measure in the pooled group
    for (const auto& [g, s] : ref.scales) {
      one[kPooledGroup].dof += s.dof;
      one[kPooledGroup].factor += s.factor * s.factor * s.dof;  // the pooled sum of squares, made a factor below
    }
    one[kPooledGroup].factor = std::sqrt(one[kPooledGroup].factor / one[kPooledGroup].dof);
    one_factor += compare_measures(now, {a, one}, 0.01).drift() ? 1 : 0;
    scaled += compare_measures(now, ref, 0.01).drift() ? 1 : 0;
    for (int i = 0; i < 2 * points; ++i) now[i].value += 25 * scatter[i / points] * std::sqrt(2.0);
    caught += compare_measures(now, ref, 0.01).drift() ? 1 : 0;
  }
  EXPECT_GT(unscaled, nights * 9 / 10) << unscaled;
  EXPECT_GT(one_factor, nights / 20) << one_factor;
  EXPECT_LE(static_cast<double>(scaled) / nights, 0.01 + 3 * 0.0016) << scaled << " of " << nights;
  EXPECT_GE(caught, nights * 95 / 100) << caught;
  std::printf("false drifts in %d nights: %d unscaled, %d with one factor, %d with each quantity's; %d drifts caught\n",
              nights, unscaled, one_factor, scaled, caught);
}

}  // namespace
