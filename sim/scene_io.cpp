// TOML <-> Scene. The only code that knows the scene file format (see docs/scenes.md).
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sim/scene.hpp"
#include "sim/toml_merge.hpp"
#include "sim/toml_read.hpp"

namespace granseg {
namespace {

namespace fs = std::filesystem;

// Echoed input is cut to a readable length: a key of 200 000 characters is named by its start.
std::string shown(const std::string& text, std::size_t length = 60) {
  if (text.size() <= length + 20) return text;
  return text.substr(0, length) + "... (" + std::to_string(text.size()) + " characters)";
}

std::string where(const toml::node& node, const std::string& fallback) {
  const auto& src = node.source();
  std::ostringstream s;
  s << (src.path ? *src.path : fallback);
  if (src.begin.line) s << ":" << src.begin.line;
  return s.str();
}

// Where each key of a merged scene was set ("file:line"): the nodes copied by the merge lose
// their source, so each file's own keys are recorded before it is merged over its base.
using Origins = std::map<std::string, std::string>;

void record_origins(const toml::table& t, const std::string& prefix, const std::string& file, Origins* out) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    // A table's own place too: a file that replaces its base's number by a table is named for it.
    (*out)[key] = where(node, file);
    if (const auto* sub = node.as_table()) record_origins(*sub, key, file, out);
  }
}

// `extended_at`: the file and line of the 'extends' that names `path` (empty for the scene itself).
toml::table load_with_extends(const fs::path& path, int depth, const std::string& extended_at, Origins* origins,
                              std::vector<std::string>* files) {
  const std::string named_by = extended_at.empty() ? "" : extended_at + ": key 'extends' names ";
  if (depth > 8) throw SceneError(named_by + path.string() + ": 'extends' chain deeper than 8 files");
  // A directory or a device would parse as an empty table and hide the mistake.
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw SceneError(named_by + path.string() + ": " + (fs::exists(path, ec) ? "not a regular file" : "no such file") +
                     " (a scene, or the target of 'extends', must be a TOML file)");
  files->push_back(path.string());
  toml::table own;
  try {
    own = read_toml_file(path.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << path.string() << ":" << e.source().begin.line
      << ": TOML syntax error: " << shown(std::string(e.description()), 240);
    throw SceneError(s.str());
  }
  const auto* ext = own.get("extends");
  if (!ext) {
    record_origins(own, "", path.string(), origins);
    return own;
  }
  const std::string ext_at = where(*ext, path.string());
  if (!ext->is_string()) throw SceneError(ext_at + ": key 'extends' must be a file name (string)");
  const std::string target = ext->value<std::string>().value();
  if (target.find('\0') != std::string::npos)
    throw SceneError(ext_at + ": key 'extends' holds a NUL character (allowed: a file name)");
  toml::table base = load_with_extends(path.parent_path() / target, depth + 1, ext_at, origins, files);
  own.erase("extends");
  record_origins(own, "", path.string(), origins);
  merge_into(base, own);
  return base;
}

// Reads keys out of the merged table, remembering which ones it used so that anything left
// over can be reported as unknown.
class Reader {
 public:
  Reader(const toml::table& root, std::string source, Origins origins)
      : root_(root), source_(std::move(source)), origins_(std::move(origins)) {}

  const toml::node* find(const std::string& key) {
    used_.insert(key);
    return root_.at_path(key).node();
  }
  std::string place(const std::string& key) const {
    const toml::node* n = root_.at_path(key).node();
    return n ? at(key, *n) : source_;
  }
  // The file and line that set the key (through 'extends', the file that set it, not the top one).
  std::string at(const std::string& key, const toml::node& n) const {
    const auto it = origins_.find(key);
    return it != origins_.end() ? it->second : where(n, source_);
  }

  // A number in [lo, hi], or with lo_open / hi_open in (lo, ...] / [..., hi).
  double number(const std::string& key, double fallback, double lo, double hi, bool lo_open, const char* unit,
                bool required = false, bool hi_open = false) {
    const toml::node* n = find(key);
    if (!n) {
      if (required)
        throw SceneError(source_ + ": missing key '" + key + "' (" + range(lo, hi, lo_open, unit, hi_open) + ")");
      return fallback;
    }
    if (!n->is_number())
      throw SceneError(at(key, *n) + ": key '" + key + "' must be a number (" + range(lo, hi, lo_open, unit, hi_open) +
                       ")");
    // An integer literal beyond 2^53 has no exact double: it is rounded, then judged by the range.
    const double v =
        n->is_integer() ? static_cast<double>(n->value<std::int64_t>().value()) : n->value<double>().value();
    if (!(lo_open ? v > lo : v >= lo) || !(hi_open ? v < hi : v <= hi) || !std::isfinite(v)) {
      std::ostringstream s;
      s.precision(10);
      s << at(key, *n) << ": key '" << key << "' = " << v << " is out of range: allowed "
        << range(lo, hi, lo_open, unit, hi_open);
      throw SceneError(s.str());
    }
    return v;
  }
  bool boolean(const std::string& key, bool fallback) {
    const toml::node* n = find(key);
    if (!n) return fallback;
    if (!n->is_boolean()) throw SceneError(at(key, *n) + ": key '" + key + "' must be true or false");
    return n->value<bool>().value();
  }
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi, bool required) {
    const toml::node* n = find(key);
    const std::string allowed = "allowed integers " + std::to_string(lo) + " ... " + std::to_string(hi);
    if (!n) {
      if (required) throw SceneError(source_ + ": missing key '" + key + "' (" + allowed + ")");
      return fallback;
    }
    if (!n->is_integer()) throw SceneError(at(key, *n) + ": key '" + key + "' must be an integer (" + allowed + ")");
    const std::int64_t v = n->value<std::int64_t>().value();
    if (v < lo || v > hi)
      throw SceneError(at(key, *n) + ": key '" + key + "' = " + std::to_string(v) + " is out of range: " + allowed);
    return v;
  }
  std::string choice(const std::string& key, const std::string& fallback, const std::set<std::string>& allowed) {
    const toml::node* n = find(key);
    if (!n) return fallback;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
    if (!n->is_string() || !allowed.count(n->value<std::string>().value()))
      throw SceneError(at(key, *n) + ": key '" + key + "' must be one of " + list);
    return n->value<std::string>().value();
  }
  void reject_unknown() const { walk(root_, ""); }

 private:
  static std::string range(double lo, double hi, bool lo_open, const char* unit, bool hi_open = false) {
    std::ostringstream s;
    // Numbers as numbers (1e-06, not 0.000001), to enough digits to tell a bound from a value.
    s.precision(6);
    s << (lo_open ? "(" : "[") << lo << ", ";
    if (std::isinf(hi))
      s << "inf)";
    else
      s << hi << (hi_open ? ")" : "]");
    if (unit && *unit) s << " " << unit;
    return s.str();
  }
  void walk(const toml::table& t, const std::string& prefix) const {
    for (const auto& [k, node] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const auto* sub = node.as_table(); sub && !used_.count(key)) {
        walk(*sub, key);
        continue;
      }
      if (!used_.count(key))
        throw SceneError(at(key, node) + ": unknown key '" + shown(key) + "' (see docs/scenes.md for the keys)");
    }
  }
  const toml::table& root_;
  std::string source_;
  Origins origins_;
  std::set<std::string> used_;
};

