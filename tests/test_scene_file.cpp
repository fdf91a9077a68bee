// The scene file: Table I loads as printed in the paper, bad input is refused with the file,
// the key and the allowed range.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim/scene.hpp"
#include "sim/toml_read.hpp"

using namespace granseg;

namespace {
std::string source_dir() { return GRANSEG_SOURCE_DIR; }

std::string table1_with(const std::string& from, const std::string& to) {
  std::ifstream in(source_dir() + "/paper_params/table1.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "bad.toml");
  } catch (const SceneError& e) { return e.what(); }
  return "";
}
}  // namespace

TEST(SceneFile, Table1HoldsThePapersParameters) {
  const Scene s = load_scene(source_dir() + "/paper_params/table1.toml");
  EXPECT_EQ(s.species[kC].mass, 1.68e-5);
  EXPECT_EQ(s.species[kP].radius, 5.4e-4);
  EXPECT_EQ(s.species[kC].damping, 4.4e-6);
  EXPECT_EQ(s.species[kP].noise_x, 1.0e-7);
  EXPECT_EQ(s.restitution.cp, 0.2);
  EXPECT_EQ(s.restitution.pp, 0.1);
  EXPECT_EQ(s.species[kC].count, 1600);
  EXPECT_EQ(s.species[kP].count, 7600);  // C = 0.604 on the full tray (docs/paper.md)
  EXPECT_NEAR(s.timing.t_minupdate, 5.2e-4, 1e-10);
  EXPECT_NEAR(s.tray.end_wall_amplitude, 1.74e-4, 1e-12);
}

TEST(SceneFile, ExtendsOverridesOnlyWhatItStates) {
  const Scene s = load_scene(source_dir() + "/paper_params/quarter_c060.toml");
  EXPECT_EQ(s.box.length_x, 0.09);
  EXPECT_EQ(s.species[kC].count, 400);
  EXPECT_EQ(s.species[kP].count, 1900);
  EXPECT_EQ(s.species[kC].mass, 1.68e-5);
}

