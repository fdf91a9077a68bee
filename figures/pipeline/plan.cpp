#include "figures/pipeline/plan.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <unistd.h>

#include "sim/engine.hpp"
#include "sim/granseg_version.hpp"
#include "sim/scene.hpp"
#include "sim/toml_merge.hpp"
#include "sim/toml_read.hpp"

namespace granseg::figures {
namespace fs = std::filesystem;

// The fit of bench/fit_cost_model.py to the cache's 722 runs (quick and paper scenes, 1/16 and
// full tray, C = 0.30-0.78): within a factor 2 of the measured time for 98 % of them.
double estimated_core_seconds(const Scene& scene) {
  constexpr double kSecondsPerParticleWindow = 3.25e-8;  // s: the sweep, the draws, the prediction
  constexpr double kSecondsPerEvent = 2.46e-7;           // s: a collision and its re-predictions
  // Events per particle per simulated second grow with the compacity as exp(a + b C).
  constexpr double kEventRateLog = 1.918, kEventRateSlope = 6.407;
  const double windows = scene.timing.duration / (0.5 * scene.timing.t_minupdate);
  const double events =
      scene.particle_count() * scene.timing.duration * std::exp(kEventRateLog + kEventRateSlope * scene.compacity());
  return kSecondsPerParticleWindow * scene.particle_count() * windows + kSecondsPerEvent * events;
}

std::string core_time_text(double seconds) {
  char b[32];
  if (seconds < 100)
    std::snprintf(b, sizeof b, "%.3g core-s", seconds);
  else if (seconds < 6000)
    std::snprintf(b, sizeof b, "%.1f core-min", seconds / 60);
  else
    std::snprintf(b, sizeof b, "%.2f core-h", seconds / 3600);
  return b;
}

double estimated_wall_seconds(std::vector<double> core_seconds, int jobs) {
  std::sort(core_seconds.begin(), core_seconds.end(), std::greater<>());
  std::vector<double> slot(static_cast<std::size_t>(std::max(jobs, 1)), 0.0);
  for (const double c : core_seconds) *std::min_element(slot.begin(), slot.end()) += c;
  return *std::max_element(slot.begin(), slot.end());
}

namespace {

toml::table parse_file(const std::string& path) {
  try {
    return read_toml_file(path);
  } catch (const toml::parse_error& e) {
    throw PlanError(path + ":" + std::to_string(e.source().begin.line) +
                    ": TOML syntax error: " + std::string(e.description()));
  }
}

void require_known(const toml::table& t, const std::set<std::string>& allowed, const std::string& file,
                   const std::string& where) {
  for (const auto& [k, v] : t) {
    if (allowed.count(std::string(k.str()))) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw PlanError(file + ":" + std::to_string(v.source().begin.line) + ": unknown key '" + where +
                    std::string(k.str()) + "' (allowed: " + list + ")");
  }
}

void set_path(toml::table& t, const std::vector<std::string>& path, double value) {
  toml::table* at = &t;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (!at->get_as<toml::table>(path[i])) at->insert_or_assign(path[i], toml::table{});
    at = at->get_as<toml::table>(path[i]);
  }
  at->insert_or_assign(path.back(), value);
}

std::vector<double> numbers(const toml::node* n, const std::string& file, const std::string& key) {
  std::vector<double> out;
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a) throw PlanError(file + ": key '" + key + "' must be an array of numbers");
  for (const auto& e : *a) {
    if (!e.is_number()) throw PlanError(file + ": key '" + key + "' must be an array of numbers");
    out.push_back(e.value<double>().value());
  }
  return out;
}