Scene scene_from_table(const toml::table& root, const std::string& source, Origins origins = {}) {
  Reader r(root, source, std::move(origins));
  Scene s;
  s.source = source;
  constexpr double inf = INFINITY;
  s.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, (std::int64_t(1) << 62), false));
  s.random_stream = r.choice("random_stream", "boost_mt19937_64", {"boost_mt19937_64", "gsl_mt19937"}) == "gsl_mt19937"
                        ? RandomStreamKind::kGslMt19937
                        : RandomStreamKind::kBoostMt19937_64;
  s.box.length_x = r.number("box.length_x", 0, 0, inf, true, "m", true);
  s.box.length_y = r.number("box.length_y", 0, 0, inf, true, "m", true);
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    const std::string p = std::string("species.") + species_name(sp) + ".";
    SpeciesParams& q = s.species[sp];
    q.mass = r.number(p + "mass", 0, 0, inf, true, "kg", true);
    q.radius = r.number(p + "radius", 0, 0, inf, true, "m", true);
    q.damping = r.number(p + "damping", 0, 0, inf, false, "kg/s", true);
    q.noise_x = r.number(p + "noise_x", 0, 0, inf, false, "N s^(1/2)", true);
    q.noise_y = r.number(p + "noise_y", 0, 0, inf, false, "N s^(1/2)", true);
    q.feels_tray = r.boolean(p + "feels_tray", true);
    q.count = static_cast<int>(r.integer(p + "count", -1, 0, 10'000'000, false));
  }
  const toml::node* c_node = r.find("composition.compacity");
  if (s.species[kC].count < 0)
    throw SceneError(source + ": missing key 'species.c.count' (allowed integers 0 ... 10000000)");
  if (c_node) {
    const double c = r.number("composition.compacity", 0, 0, M_PI / (2 * std::sqrt(3.0)), true, "");
    if (s.species[kP].count >= 0)
      throw SceneError(r.place("composition.compacity") +
                       ": give either 'composition.compacity' or 'species.p.count', not both");
    const double np = s.p_count_for_compacity(c);
    if (np < -0.5) {
      const double area_c = s.species[kC].count * M_PI * s.species[kC].radius * s.species[kC].radius;
      std::ostringstream m;
      m << r.place("composition.compacity") << ": key 'composition.compacity' = " << c
        << " is out of range: the c's alone already cover C = " << area_c / s.box.area();
      throw SceneError(m.str());
    }
    // A derived count obeys the same limit as a given one (and must not wrap when cast to int).
    if (!(np <= 10'000'000.5)) {
      std::ostringstream m;
      m << r.place("composition.compacity") << ": key 'composition.compacity' = " << c << " needs N_p = " << np
        << " p's in this box, beyond the limit of species.p.count (allowed integers 0 ... 10000000)";
      throw SceneError(m.str());
    }
    s.species[kP].count = static_cast<int>(std::lround(std::max(0.0, np)));
  } else if (s.species[kP].count < 0) {
    throw SceneError(source + ": missing key 'species.p.count' or 'composition.compacity'");
  }

  Restitution& e = s.restitution;
  e.cc = r.number("restitution.cc", 0, 0, 1, false, "", true);
  e.cp = r.number("restitution.cp", 0, 0, 1, false, "", true);
  e.pp = r.number("restitution.pp", 0, 0, 1, false, "", true);
  e.cw = r.number("restitution.cw", 0, 0, 1, false, "", true);
  e.pw = r.number("restitution.pw", 0, 0, 1, false, "", true);

  Tray& tr = s.tray;
  tr.driving = r.boolean("tray.driving", true);
  tr.frequency = r.number("tray.frequency", 12.0, 0, inf, false, "Hz");
  tr.amplitude = r.number("tray.amplitude", 1.74e-3, 0, inf, false, "m");
  tr.end_walls_move = r.boolean("tray.end_walls_move", true);
  tr.end_wall_amplitude = r.number("tray.end_wall_amplitude", tr.amplitude / 10, 0, inf, false, "m");

  Timing& tm = s.timing;
  tm.duration = r.number("timing.duration", 0, 0, inf, true, "s", true);
  tm.t_takedata = r.number("timing.t_takedata", 0, 0, inf, true, "s", true);
  tm.position_every = static_cast<int>(r.integer("timing.position_every", 1, 1, 1000000, false));
  tm.t_icolmin = r.number("timing.t_icolmin", 5e-5, 0, inf, false, "s");
  tm.tc_model = r.boolean("timing.tc_model", true);
  tm.velocity_update = r.choice("timing.velocity_update", "exact", {"exact", "first_order"}) == "exact"
                           ? VelocityUpdate::kExact
                           : VelocityUpdate::kFirstOrder;
  tm.per_species_interval = r.boolean("timing.per_species_interval", false);
  tm.max_events_per_particle_per_window = r.number("timing.max_events_per_particle_per_window", 200, 0, inf, true, "");
  double tau_min = inf;
  for (const auto& q : s.species)
    if (q.count > 0) tau_min = std::min(tau_min, q.relaxation_time());
  // The update rules assume t_minupdate < tau (the first-order decay 1 - dt/tau stays positive
  // over a whole interval): the fraction's range is open at 1.
  const double fraction =
      r.number("timing.t_minupdate_tau_fraction", 0.01, 0, 1, true, "(t_minupdate below min tau)", false, true);
  if (const toml::node* n = r.find("timing.t_minupdate")) {
    (void)n;
    tm.t_minupdate = r.number("timing.t_minupdate", 0, 0, std::isfinite(tau_min) ? tau_min : inf, true,
                              "s (below min tau = m/gamma)");
    if (tm.t_minupdate >= tau_min) {
      std::ostringstream m;
      m << r.place("timing.t_minupdate") << ": key 'timing.t_minupdate' = " << tm.t_minupdate
        << " is out of range: allowed (0, " << tau_min << ") s, below min tau = m/gamma";
      throw SceneError(m.str());
    }
  } else if (std::isfinite(tau_min)) {
    tm.t_minupdate = fraction * tau_min;
  } else {
    throw SceneError(source +
                     ": missing key 'timing.t_minupdate' (no species has damping, so it cannot be "
                     "derived from tau; allowed (0, inf) s)");
  }

  s.initial.generator =
      r.choice("initial.generator", "paper_replicas", {"paper_replicas", "random_relaxed"}) == "paper_replicas"
          ? InitialGenerator::kPaperReplicas
          : InitialGenerator::kRandomRelaxed;
  s.initial.replicas_per_side = static_cast<int>(r.integer("initial.replicas_per_side", 5, 1, 20, false));
  s.initial.equilibration_time = r.number("initial.equilibration_time", 1.0, 0, inf, false, "s");
  s.initial.velocity_rms = r.number("initial.velocity_rms", 0, 0, inf, false, "m/s");

  r.reject_unknown();
  validate_scene(s, [&r](const std::string& key) { return r.place(key); });
  return s;
}

}  // namespace