TEST(SceneFile, RefusesBadInputNamingFileKeyAndRange) {
  struct Case {
    std::string from, to, must_contain;
  };
  const std::vector<Case> cases = {
      {"mass = 1.68e-5", "mass = -1.68e-5", "'species.c.mass' = -1.68e-05 is out of range: allowed (0, inf) kg"},
      {"radius = 5.4e-4", "radius = 0", "'species.p.radius' = 0 is out of range"},
      {"cp = 0.2", "cp = 1.5", "'restitution.cp' = 1.5 is out of range: allowed [0, 1"},
      {"pp = 0.1", "pp = 0.1\nqq = 3", "unknown key 'restitution.qq'"},
      {"t_minupdate_tau_fraction = 0.01", "t_minupdate = 0.06", "'timing.t_minupdate' = 0.06 is out of range"},
      {"compacity = 0.6043", "compacity = 0.95", "'composition.compacity' = 0.95 is out of range"},
      {"duration = 200.0", "", "missing key 'timing.duration'"},
      {"velocity_update = \"exact\"", "velocity_update = \"rk4\"", "must be one of \"exact\", \"first_order\""},
      {"count = 1600", "count = 1600.5", "'species.c.count' must be an integer"},
      {"seed = 1", "seed = 1\nrandom_stream = \"mt19937\"",
       "'random_stream' must be one of \"boost_mt19937_64\", \"gsl_mt19937\""},
      // Bounds print as numbers: tau_p = 0.052 s bounds t_minupdate, not "0.052000".
      {"t_minupdate_tau_fraction = 0.01", "t_minupdate = 0.06", "allowed (0, 0.052] s"},
      // A compacity that needs more p's than a count may hold is refused, not wrapped into an int.
      {"length_x = 0.18 ", "length_x = 800.0 ", "needs N_p = "},
      {"length_x = 0.18 ", "length_x = 800.0 ", "(allowed integers 0 ... 10000000)"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(table1_with(c.from, c.to));
    EXPECT_NE(msg.find("bad.toml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.must_contain), std::string::npos) << "got: " << msg;
  }
}

TEST(SceneFile, ExtendsRefusesADirectoryOrAMissingFile) {
  // A directory parses as an empty table: it must be refused, naming it, as a missing file is.
  const std::string dir = ::testing::TempDir() + "/granseg_extends_dir";
  std::filesystem::create_directories(dir);
  const std::string scene = ::testing::TempDir() + "/granseg_extends.toml";
  for (const std::string& target : {dir, dir + "/absent.toml"}) {
    {
      std::ofstream f(scene);
      f << "extends = \"" << target << "\"\n";
    }
    try {
      load_scene(scene);
      ADD_FAILURE() << "extends = " << target << " was accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("must be a TOML file"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
  std::filesystem::remove(scene);
}

TEST(SceneFile, ErrorsThroughExtendsNameTheFileAndLineThatSetTheKey) {
  // top.toml extends middle.toml, which extends Table I: a bad value and an unknown key set in
  // the middle file are blamed on it, at their lines, not on the top file.
  const std::string dir = ::testing::TempDir();
  const std::string middle = dir + "/granseg_middle.toml", top = dir + "/granseg_top.toml";
  auto error_with = [&](const std::string& middle_text) {
    {
      std::ofstream f(middle);
      f << "extends = \"" << source_dir() << "/paper_params/table1.toml\"\n" << middle_text;
    }
    {
      std::ofstream f(top);
      f << "extends = \"" << middle << "\"\n[box]\nlength_x = 0.2\n";
    }
    try {
      load_scene(top);
    } catch (const SceneError& e) { return std::string(e.what()); }
    return std::string();
  };
  const std::string bad = error_with("[species.c]\nmass = -1.0\n");
  EXPECT_EQ(bad.rfind(middle + ":3: key 'species.c.mass' = -1 is out of range", 0), 0u) << bad;
  const std::string unknown = error_with("\n[species.c]\nmasss = 1.0\n");
  EXPECT_EQ(unknown.rfind(middle + ":4: unknown key 'species.c.masss'", 0), 0u) << unknown;
  // A key the top file sets is still placed there.
  {
    std::ofstream f(middle);
    f << "extends = \"" << source_dir() << "/paper_params/table1.toml\"\n";
  }
  {
    std::ofstream f(top);
    f << "extends = \"" << middle << "\"\n[box]\nlength_x = -0.2\n";
  }
  try {
    load_scene(top);
    ADD_FAILURE() << "a negative length was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(top + ":3: key 'box.length_x'", 0), 0u) << e.what();
  }
  std::filesystem::remove(middle);
  std::filesystem::remove(top);
}

TEST(SceneFile, ResolvedSceneRoundTrips) {
  const Scene s = load_scene(source_dir() + "/paper_params/table1.toml");
  const Scene t = parse_scene(scene_to_toml(s), "resolved.toml");
  EXPECT_EQ(scene_to_toml(t).substr(scene_to_toml(t).find('\n')), scene_to_toml(s).substr(scene_to_toml(s).find('\n')));
}

// The nesting guard before the TOML parser: what counts is open arrays and inline tables and the
// parts of the key being read; strings, comments and the dots of numbers do not.
TEST(TomlNesting, CountsTablesArraysAndDottedKeysNotStringsOrNumbers) {
  auto dotted = [](int parts) {
    std::string key = "a";
    for (int i = 1; i < parts; ++i) key += ".a";
    return key;
  };
  EXPECT_EQ(line_nested_beyond("x = 1\n[" + dotted(64) + "]\n", 64), 0u);
  EXPECT_EQ(line_nested_beyond("x = 1\n[" + dotted(66) + "]\n", 64), 2u);
  EXPECT_EQ(line_nested_beyond(dotted(70) + " = 1\n", 64), 1u);
  EXPECT_EQ(line_nested_beyond("x = " + std::string(65, '[') + std::string(65, ']') + "\n", 64), 1u);
  EXPECT_EQ(line_nested_beyond("x = " + std::string(64, '[') + std::string(64, ']') + "\n", 64), 0u);
  // Inline tables: their keys' parts count with the braces around them.
  EXPECT_EQ(line_nested_beyond("x = { " + dotted(70) + " = 1 }\n", 64), 1u);
  // Not nesting: dots and brackets in strings and comments, the dots of numbers, many values.
  EXPECT_EQ(line_nested_beyond("x = \"" + std::string(500, '[') + dotted(500) + "\"\n", 64), 0u);
  EXPECT_EQ(line_nested_beyond("x = '''\n" + dotted(500) + "\n'''\n# " + dotted(500) + "\n", 64), 0u);
  std::string numbers = "x = [";
  for (int i = 0; i < 500; ++i) numbers += "1.5, ";
  EXPECT_EQ(line_nested_beyond(numbers + "2.5]\n", 64), 0u);
  // The line is the one where the limit is passed, after multi-line strings.
  EXPECT_EQ(line_nested_beyond("a = \"\"\"\n\n\"\"\"\nb = " + std::string(70, '[') + "\n", 64), 4u);
}

TEST(TomlNesting, ASceneNestedBeyondTheLimitIsASyntaxErrorWithItsLine) {
  std::string header = "[a";
  for (int i = 0; i < 50000; ++i) header += ".a";
  const std::string e = error_of("seed = 1\n" + header + "]\n");
  EXPECT_NE(e.find("bad.toml:2: TOML syntax error: tables, arrays or dotted keys nested deeper than 64"),
            std::string::npos)
      << e;
}