// FNV-1a, 64 bit: stable across compilers and machines, unlike std::hash.
std::string fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The key is the resolved scene (every parameter, the seed; comments and the file's name
// dropped) and the model version, so equal physics shares one run across figures and profiles.
std::string cache_key(const Scene& scene) {
  std::string text = scene_settings(scene_to_toml(scene));
  // A scene without Langevin forces runs in the engine's adaptive windows (its
  // trajectories changed at round-off, those of every other scene did not): its key says so.
  if (is_force_free(scene)) text += "force_free_loop = adaptive_windows\n";
  return fnv1a(text + "model_version = " + std::to_string(GRANSEG_MODEL_VERSION) + "\n");
}

std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kSnapshots: return "snapshots";
    case Kind::kTimeSeries: return "time_series";
    case Kind::kSaturation: return "saturation";
    case Kind::kVoronoi: return "voronoi";
    case Kind::kVoronoiPeaks: return "voronoi_peaks";
  }
  return "?";
}

std::vector<const RunSpec*> FigurePlan::all_runs() const {
  std::vector<const RunSpec*> out;
  for (const auto& s : series)
    for (const auto& p : s.points)
      for (const auto& r : p.runs) out.push_back(&r);
  return out;
}

namespace {

// The [<prefix>N] tables of a manifest, in the order of N.
std::vector<std::string> numbered_ids(const std::string& file, const std::string& prefix) {
  const toml::table manifest = parse_file(file);
  std::vector<std::string> ids;
  for (const auto& [k, v] : manifest) ids.emplace_back(k.str());
  auto number = [&](const std::string& id) {
    if (id.rfind(prefix, 0) != 0 || id.size() == prefix.size() ||
        id.find_first_not_of("0123456789", prefix.size()) != std::string::npos)
      throw PlanError(file + ": table '" + id + "' is not named " + prefix + "N");
    return std::stoi(id.substr(prefix.size()));
  };
  std::sort(ids.begin(), ids.end(), [&](const std::string& a, const std::string& b) { return number(a) < number(b); });
  return ids;
}

}  // namespace

bool is_study(const std::string& id) { return id.rfind("study", 0) == 0; }

std::string manifest_path(const std::string& id, const PlanPaths& paths) {
  return paths.params_dir + (is_study(id) ? "/studies.toml" : "/figures.toml");
}

std::vector<std::string> figure_ids(const PlanPaths& paths) {
  return numbered_ids(paths.params_dir + "/figures.toml", "fig");
}

// A source tree without studies.toml (a test's own paper_params/) has no studies.
std::vector<std::string> study_ids(const PlanPaths& paths) {
  const std::string file = paths.params_dir + "/studies.toml";
  return fs::exists(file) ? numbered_ids(file, "study") : std::vector<std::string>{};
}

std::string run_scene_path(const PlanPaths& p, const RunSpec& r) { return p.cache_dir + "/" + r.hash + ".toml"; }
std::string run_file_path(const PlanPaths& p, const RunSpec& r) { return p.cache_dir + "/" + r.hash + ".h5"; }
std::string run_log_path(const PlanPaths& p, const RunSpec& r) { return p.cache_dir + "/" + r.hash + ".log"; }

void write_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(temporary);
    f << text;
    if (!f) throw PlanError("cannot write " + temporary);
  }
  std::filesystem::rename(temporary, path);
}

namespace {

std::string profile_path(const std::string& profile, const PlanPaths& paths) {
  const std::string dir = paths.params_dir + "/profiles";
  const std::string file = dir + "/" + profile + ".toml";
  if (fs::exists(file)) return file;
  std::set<std::string> names;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".toml") names.insert(e.path().stem().string());
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  throw PlanError(file + ": no such profile (allowed PROFILE: " + allowed + ")");
}

// A profile's table; `extends = "NAME"` takes profile NAME's tables and merges this one's over
// them, so that a profile that differs from another in one setting says only that setting.
toml::table load_profile(const std::string& profile, const PlanPaths& paths) {
  const std::string file = profile_path(profile, paths);
  toml::table own = parse_file(file);
  const toml::node* extends = own.get("extends");
  if (!extends) return own;
  const auto base_name = extends->value<std::string>();
  if (!base_name || *base_name == profile)
    throw PlanError(file + ": key 'extends' must name another profile of " + paths.params_dir + "/profiles");
  toml::table base = parse_file(profile_path(*base_name, paths));
  if (base.contains("extends"))
    throw PlanError(file + ": key 'extends' = \"" + *base_name +
                    "\" names a profile that extends another (one level only)");
  own.erase("extends");
  merge_into(base, own);
  return base;
}

}  // namespace

