// The analysis through files: in-situ measures during a run equal the offline `analyze` of
// the stored frames; tables round-trip; the command refuses bad input cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "analysis/insitu.hpp"
#include "analysis/measures.hpp"
#include "analysis/offline.hpp"
#include "analysis/run_file.hpp"
#include "analysis/tables.hpp"
#include "sim/engine.hpp"
#include "sim/h5md_writer.hpp"
#include "tests/test_scenes.hpp"

using namespace granseg;
using namespace granseg::analysis;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("granseg_analysis_" + std::to_string(::getpid()) + "_" + std::to_string(std::rand()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// A small driven tray: c's and p's on a grid (no overlaps), at rest; the noise and the tray
// set them moving. Positions stored every second frame.
Scene tiny_scene() {
  Scene s = granseg::testing::standard_scene(0.04, 0.02, 40, 120, 0.25);
  s.timing.position_every = 2;
  return s;
}

ParticleState grid_state(const Scene& s) {
  ParticleState st;
  const int n = s.particle_count();
  st.resize(static_cast<std::size_t>(n));
  const int nx = 21;
  const double dx = s.box.length_x / nx, dy = s.box.length_y / 10;
  for (int k = 0; k < n; ++k) {
    st.x[k] = (k % nx + 0.5) * dx;
    st.y[k] = (k / nx + 0.5) * dy;
    st.species[k] = k % 4 == 0 ? kC : kP;  // 40 c's among 160
  }
  return st;
}

void write_run(const std::string& path, const Scene& s, const std::string& measures) {
  const ParticleState initial = grid_state(s);
  H5mdWriter writer(path, s, initial);
  Engine engine(s, initial);
  RunObserver observer(s, measures, writer);
  engine.run_until(s.timing.duration, observer);
  writer.finish(0.0);
}

int shell(const std::string& command, std::string* output) {
  const std::string full = command + " > granseg_test_out.txt 2>&1";
  const int rc = std::system(full.c_str());
  std::ifstream f("granseg_test_out.txt");
  std::stringstream ss;
  ss << f.rdbuf();
  *output = ss.str();
  fs::remove("granseg_test_out.txt");
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(AnalysisIo, InSituAndOfflineGiveTheSameNumbersOnTheSameFrames) {
  TempDir dir;
  const std::string run = dir / "tiny.h5";
  const Scene s = tiny_scene();
  ASSERT_EQ(s.species[kC].count, 40);
  write_run(run, s, "W,area,temperature");

  AnalyzeOptions o;
  o.run_file = run;
  o.measures = "W,area,temperature";
  o.prefix = dir / "tiny";
  o.stripe = StripeWidthParams{};  // the in-situ defaults
  const AnalysisOutput out = analyze(o);
  EXPECT_EQ(out.prefix, o.prefix);
  write_analysis(run, out.groups);  // as granseg analyze does
  for (const auto& [name, table] : out.tables) write_table(out.prefix + "." + name + ".dat", table);

  const RunFile file(run);
  // In-situ runs on every frame, offline on the stored ones (every second frame).
  const auto insitu_w = file.read_series("/observables/W");
  EXPECT_EQ(insitu_w.step.size(), 12u);  // t = 0, 0.0209, ..., 0.2299 s
  EXPECT_EQ(file.steps().size(), 6u);
  for (const char* name : {"W", "available_area", "temperature_c_x", "temperature_p_y", "temperature_c"}) {
    const auto insitu = file.read_series(std::string("/observables/") + name);
    const auto offline = file.read_series(std::string("/analysis/") + name);
    ASSERT_EQ(offline.step.size(), file.steps().size()) << name;
    for (std::size_t k = 0; k < offline.step.size(); ++k) {
      const auto it = std::find(insitu.step.begin(), insitu.step.end(), offline.step[k]);
      ASSERT_NE(it, insitu.step.end()) << name << " frame " << offline.step[k];
      const double a = insitu.value[static_cast<std::size_t>(it - insitu.step.begin())];
      EXPECT_NEAR(offline.value[k], a, 1e-12 * std::abs(a)) << name << " frame " << offline.step[k];
      EXPECT_DOUBLE_EQ(offline.time[k], insitu.time[static_cast<std::size_t>(it - insitu.step.begin())]);
    }
  }
  // The available area moves as the c's move, so the comparison is not of constants.
  const auto area = file.read_series("/analysis/available_area");
  EXPECT_NE(area.value.front(), area.value.back());
  // The table holds the same numbers as the HDF5 group.
  const Table t = read_table(dir / "tiny.W.dat");
  EXPECT_EQ(t.columns, (std::vector<std::string>{"time_s", "W_m"}));
  const auto w = t.column("W_m", "tiny.W.dat");
  const auto h5 = file.read_series("/analysis/W");
  ASSERT_EQ(w.size(), h5.value.size());
  for (std::size_t k = 0; k < w.size(); ++k) EXPECT_DOUBLE_EQ(w[k], h5.value[k]);
}

TEST(AnalysisIo, TablesRoundTrip) {
  TempDir dir;
  Table t;
  t.comments = {"a test table"};
  t.keys = {{"compacity", "0.717"}};
  t.columns = {"time_s", "W_m"};
  t.rows = {{0.0, 1e-3}, {0.0209, 1.0000000000000002e-3}};
  write_table(dir / "t.dat", t);
  EXPECT_FALSE(fs::exists(dir / "t.dat.tmp"));
  const Table r = read_table(dir / "t.dat");
  EXPECT_EQ(r.columns, t.columns);
  EXPECT_EQ(r.rows, t.rows);
  ASSERT_NE(r.key("compacity"), nullptr);
  EXPECT_EQ(*r.key("compacity"), "0.717");
  EXPECT_THROW(r.column("nope", "t.dat"), std::invalid_argument);
}

TEST(AnalysisIo, SeveralTablesInOneFileRoundTripAsGnuplotBlocks) {
  // Two blocks, the second keys-only, with NaN and infinity (a missing width, a domain spanning
  // the box): each comes back with its own comments, keys, columns and rows, and the file has the
  // two blank lines between blocks that gnuplot's `index` counts.
  TempDir dir;
  Table a, b;
  a.comments = {"block 0: C = 0.401"};
  a.keys = {{"holds", "curve"}, {"C", "0.401"}};
  a.columns = {"time_s", "available_area", "width"};
  a.rows = {{0.0, 0.55, NAN}, {0.838, 0.551, std::numeric_limits<double>::infinity()}};
  b.comments = {"block 1: fits"};
  b.keys = {{"sqrt_C_t", "0.58"}, {"sigmoid_failure", "no convergence"}};
  write_tables(dir / "f.dat", {a, b});
  const std::vector<Table> r = read_tables(dir / "f.dat");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].columns, a.columns);
  ASSERT_EQ(r[0].rows.size(), 2u);
  EXPECT_TRUE(std::isnan(r[0].rows[0][2]));
  EXPECT_TRUE(std::isinf(r[0].rows[1][2]));
  EXPECT_EQ(r[0].rows[1][1], 0.551);
  EXPECT_EQ(r[0].comments, a.comments);
  EXPECT_DOUBLE_EQ(r[1].number("sqrt_C_t", "f.dat"), 0.58);
  EXPECT_THROW(r[1].number("sigmoid_failure", "f.dat"), std::invalid_argument);
  EXPECT_THROW(r[1].number("absent", "f.dat"), std::invalid_argument);
  EXPECT_TRUE(r[1].rows.empty());
  std::ifstream in(dir / "f.dat");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\n\n\n# block 1"), std::string::npos);
}

TEST(AnalysisIo, CommandWritesTablesAndRefusesBadInput) {
  TempDir dir;
  const std::string exe = GRANSEG_EXE;
  const std::string run = dir / "tiny.h5";
  write_run(run, tiny_scene(), "");
  std::string out;

  // Missing file: names it, non-zero, nothing written.
  EXPECT_NE(shell(exe + " analyze " + dir / "missing.h5" + " -o " + dir / "m", &out), 0);
  EXPECT_NE(out.find("missing.h5"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "m.W.dat"));
  // Unknown measure: names it and the allowed values.
  EXPECT_NE(shell(exe + " analyze " + run + " --measure W,bogus -o " + dir / "b", &out), 0);
  EXPECT_NE(out.find("'bogus'"), std::string::npos) << out;
  EXPECT_NE(out.find("W, area, voronoi, temperature"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "b.W.dat"));
  // Bad option value.
  EXPECT_NE(shell(exe + " analyze " + run + " --threshold 2 -o " + dir / "b", &out), 0);
  EXPECT_NE(out.find("--threshold"), std::string::npos) << out;
  // --from beyond the run: no frame.
  EXPECT_NE(shell(exe + " analyze " + run + " --from 5 -o " + dir / "b", &out), 0);
  EXPECT_NE(out.find("no stored frame"), std::string::npos) << out;
  // run --measure with a measure that is not in-situ.
  EXPECT_NE(shell(exe + " run " + run + " --measure voronoi", &out), 0);
  EXPECT_NE(out.find("voronoi"), std::string::npos) << out;

  // All measures: the tables exist with their headers, the histogram has unit area.
  ASSERT_EQ(shell(exe + " analyze " + run + " -o " + dir / "all", &out), 0) << out;
  for (const char* m : {"W", "area", "temperature", "voronoi", "voronoi_frames"})
    EXPECT_TRUE(fs::exists(dir / ("all." + std::string(m) + ".dat"))) << m;
  const Table h = read_table(dir / "all.voronoi.dat");
  EXPECT_EQ(h.columns, (std::vector<std::string>{"rho", "density"}));
  double area = 0;
  for (const auto& r : h.rows) area += r[1] * 0.02;  // 50 bins over [0, 1]
  EXPECT_NEAR(area, 1.0, 1e-12);
  ASSERT_NE(h.key("peaks"), nullptr);

  // fit saturation on a table with a known exponential; fit failure says so (exit 4).
  Table t;
  t.keys = {{"compacity", "0.6"}};
  t.columns = {"time_s", "W_m"};
  for (int k = 0; k < 100; ++k) t.rows.push_back({0.1 * k, 3e-3 - 2e-3 * std::exp(-0.1 * k / 2.0)});
  write_table(dir / "a.W.dat", t);
  for (auto& r : t.rows) r[1] += 2e-4;
  write_table(dir / "b.W.dat", t);
  ASSERT_EQ(
      shell(exe + " fit saturation " + dir / "a.W.dat" + " " + dir / "b.W.dat" + " --column W_m -o " + dir / "sat.dat",
            &out),
      0)
      << out;
  const Table sat = read_table(dir / "sat.dat");
  ASSERT_EQ(sat.rows.size(), 1u);
  EXPECT_NEAR(sat.rows[0][0], 0.6, 1e-12);
  EXPECT_NEAR(sat.rows[0][1], 3.1e-3, 1e-9);  // mean of 3.0e-3 and 3.2e-3
  EXPECT_NEAR(sat.rows[0][2], 1e-4, 1e-9);    // half their difference
  for (auto& r : t.rows) r[1] = 1e-3;
  write_table(dir / "flat.W.dat", t);
  EXPECT_EQ(shell(exe + " fit saturation " + dir / "flat.W.dat" + " --column W_m", &out), 4);
  EXPECT_NE(out.find("failed: "), std::string::npos) << out;
  EXPECT_NE(shell(exe + " fit saturation " + dir / "a.W.dat" + " --column Q", &out), 0);
  EXPECT_NE(out.find("no column 'Q'"), std::string::npos) << out;
}