double Scene::compacity() const {
  double covered = 0;
  for (const auto& q : species) covered += q.count * M_PI * q.radius * q.radius;
  return covered / box.area();
}

double Scene::p_count_for_compacity(double c) const {
  const double area_c = species[kC].count * M_PI * species[kC].radius * species[kC].radius;
  return (c * box.area() - area_c) / (M_PI * species[kP].radius * species[kP].radius);
}

void validate_scene(const Scene& s, const std::function<std::string(const std::string& key)>& place) {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw SceneError((place ? place(key) : s.source) + ": key '" + key + "' " + what);
  };
  if (s.particle_count() < 1)
    fail("species.c.count", "and 'species.p.count': the scene holds no particles (allowed >= 1 in total)");
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    const auto& q = s.species[sp];
    const std::string p = std::string("species.") + species_name(sp) + ".";
    if (!(q.mass > 0)) fail(p + "mass", "must be > 0 kg");
    if (!(q.radius > 0)) fail(p + "radius", "must be > 0 m");
    if (q.damping < 0) fail(p + "damping", "must be >= 0 kg/s");
    if (q.count > 0 && (2 * q.radius >= s.box.length_x || 2 * q.radius >= s.box.length_y))
      fail(p + "radius", "is too large for the box (allowed diameter < min(box.length_x, box.length_y))");
  }
  const double c = s.compacity();
  if (c >= M_PI / (2 * std::sqrt(3.0))) {
    std::ostringstream m;
    m << "gives compacity C = " << c
      << ": particles cannot fit (allowed C < pi/(2 sqrt 3) = 0.9069, hexagonal close packing)";
    fail("species.p.count", m.str());
  }
  for (double r : {s.restitution.cc, s.restitution.cp, s.restitution.pp, s.restitution.cw, s.restitution.pw})
    if (!(r >= 0 && r <= 1)) fail("restitution", "coefficients must lie in [0, 1]");
  if (!(s.timing.t_minupdate > 0)) fail("timing.t_minupdate", "must be > 0 s");
  for (const auto& q : s.species)
    if (q.count > 0 && s.timing.t_minupdate >= q.relaxation_time())
      fail("timing.t_minupdate", "must be below min tau = m/gamma of the species present");
  if (!(s.timing.t_takedata > 0)) fail("timing.t_takedata", "must be > 0 s");
  // What the model can represent: the Langevin drive follows the tray at each update, so an
  // interval may not exceed the tray's period, and the tray cannot move farther than its own
  // length (beyond, disks fly so far in a window that their positions lose all precision).
  const bool tray_moves = s.tray.driving || s.tray.end_walls_move;
  if (tray_moves && s.tray.frequency * s.timing.t_minupdate > kMaxTrayPeriodFraction) {
    std::ostringstream m;
    m << "= " << s.tray.frequency << " Hz is out of range: the update interval t_minupdate = " << s.timing.t_minupdate
      << " s may not exceed the tray's period (allowed frequency <= " << kMaxTrayPeriodFraction / s.timing.t_minupdate
      << " Hz)";
    fail("tray.frequency", m.str());
  }
  for (const auto& [key, amplitude] :
       {std::pair<const char*, double>{"tray.amplitude", s.tray.amplitude},
        std::pair<const char*, double>{"tray.end_wall_amplitude", s.tray.end_wall_amplitude}})
    if (tray_moves && amplitude > s.box.length_x) {
      std::ostringstream m;
      m << "= " << amplitude << " m is out of range: allowed [0, box.length_x = " << s.box.length_x
        << "] m (the tray cannot move farther than its own length)";
      fail(key, m.str());
    }
  if (s.initial.generator == InitialGenerator::kPaperReplicas) {
    const int n = s.initial.replicas_per_side;
    for (const auto& q : s.species)
      if (q.count > 0 && (2.2 * q.radius >= s.box.length_x / n || 2.2 * q.radius >= s.box.length_y / n))
        fail("initial.replicas_per_side", "= " + std::to_string(n) +
                                              " makes the reduced box (box / replicas_per_side) "
                                              "too small for a disk: allowed replicas_per_side < min(Lx, Ly) / (2.2 "
                                              "R_max), or generator 'random_relaxed'");
  }
  if (!(s.timing.duration > 0)) fail("timing.duration", "must be > 0 s");
}