std::string profile_description(const std::string& profile, const PlanPaths& paths) {
  return load_profile(profile, paths)["description"].value_or(std::string());
}

namespace {}  // namespace

std::string profile_base(const std::string& profile, const PlanPaths& paths) {
  const toml::table own = parse_file(profile_path(profile, paths));
  return own["extends"].value_or(std::string());
}

std::vector<Control> figure_controls(const std::string& id, const PlanPaths& paths) {
  const std::string file = manifest_path(id, paths);
  const toml::table manifest = parse_file(file);
  std::vector<Control> out;
  const toml::node* n = manifest[id]["control"].node();
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) throw PlanError(file + ": key '" + id + ".control' must be an array of tables ([[" + id + ".control]])");
  for (const auto& e : *a) {
    const toml::table* t = e.as_table();
    if (!t) throw PlanError(file + ": key '" + id + ".control' entries must be tables");
    require_known(*t, {"name", "removes", "sentence", "scenes"}, file, id + ".control.");
    Control c;
    c.name = (*t)["name"].value_or(std::string());
    c.removes = (*t)["removes"].value_or(std::string());
    c.sentence = (*t)["sentence"].value_or(std::string());
    const toml::table* sc = (*t)["scenes"].as_table();
    if (c.name.empty() || c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      throw PlanError(file + ":" + std::to_string(t->source().begin.line) + ": key '" + id +
                      ".control.name' must be a non-empty name of a-z, 0-9 and _");
    if (c.removes.empty() || c.sentence.empty())
      throw PlanError(file + ":" + std::to_string(t->source().begin.line) + ": control '" + c.name + "' of " + id +
                      " needs 'removes' and 'sentence' (what it takes away, and the paper's sentence naming it)");
    if (!sc || sc->empty())
      throw PlanError(file + ":" + std::to_string(t->source().begin.line) + ": control '" + c.name + "' of " + id +
                      " needs 'scenes' = { \"figure's scene\" = \"control's scene\" }");
    for (const auto& [from, to] : *sc) {
      const auto target = to.value<std::string>();
      if (!target || !fs::exists(paths.params_dir + "/" + *target))
        throw PlanError(file + ":" + std::to_string(to.source().begin.line) + ": control '" + c.name + "' of " + id +
                        ": scene '" + std::string(from.str()) + "' replaced by a file that is not in " +
                        paths.params_dir);
      c.scenes[std::string(from.str())] = *target;
    }
    for (const auto& o : out)
      if (o.name == c.name) throw PlanError(file + ": two controls of " + id + " named '" + c.name + "'");
    out.push_back(std::move(c));
  }
  return out;
}

std::string control_data_dir(const std::string& data_dir, const std::string& control) {
  return data_dir + "/control-" + control;
}