Scene load_scene(const std::string& path) {
  if (!fs::exists(path)) throw SceneError(path + ": no such scene file");
  Origins origins;
  std::vector<std::string> files;
  toml::table merged = load_with_extends(fs::path(path), 0, "", &origins, &files);
  Scene s = scene_from_table(merged, path, std::move(origins));
  s.files = std::move(files);
  return s;
}

Scene parse_scene(const std::string& toml_text, const std::string& source_name) {
  toml::table t;
  try {
    t = read_toml_text(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw SceneError(source_name + ":" + std::to_string(e.source().begin.line) +
                     ": TOML syntax error: " + shown(std::string(e.description()), 240));
  }
  if (t.get("extends")) throw SceneError(source_name + ": 'extends' needs a scene file, not text");
  return scene_from_table(t, source_name);
}

std::string scene_settings(const std::string& toml_text) {
  std::string kept, line;
  for (std::size_t at = 0; at < toml_text.size();) {
    const std::size_t end = std::min(toml_text.find('\n', at), toml_text.size());
    line = toml_text.substr(at, end - at);
    if (line.empty() || line[0] != '#') kept += line + '\n';
    at = end + 1;
  }
  return kept;
}

std::string scene_to_toml(const Scene& s) {
  toml::table root;
  root.insert("seed", static_cast<std::int64_t>(s.seed));
  root.insert("random_stream", s.random_stream == RandomStreamKind::kGslMt19937 ? "gsl_mt19937" : "boost_mt19937_64");
  root.insert("box", toml::table{{"length_x", s.box.length_x}, {"length_y", s.box.length_y}});
  toml::table species;
  for (int sp = 0; sp < kSpeciesCount; ++sp) {
    const auto& q = s.species[sp];
    species.insert(species_name(sp), toml::table{{"mass", q.mass},
                                                 {"radius", q.radius},
                                                 {"damping", q.damping},
                                                 {"noise_x", q.noise_x},
                                                 {"noise_y", q.noise_y},
                                                 {"feels_tray", q.feels_tray},
                                                 {"count", q.count}});
  }
  root.insert("species", species);
  const auto& e = s.restitution;
  root.insert("restitution", toml::table{{"cc", e.cc}, {"cp", e.cp}, {"pp", e.pp}, {"cw", e.cw}, {"pw", e.pw}});
  const auto& tr = s.tray;
  root.insert("tray", toml::table{{"driving", tr.driving},
                                  {"frequency", tr.frequency},
                                  {"amplitude", tr.amplitude},
                                  {"end_walls_move", tr.end_walls_move},
                                  {"end_wall_amplitude", tr.end_wall_amplitude}});
  const auto& tm = s.timing;
  root.insert("timing",
              toml::table{{"duration", tm.duration},
                          {"t_minupdate", tm.t_minupdate},
                          {"t_icolmin", tm.t_icolmin},
                          {"tc_model", tm.tc_model},
                          {"t_takedata", tm.t_takedata},
                          {"position_every", tm.position_every},
                          {"velocity_update", tm.velocity_update == VelocityUpdate::kExact ? "exact" : "first_order"},
                          {"max_events_per_particle_per_window", tm.max_events_per_particle_per_window}});
  // Written only when set: the scenes without it keep their resolved text, and so their runs'
  // cache keys.
  if (tm.per_species_interval) root["timing"].as_table()->insert("per_species_interval", true);
  const bool paper = s.initial.generator == InitialGenerator::kPaperReplicas;
  root.insert("initial", toml::table{{"generator", paper ? "paper_replicas" : "random_relaxed"},
                                     {"replicas_per_side", s.initial.replicas_per_side},
                                     {"equilibration_time", s.initial.equilibration_time},
                                     {"velocity_rms", s.initial.velocity_rms}});
  std::ostringstream out;
  out << "# resolved scene from " << s.source << "; compacity C = " << s.compacity() << "\n";
  out << toml::toml_formatter(root) << "\n";
  return out.str();
}

}  // namespace granseg