FigurePlan plan_figure(const std::string& id, const std::string& profile, const PlanPaths& paths,
                       std::int64_t first_seed, const std::string& control) {
  const std::string manifest_file = manifest_path(id, paths);
  const std::string profile_file = profile_path(profile, paths);
  const toml::table manifest = parse_file(manifest_file);
  const toml::table prof = load_profile(profile, paths);
  const auto* fig = manifest[id].as_table();
  if (!fig) throw PlanError(manifest_file + ": no figure '" + id + "'");
  require_known(*fig,
                {"title", "kind", "measure", "runs_per_point", "times", "frames", "transition_fits",
                 "experimental_transition", "series", "control"},
                manifest_file, id + ".");

  std::set<std::string> profile_keys = {"description", "runs_per_point", "scene"};  // "extends" is merged away
  for (const auto& f : figure_ids(paths)) profile_keys.insert(f);
  for (const auto& f : study_ids(paths)) profile_keys.insert(f);
  require_known(prof, profile_keys, profile_file, "");
  const toml::table* prof_fig = prof[id].as_table();
  if (prof_fig) require_known(*prof_fig, {"times", "runs_per_point", "scene", "frames"}, profile_file, id + ".");

  FigurePlan plan;
  plan.id = id;
  plan.profile = profile;
  plan.control = control;
  std::map<std::string, std::string> replaced;
  if (!control.empty()) {
    const auto controls = figure_controls(id, paths);
    const auto c = std::find_if(controls.begin(), controls.end(), [&](const Control& k) { return k.name == control; });
    if (c == controls.end()) {
      std::string names;
      for (const auto& k : controls) names += (names.empty() ? "" : ", ") + k.name;
      throw PlanError(manifest_file + ": " + id + " has no control '" + control +
                      "' (controls: " + (names.empty() ? "none" : names) + ")");
    }
    replaced = c->scenes;
  }
  std::set<std::string> used;  // the replaced scenes some series uses
  plan.title = (*fig)["title"].value_or(std::string(id));
  const std::string kind = (*fig)["kind"].value_or(std::string());
  static const std::vector<std::pair<std::string, Kind>> kinds = {{"snapshots", Kind::kSnapshots},
                                                                  {"time_series", Kind::kTimeSeries},
                                                                  {"saturation", Kind::kSaturation},
                                                                  {"voronoi", Kind::kVoronoi},
                                                                  {"voronoi_peaks", Kind::kVoronoiPeaks}};
  auto kind_it = std::find_if(kinds.begin(), kinds.end(), [&](const auto& k) { return k.first == kind; });
  if (kind_it == kinds.end())
    throw PlanError(manifest_file + ": key '" + id + ".kind' = \"" + kind +
                    "\" (allowed: snapshots, time_series, saturation, voronoi, voronoi_peaks)");
  plan.kind = kind_it->second;
  plan.measure = (*fig)["measure"].value_or(std::string());
  if ((plan.kind == Kind::kTimeSeries || plan.kind == Kind::kSaturation) && plan.measure != "W" &&
      plan.measure != "area")
    throw PlanError(manifest_file + ": key '" + id + ".measure' must be \"W\" or \"area\"");
  plan.runs_per_point =
      static_cast<int>((*fig)["runs_per_point"].value_or(prof["runs_per_point"].value_or(std::int64_t{1})));
  plan.times = numbers((*fig)["times"].node(), manifest_file, id + ".times");
  plan.frames = static_cast<int>((*fig)["frames"].value_or(std::int64_t{45}));
  plan.transition_fits = (*fig)["transition_fits"].value_or(false);
  plan.experimental_transition =
      numbers((*fig)["experimental_transition"].node(), manifest_file, id + ".experimental_transition");
  if (prof_fig) {
    if (auto t = numbers((*prof_fig)["times"].node(), profile_file, id + ".times"); !t.empty()) plan.times = t;
    if (auto r = (*prof_fig)["runs_per_point"].value<std::int64_t>()) plan.runs_per_point = static_cast<int>(*r);
    if (auto f = (*prof_fig)["frames"].value<std::int64_t>()) plan.frames = static_cast<int>(*f);
  }
  if (plan.runs_per_point < 1 || plan.runs_per_point > 100)
    throw PlanError(manifest_file + ": key '" + id + ".runs_per_point' out of range (allowed 1 ... 100)");

  toml::table overrides;
  if (const auto* s = prof["scene"].as_table()) merge_into(overrides, *s);
  if (prof_fig)
    if (const auto* s = (*prof_fig)["scene"].as_table()) merge_into(overrides, *s);

  const auto* series = (*fig)["series"].as_array();
  if (!series || series->empty()) throw PlanError(manifest_file + ": figure '" + id + "' has no [[" + id + ".series]]");
  fs::create_directories(paths.cache_dir);
  for (const auto& node : *series) {
    const auto* st = node.as_table();
    if (!st) throw PlanError(manifest_file + ": '" + id + ".series' entries must be tables");
    require_known(*st, {"name", "scene", "compacity", "noise_scale"}, manifest_file, id + ".series.");
    Series out;
    out.name = (*st)["name"].value_or(std::string());
    out.scene_file = (*st)["scene"].value_or(std::string());
    if (const auto r = replaced.find(out.scene_file); r != replaced.end()) {
      used.insert(r->first);
      out.scene_file = r->second;
    }
    const std::string family = fs::absolute(paths.params_dir + "/" + out.scene_file).lexically_normal().string();
    if (out.scene_file.empty() || !fs::exists(family))
      throw PlanError(manifest_file + ": key '" + id + ".series.scene' = \"" + out.scene_file + "\" names no file in " +
                      paths.params_dir);
    std::vector<double> values = {0.0};
    if (st->contains("compacity")) {
      out.scan = "compacity";
      values = numbers((*st)["compacity"].node(), manifest_file, id + ".series.compacity");
    } else if (st->contains("noise_scale")) {
      out.scan = "noise_scale";
      values = numbers((*st)["noise_scale"].node(), manifest_file, id + ".series.noise_scale");
    }
    // The noise scan multiplies the family's own noise values; only it needs the family resolved.
    const Scene base = out.scan == "noise_scale" ? load_scene(family) : Scene{};
    for (double v : values) {
      Point point;
      point.value = v;
      for (int replica = 1; replica <= plan.runs_per_point; ++replica) {
        toml::table t = overrides;
        if (out.scan == "compacity") set_path(t, {"composition", "compacity"}, v);
        if (out.scan == "noise_scale") {
          for (const char* sp : {"c", "p"}) {
            const auto& q = base.species[std::string(sp) == "c" ? kC : kP];
            set_path(t, {"species", sp, "noise_x"}, v * q.noise_x);
            set_path(t, {"species", sp, "noise_y"}, v * q.noise_y);
          }
        }
        const std::int64_t seed = first_seed + replica - 1;
        t.insert_or_assign("seed", seed);
        RunSpec run;
        run.value = v;
        run.replica = replica;
        run.seed = seed;
        run.label =
            id + (control.empty() ? "" : " control " + control) + (out.name.empty() ? "" : " " + out.name) +
            (out.scan.empty() ? ""
                              : " " + std::string(out.scan == "compacity" ? "C" : "sigma") + "=" + format_value(v)) +
            " #" + std::to_string(seed);
        std::ostringstream text;
        text << "# " << run.label << " (profile " << profile << "), written by granseg-figure from "
             << "paper_params/" << fs::path(manifest_file).filename().string() << " and profiles/" << profile
             << ".toml\n";
        text << "extends = \"" << family << "\"\n" << toml::toml_formatter(t) << "\n";
        run.scene_text = text.str();
        // Resolve through the engine's own loader, so the key sees exactly what a run sees.
        const std::string scratch = paths.cache_dir + "/.plan-" + std::to_string(::getpid()) + ".toml";
        {
          std::ofstream f(scratch);
          f << run.scene_text;
        }
        Scene resolved;
        try {
          resolved = load_scene(scratch);
        } catch (const SceneError& e) {
          fs::remove(scratch);
          throw PlanError(std::string("run '") + run.label + "' (profile " + profile + "): " + e.what());
        }
        fs::remove(scratch);
        run.hash = cache_key(resolved);
        run.resolved_scene = scene_to_toml(resolved);
        run.compacity = resolved.compacity();
        run.particles = resolved.particle_count();
        run.duration = resolved.timing.duration;
        run.cost = estimated_core_seconds(resolved);
        point.runs.push_back(run);
      }
      out.points.push_back(std::move(point));
    }
    plan.series.push_back(std::move(out));
  }
  for (const auto& [from, to] : replaced)
    if (!used.count(from))
      throw PlanError(manifest_file + ": control '" + control + "' of " + id + " replaces '" + from +
                      "', which no series of the figure uses");
  return plan;
}

}  // namespace granseg::figures
