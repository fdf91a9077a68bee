// granseg-figure: the figure pipeline. `make` plans a figure's runs (paper_params/figures.toml and
// a profile), simulates the ones the cache lacks, writes the data table and plots it with the
// figure's gnuplot script; `check` tests the paper's claim on a data table; `report` writes
// figures/out/REPORT.md, and with --reference the drift of every figure's measures from an
// accepted paper-profile run's, which `reference` writes (figures/reference/).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "analysis/run_file.hpp"
#include "analysis/tables.hpp"
#include "figures/pipeline/claims.hpp"
#include "figures/pipeline/drift.hpp"
#include "figures/pipeline/figure_data.hpp"
#include "figures/pipeline/movie.hpp"
#include "figures/pipeline/plan.hpp"
#include "figures/pipeline/report_page.hpp"
#include "figures/pipeline/runner.hpp"
#include "figures/pipeline/verdict.hpp"
#include "sim/granseg_version.hpp"

namespace {

using namespace granseg::figures;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// This program's own path (Linux's /proc/self/exe; argv[0] may be a bare name found on PATH).
fs::path own_path(const char* argv0) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::absolute(argv0) : exe;
}

// An installed prefix (cmake --install) keeps paper_params/ and figures/ in share/granseg beside
// bin/; the cache and the figures then go under the working directory, as the share folder is
// for reading. A build tree's program reads the source tree it was built from.
struct Layout {
  std::string source, work;  // paper_params/ and figures/ under source; runs/ and figures/out under work
};
Layout default_layout(const char* argv0) {
  const fs::path share = own_path(argv0).parent_path().parent_path() / "share" / "granseg";
  std::error_code ec;
  if (fs::exists(share / "paper_params" / "figures.toml", ec)) return {fs::canonical(share).string(), "."};
  return {GRANSEG_SOURCE_DIR, GRANSEG_SOURCE_DIR};
}

struct Options {
  std::vector<std::string> figures;
  std::string profile = "quick";
  std::string source = GRANSEG_SOURCE_DIR;
  std::string work = GRANSEG_SOURCE_DIR;  // where runs/cache and figures/out go by default
  std::string cache, out;
  int jobs = 1;
  bool no_plot = false;
  bool skip_missing = false;
  bool controls_only = false;  // check: only that each control fails its mechanism conditions
  std::string launcher = "local";
  int first_seed = 1;     // the realisation: run k of a point has seed first_seed + k - 1
  int second_seed = 2;    // reference: the first seed of the realisation that measures the scatter
  bool simulate = false;  // reference: simulate and tabulate both realisations first
  MovieOptions movie;
  std::string movie_source;  // a run file (.h5) or a figure whose first run is shown
  std::string reference;     // folder of accepted measures files (report --reference, reference --to)
};

PlanPaths paths_of(const Options& o) {
  return {o.source + "/paper_params", o.cache.empty() ? o.work + "/runs/cache" : o.cache};
}
std::string out_dir(const Options& o) { return o.out.empty() ? o.work + "/figures/out" : o.out; }
// Another realisation's tables (and plots) go beside the default's, never over them.
std::string data_dir(const Options& o) {
  return out_dir(o) + "/" + o.profile + (o.first_seed == 1 ? "" : "-seed" + std::to_string(o.first_seed));
}
std::string plot_dir(const Options& o) { return o.first_seed == 1 ? out_dir(o) : data_dir(o); }

// The figures named on the command line, each one of figures.toml's (as `make figN` needs), or,
// where studies are allowed, of studies.toml's ("studies": all of them).
std::vector<std::string> expand(const Options& o, bool allow_studies = false) {
  const std::vector<std::string> all = figure_ids(paths_of(o));
  const std::vector<std::string> studies = study_ids(paths_of(o));
  if (o.figures.size() == 1 && o.figures[0] == "all") return all;
  if (allow_studies && o.figures.size() == 1 && o.figures[0] == "studies") return studies;
  for (const auto& id : o.figures) {
    if (std::find(all.begin(), all.end(), id) != all.end()) continue;
    if (std::find(studies.begin(), studies.end(), id) != studies.end()) {
      if (allow_studies) continue;
      throw PlanError(id + ": a study has no claim to check; its table is read in docs/discrepancies.md");
    }
    const bool list_studies = allow_studies && !studies.empty();
    throw PlanError(
        paths_of(o).params_dir + "/figures.toml: no figure '" + id + "' (allowed: " + all.front() + " ... " +
        all.back() + ", or all" +
        (list_studies ? "; studies.toml's " + studies.front() + " ... " + studies.back() + ", or studies" : "") + ")");
  }
  return o.figures;
}

std::string git_commit(const std::string& source) {
  const std::string cmd = "git -C '" + source + "' rev-parse --short HEAD 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  char buf[64] = {0};
  if (!p || !fgets(buf, sizeof buf, p.get())) return "unknown";
  std::string s(buf);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  const std::string dirty = "git -C '" + source + "' status --porcelain --untracked-files=no 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> d(popen(dirty.c_str(), "r"), pclose);
  if (d && fgets(buf, sizeof buf, d.get())) s += "+dirty";
  return s;
}

std::string outcomes_file(const Options& o) { return paths_of(o).params_dir + "/outcomes.toml"; }

Verdict judge(const std::string& id, const Options& o) {
  std::vector<std::string> controls;
  for (const Control& c : figure_controls(id, paths_of(o))) controls.push_back(c.name);
  return judge_figure(id, data_dir(o), o.profile, paths_of(o).params_dir + "/claims.toml", controls);
}

// A figure's plan followed by its controls' (a study has none).
std::vector<FigurePlan> plans_with_controls(const std::string& id, const Options& o) {
  std::vector<FigurePlan> plans = {plan_figure(id, o.profile, paths_of(o), o.first_seed)};
  for (const Control& c : figure_controls(id, paths_of(o)))
    plans.push_back(plan_figure(id, o.profile, paths_of(o), o.first_seed, c.name));
  return plans;
}

void plot(const FigurePlan& plan, const Options& o, const std::string& commit) {
  const std::string script = o.source + "/figures/" + (is_study(plan.id) ? "studies/" : "") + plan.id + ".gp";
  if (!fs::exists(script)) throw PlanError(script + ": no gnuplot script for " + plan.id);
  const std::string dat = data_dir(o) + "/" + plan.id;
  const std::string stamp =
      plan.id + " | profile " + plan.profile +
      (o.first_seed == 1 ? "" : " | first seed " + std::to_string(o.first_seed)) + " | commit " + commit + " | " +
      std::to_string(plan.all_runs().size()) + " runs" +
      (is_study(plan.id) ? "" : std::string(" | ") + figure_outcome_name(judge(plan.id, o).outcome));
  // The profile and its sizes, for the figure's corner (quotes would end gnuplot's string).
  std::string description = profile_description(plan.profile, paths_of(o));
  if (description.rfind(plan.profile + ": ", 0) == 0) description.erase(0, plan.profile.size() + 2);
  std::string profile_note = plan.profile + " profile: " + description;
  std::erase_if(profile_note, [](char c) { return c == '\'' || c == '"' || c == '\\'; });
  // The controls' tables, for the scripts that draw them faintly beside the data.
  std::string control_names, control_files;
  if (!is_study(plan.id))
    for (const Control& c : figure_controls(plan.id, paths_of(o))) {
      const std::string file = control_data_dir(data_dir(o), c.name) + "/" + plan.id + ".dat";
      if (!fs::exists(file)) continue;
      control_names += (control_names.empty() ? "" : " ") + c.name;
      control_files += (control_files.empty() ? "" : " ") + file;
    }
  for (const char* term : {"png", "pdf"}) {
    const std::string target = plot_dir(o) + "/" + plan.id + "." + term;
    const std::string cmd = "gnuplot -e \"dir='" + o.source + "/figures/'; data='" + dat + ".dat'; extra='" + dat +
                            (plan.kind == Kind::kSnapshots ? ".summary.dat" : ".fits") + "'; out='" + target +
                            ".tmp'; term='" + term + "'; stamp='" + stamp + "'; profile_note='" + profile_note +
                            "'; control_names='" + control_names + "'; control_files='" + control_files + "'\" '" +
                            script + "'";
    if (std::system(cmd.c_str()) != 0) throw PlanError("gnuplot failed on " + script + " (command: " + cmd + ")");
    fs::rename(target + ".tmp", target);
  }
}

int make(const Options& o, const std::string& granseg) {
  const auto start = Clock::now();
  const std::string commit = git_commit(o.source);
  // Plan every figure first, so that the runs of all of them share the job slots.
  std::vector<FigurePlan> plans;
  std::vector<const RunSpec*> runs;
  for (const auto& id : expand(o, true))
    for (FigurePlan& p : plans_with_controls(id, o)) {
      std::fprintf(stderr, "granseg-figure: %s%s (%s), profile %s: %zu runs\n", id.c_str(),
                   p.control.empty() ? "" : (" control " + p.control).c_str(), p.title.c_str(), o.profile.c_str(),
                   p.all_runs().size());
      plans.push_back(std::move(p));
    }
  for (const auto& plan : plans)
    for (const RunSpec* r : plan.all_runs()) runs.push_back(r);
  run_missing(runs, paths_of(o), {granseg, o.jobs, kFigureInsituMeasures, o.launcher});
  // Controls first, so that a figure's plot can show them beside its data.
  std::stable_partition(plans.begin(), plans.end(), [](const FigurePlan& p) { return !p.control.empty(); });
  for (const auto& plan : plans) {
    const std::string dir = plan.control.empty() ? data_dir(o) : control_data_dir(data_dir(o), plan.control);
    write_figure_data(plan, paths_of(o), {commit}, dir);
    const bool plotted = !o.no_plot && plan.control.empty();
    if (plotted) plot(plan, o, commit);
    const std::string plots = plotted ? plot_dir(o) + "/" + plan.id + ".{png,pdf}, " : "";
    std::fprintf(stderr, "granseg-figure: %s%s written: %sdata %s/%s.dat\n", plan.id.c_str(),
                 plan.control.empty() ? "" : (" control " + plan.control).c_str(), plots.c_str(), dir.c_str(),
                 plan.id.c_str());
  }
  std::fprintf(stderr, "granseg-figure: %zu figure(s) in %.1f s wall\n", plans.size(),
               std::chrono::duration<double>(Clock::now() - start).count());
  return 0;
}

int show_plan(const Options& o) {
  std::map<std::string, std::pair<double, bool>> runs;  // key -> estimated core-s, to simulate
  for (const auto& id : expand(o, true)) {
    for (const FigurePlan& plan : plans_with_controls(id, o)) {
      std::printf("%s%s: %s (%s)\n", id.c_str(), plan.control.empty() ? "" : (" control " + plan.control).c_str(),
                  plan.title.c_str(), kind_name(plan.kind));
      for (const RunSpec* r : plan.all_runs()) {
        const std::string stale = stale_reason(paths_of(o), *r, kFigureInsituMeasures);
        const bool cached = stale.empty() && is_cached(paths_of(o), *r);
        std::printf("  %s  %-8s  C = %.4f  N = %5d  %6g s  ~%-14s %s%s\n", r->hash.c_str(),
                    !stale.empty() ? "stale"
                    : cached       ? "cached"
                                   : "missing",
                    r->compacity, r->particles, r->duration, core_time_text(r->cost).c_str(), r->label.c_str(),
                    stale.empty() ? "" : ("  (" + stale + ")").c_str());
        runs[r->hash] = {r->cost, !cached};
      }
    }
  }
  std::vector<double> todo;
  double all = 0;
  for (const auto& [key, run] : runs) {
    all += run.first;
    if (run.second) todo.push_back(run.first);
  }
  double to_simulate = 0;
  for (const double c : todo) to_simulate += c;
  std::printf(
      "plan: %zu runs, %zu to simulate: about %s (%s for every run), %.2f h wall with --jobs %d "
      "(the cost model of docs/performance.md)\n",
      runs.size(), todo.size(), core_time_text(to_simulate).c_str(), core_time_text(all).c_str(),
      estimated_wall_seconds(todo, o.jobs) / 3600, o.jobs);
  return 0;
}

// CTest's SKIP_RETURN_CODE: the paper-profile checks skip where no paper data exists yet, and a
// control check skips where the figure is not expected to be reproduced.
constexpr int kSkipped = 77;

// The committed outcome at the profile, else at the profile it extends (the nightly's are the
// paper's: the same sizes, the same physics).
ExpectedOutcome expected(const std::string& id, const Options& o) {
  ExpectedOutcome e = expected_outcome(id, o.profile, outcomes_file(o));
  const std::string base = profile_base(o.profile, paths_of(o));
  if (!e.found && !base.empty()) e = expected_outcome(id, base, outcomes_file(o));
  return e;
}

// The computed outcome against the committed one: "" when they agree, else why not.
std::string against_expected(const std::string& id, const Verdict& v, const Options& o) {
  const ExpectedOutcome e = expected(id, o);
  if (!e.found)
    return "no expected outcome for " + id + " at profile " + o.profile + " in " + outcomes_file(o) +
           " (computed: " + figure_outcome_name(v.outcome) + ")";
  if (e.outcome == v.outcome) return "";
  return std::string("computed ") + figure_outcome_name(v.outcome) + ", expected " + figure_outcome_name(e.outcome) +
         " (" + e.where + ", measured: " + e.measured + ")";
}

void print_condition(const Verdict& v, const ConditionResult& c) {
  const Outcome k = v.of(c);
  std::printf("  %s: %s%s\n    %s\n    measured: %s\n", c.id.c_str(), outcome_name(k),
              k != c.outcome ? " (holds on the data, and a control meant to fail it meets it too)" : "",
              c.reading.c_str(), c.measured.c_str());
}

int check(const Options& o) {
  int differing = 0, controls_judged = 0;
  for (const auto& id : expand(o)) {
    if (o.skip_missing && !fs::exists(data_dir(o) + "/" + id + ".dat")) {
      std::printf("%s: SKIP: no %s data in %s (run `make %s PROFILE=%s`)\n", id.c_str(), o.profile.c_str(),
                  data_dir(o).c_str(), id.c_str(), o.profile.c_str());
      return kSkipped;
    }
    const Verdict v = judge(id, o);
    const std::string differs = against_expected(id, v, o);
    if (o.controls_only) {
      const ExpectedOutcome e = expected(id, o);
      bool all_fail = !v.controls.empty();
      for (const auto& k : v.controls) {
        std::printf("%s %s\n", id.c_str(), k.line().c_str());
        all_fail = all_fail && k.fails_mechanism();
      }
      if (!e.found || e.outcome != FigureOutcome::kReproduced) {
        std::printf("%s: SKIP: not expected to be reproduced at profile %s, so its controls need not fail\n",
                    id.c_str(), o.profile.c_str());
        continue;
      }
      ++controls_judged;
      if (!all_fail) {
        std::printf("%s: a control does not fail the conditions carrying the mechanism it removes\n", id.c_str());
        ++differing;
      }
      continue;
    }
    std::printf("%s: %s: %s\n  paper: \"%s\"\n", id.c_str(), figure_outcome_name(v.outcome), v.why().c_str(),
                v.claim.claim.c_str());
    for (const auto& c : v.claim.conditions) print_condition(v, c);
    if (!v.claim.readable) std::printf("  %s\n", v.claim.measured.c_str());
    for (const auto& k : v.controls) std::printf("  %s\n", k.line().c_str());
    if (!differs.empty()) {
      std::printf("%s: OUTCOME DIFFERS: %s\n", id.c_str(), differs.c_str());
      ++differing;
    } else {
      std::printf("%s: %s, as expected at profile %s\n", id.c_str(), figure_outcome_name(v.outcome), o.profile.c_str());
    }
  }
  if (differing) return 1;
  return o.controls_only && controls_judged == 0 ? kSkipped : 0;
}

// A figure's first run (simulated if the cache lacks it), or a run file, as a movie.
int movie(Options o, const std::string& granseg) {
  MovieOptions m = o.movie;
  m.source_dir = o.source;
  if (fs::path(o.movie_source).extension() == ".h5") {
    if (!fs::exists(o.movie_source)) throw PlanError(o.movie_source + ": no such run file");
    m.run_file = o.movie_source;
    m.stamp = fs::path(o.movie_source).filename().string() + " | granseg-figure movie";
  } else {
    o.figures = {o.movie_source};
    const FigurePlan plan = plan_figure(expand(o).front(), o.profile, paths_of(o), o.first_seed);
    const RunSpec* first = plan.all_runs().front();
    run_missing({first}, paths_of(o), {granseg, o.jobs, kFigureInsituMeasures, o.launcher});
    m.run_file = run_file_path(paths_of(o), *first);
    m.stamp = first->label + " | profile " + o.profile + " | commit " + git_commit(o.source);
  }
  const auto start = Clock::now();
  const int frames = make_movie(m);
  std::fprintf(stderr, "granseg-figure: wrote %s (%d frames of %s, %.1f s wall)\n", m.output.c_str(), frames,
               m.run_file.c_str(), std::chrono::duration<double>(Clock::now() - start).count());
  return 0;
}

// Every night's false-drift probability, shared among the figures compared (Bonferroni).
constexpr double kNightlyFalseDrift = 0.01;

std::string measures_path(const std::string& dir, const std::string& id) { return dir + "/" + id + ".measures.dat"; }

// Where a figure's measures come from: its data table's header, the run files named without the
// folder they sat in on the machine that made them.
std::vector<std::string> provenance(const std::string& id, const Options& o) {
  std::vector<std::string> lines = {id + " measures, written by granseg-figure " + std::string(GRANSEG_VERSION) +
                                    " (model " + std::to_string(GRANSEG_MODEL_VERSION) + ") from " + o.profile +
                                    "-profile tables, commit " + git_commit(o.source)};
  std::ifstream f(data_dir(o) + "/" + id + ".dat");
  std::string line;
  while (std::getline(f, line) && line.rfind("#", 0) == 0) {
    if (line.rfind("# source ", 0) == 0) {
      const std::size_t end = line.find("  (");
      const std::string file = line.substr(9, end == std::string::npos ? std::string::npos : end - 9);
      lines.push_back("source " + fs::path(file).filename().string() +
                      (end == std::string::npos ? "" : line.substr(end)));
    } else if (line.rfind("# profile ", 0) == 0) {
      lines.push_back(line.substr(2));
    }
  }
  return lines;
}

// A figure's reference: its measures, and how far their errors fall short of the scatter between
// realisations. A figure of one run per point needs a second realisation (first seed
// o.second_seed) to measure it; one of several runs per point has it in its errors already.
int write_reference(const Options& o, const std::string& granseg) {
  Options second = o;
  second.first_seed = o.second_seed;
  if (o.simulate) {  // both realisations' tables first: every figure's, and the single-run ones' second
    Options first = o;
    first.figures = expand(o);
    first.no_plot = true;
    second.figures.clear();
    for (const auto& id : first.figures)
      if (plan_figure(id, o.profile, paths_of(o), o.first_seed).runs_per_point == 1) second.figures.push_back(id);
    second.no_plot = true;
    make(first, granseg);
    if (!second.figures.empty()) make(second, granseg);
  }
  fs::create_directories(o.reference);
  for (const auto& id : expand(o)) {
    std::vector<Measure> m = figure_measures(id, data_dir(o));
    std::vector<std::string> lines = provenance(id, o);
    RealisationScales scales;
    const FigurePlan plan = plan_figure(id, o.profile, paths_of(o), o.first_seed);
    if (plan.runs_per_point > 1) {
      lines.push_back("errors: the scatter between each point's " + std::to_string(plan.runs_per_point) +
                      " runs, pooled over the points");
    } else {
      const std::string other = data_dir(second) + "/" + id + ".dat";
      if (!fs::exists(other))
        throw PlanError(id + " has one run per point, so its reference needs a second realisation: " + other +
                        " is missing (make " + id + " PROFILE=" + o.profile +
                        " FIRST_SEED=" + std::to_string(o.second_seed) + ")");
      const std::vector<Measure> m2 = figure_measures(id, data_dir(second));
      scales = realisation_scales(m, m2);
      const std::vector<std::string> dependent = realisation_dependent(m, m2);
      std::erase_if(m, [&](const Measure& x) {
        return std::find(dependent.begin(), dependent.end(), x.name) != dependent.end();
      });
      const std::vector<std::string> lines2 = provenance(id, second);
      lines.push_back("second realisation (first seed " + std::to_string(o.second_seed) + "), for the scale:");
      lines.insert(lines.end(), lines2.begin() + 1, lines2.end());
      for (const auto& name : dependent) lines.push_back("left out, as the two realisations differ in it: " + name);
    }
    write_measures(measures_path(o.reference, id), m, lines, scales);
    std::string scaled;
    for (const auto& [group, s] : scales) scaled += " " + group + " " + granseg::analysis::significant(s.factor, 3);
    std::fprintf(stderr, "granseg-figure: wrote %s (%zu measures; realisation scales:%s)\n",
                 measures_path(o.reference, id).c_str(), m.size(), scaled.empty() ? " none" : scaled.c_str());
  }
  return 0;
}

// The drift section of REPORT.md; the number of figures that drifted. Each figure's line goes
// into *lines too.
int report_drift(const Options& o, std::ofstream& f, std::map<std::string, std::string>* lines) {
  std::vector<std::string> compared;
  for (const auto& id : figure_ids(paths_of(o)))
    if (fs::exists(measures_path(o.reference, id))) compared.push_back(id);
  const double per_figure = kNightlyFalseDrift / std::max<std::size_t>(compared.size(), 1);
  f << "\n## Drift from the reference (" << o.reference << ")\n\n"
    << "Each figure's measures (every table value with its own standard error; each significant Voronoi "
    << "peak's position, to the bins that could have been its top, and height; the number of peaks) against the "
       "accepted run's. The "
    << "errors of a figure of one run per point are scaled by the reference's realisation scale of "
    << "each quantity, the scatter between two realisations over their own errors (figures/reference/"
    << "README.md). A figure drifts when a measure differs "
    << "by more than the Bonferroni threshold for its number of comparisons (Student's t where the "
    << "scale was estimated) times the combined error, so that a night without drift is reported as "
    << "drifted with probability " << kNightlyFalseDrift << " at most; a peak drifts when it moves "
    << "beyond that resolution, or when a peak appears or goes.\n\n"
    << "| figure | drift | measured |\n|---|---|---|\n";
  int drifted = 0;
  for (const auto& id : figure_ids(paths_of(o))) {
    if (!fs::exists(data_dir(o) + "/" + id + ".dat")) {
      f << "| " << id << " | **no data table** | " << data_dir(o) << "/" << id << ".dat is missing |\n";
      (*lines)[id] = "no data table";
      ++drifted;
      continue;
    }
    const std::vector<Measure> now = figure_measures(id, data_dir(o));
    write_measures(measures_path(data_dir(o), id), now, provenance(id, o));
    if (std::find(compared.begin(), compared.end(), id) == compared.end()) {
      f << "| " << id << " | no reference | " << now.size() << " measures written to " << measures_path(data_dir(o), id)
        << " |\n";
      (*lines)[id] = "no reference";
      continue;
    }
    const DriftResult d = compare_measures(now, read_measures(measures_path(o.reference, id)), per_figure);
    f << "| " << id << " | " << (d.drift() ? "**DRIFT**" : "none") << " | " << d.text() << " |\n";
    (*lines)[id] = std::string(d.drift() ? "DRIFT" : "none") + ": " + d.text();
    drifted += d.drift() ? 1 : 0;
  }
  return drifted;
}

// A figure's runs and its controls' (each once): how many, their estimated cost, and the measured
// wall times of those cached.
void add_costs(const std::vector<FigurePlan>& plans, const Options& o, PageFigure* page) {
  std::map<std::string, const RunSpec*> runs;
  for (const FigurePlan& plan : plans)
    for (const RunSpec* r : plan.all_runs()) runs[r->hash] = r;
  page->runs = static_cast<int>(runs.size());
  for (const auto& [key, r] : runs) {
    page->estimated_core_s += r->cost;
    if (!is_cached(paths_of(o), *r)) continue;
    try {
      const double wall = granseg::analysis::RunFile(run_file_path(paths_of(o), *r)).wall_seconds();
      if (std::isfinite(wall)) page->measured_core_s += wall, ++page->measured_runs;
    } catch (const std::exception&) {  // a file that cannot be read has no time to add
    }
  }
}

// The report page's entry of one figure, its links relative to the page's folder.
PageFigure page_figure(const std::string& id, const Verdict& v, const std::string& differs, const Options& o) {
  PageFigure p;
  p.id = id;
  const std::vector<FigurePlan> plans = plans_with_controls(id, o);
  p.title = plans.front().title;
  p.verdict = v;
  p.expectation = differs.empty() ? "as expected" : "differs: " + differs;
  const fs::path page_dir = plot_dir(o);
  auto relative = [&](const std::string& file) { return fs::relative(file, page_dir).string(); };
  for (const char* term : {"png", "pdf"}) {
    const std::string file = plot_dir(o) + "/" + id + "." + term;
    if (!fs::exists(file)) continue;
    if (std::string(term) == "png") p.plot = relative(file);
    p.links.emplace_back(std::string(term == std::string("png") ? "PNG" : "PDF"), relative(file));
  }
  const std::string table = data_dir(o) + "/" + id + ".dat";
  if (fs::exists(table)) p.links.emplace_back("data table", relative(table));
  for (const ControlVerdict& c : v.controls) {
    const std::string control_table = control_data_dir(data_dir(o), c.name) + "/" + id + ".dat";
    if (fs::exists(control_table)) p.links.emplace_back("control " + c.name + " table", relative(control_table));
  }
  add_costs(plans, o, &p);
  return p;
}

int report(const Options& o) {
  const std::string path = plot_dir(o) + "/REPORT.md";
  ReportPage page{o.profile, profile_description(o.profile, paths_of(o)), git_commit(o.source), GRANSEG_VERSION, {}};
  std::ofstream f(path + ".tmp");
  f << "# Figure report (profile " << o.profile << ", commit " << git_commit(o.source) << ")\n\n"
    << "Each figure's data table (" << data_dir(o) << "/figN.dat) against the paper's claim; "
    << "each condition's reading, threshold and error model are in paper_params/claims.toml, each "
       "control's scenes in paper_params/figures.toml, the committed outcomes in paper_params/outcomes.toml.\n\n"
    << "| figure | claim | outcome | conditions and controls |\n|---|---|---|---|\n";
  int failed = 0;
  for (const auto& id : figure_ids(paths_of(o))) {
    const Verdict v = judge(id, o);
    const std::string differs = against_expected(id, v, o);
    std::string measured;
    for (const auto& c : v.claim.conditions)
      measured += (measured.empty() ? "" : "<br>") + c.id + " (" + outcome_name(v.of(c)) + "): " + c.measured;
    for (const auto& k : v.controls) measured += "<br>" + k.line();
    f << "| [" << id << "](" << id << ".png) | " << v.claim.claim << " | **" << figure_outcome_name(v.outcome) << "**"
      << (differs.empty() ? " (as expected)" : "; **differs**: " + differs) << " | "
      << (measured.empty() ? v.claim.measured : measured) << " |\n";
    failed += differs.empty() ? 0 : 1;
    page.figures.push_back(page_figure(id, v, differs, o));
  }
  std::map<std::string, std::string> drift_lines;
  const int drifted = o.reference.empty() ? 0 : report_drift(o, f, &drift_lines);
  f.close();
  fs::rename(path + ".tmp", path);
  for (PageFigure& p : page.figures)
    if (drift_lines.count(p.id)) p.drift = drift_lines[p.id];
  const std::string page_path = plot_dir(o) + "/index.html";
  write_report_page(page_path, page);
  std::fprintf(stderr, "granseg-figure: wrote %s\n", page_path.c_str());
  std::fprintf(stderr, "granseg-figure: wrote %s (%d outcomes differ from paper_params/outcomes.toml; %d drifted)\n",
               path.c_str(), failed, drifted);
  return failed == 0 && drifted == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granseg-figure: regenerate the figures of Ehrhardt, Stephenson & Reis, PRE 71, 041301 (2005)"};
  app.set_version_flag("--version",
                       std::string(GRANSEG_VERSION) + " (model " + std::to_string(GRANSEG_MODEL_VERSION) + ")");
  app.require_subcommand(1);
  Options o;
  std::string granseg = (own_path(argv[0]).parent_path() / "granseg").string();
  const Layout layout = default_layout(argv[0]);
  o.source = layout.source;
  o.work = layout.work;
  auto common = [&](CLI::App* c) {
    c->add_option("figures", o.figures,
                  "fig1 ... fig15, or all; for make and plan also study5 ... (studies.toml), or studies")
        ->required();
    c->add_option("--profile", o.profile, "quick, nightly or paper (paper_params/profiles/)");
    c->add_option("--source", o.source, "source tree (paper_params/, figures/)");
    c->add_option("--cache", o.cache, "run cache (default <source>/runs/cache)");
    c->add_option("--out", o.out, "output folder (default <source>/figures/out)");
    c->add_option("--first-seed", o.first_seed,
                  "seed of each point's first run (another realisation; tables in <out>/<profile>-seed<N>)")
        ->check(CLI::Range(0, 1000000000));
  };
  auto* make_cmd = app.add_subcommand("make", "simulate what the cache lacks, write the data, plot");
  common(make_cmd);
  make_cmd->add_option("-j,--jobs", o.jobs, "engine runs at a time")->check(CLI::Range(1, 256));
  make_cmd->add_flag("--no-plot", o.no_plot, "data tables only");
  make_cmd->add_option("--launcher", o.launcher, "local (child processes) or slurm (a job array via sbatch --wait)")
      ->check(CLI::IsMember({"local", "slurm"}));
  make_cmd->add_option("--granseg", granseg, "the granseg executable");
  auto* plan_cmd = app.add_subcommand(
      "plan", "list a figure's runs, whether they are cached, and their estimated cost (core-s, wall for --jobs)");
  common(plan_cmd);
  plan_cmd->add_option("-j,--jobs", o.jobs, "engine runs at a time, for the wall-time estimate")
      ->check(CLI::Range(1, 256));
  auto* check_cmd = app.add_subcommand(
      "check", "judge a figure's claim on its data and controls; exit 1 where the outcome differs from outcomes.toml");
  common(check_cmd);
  check_cmd->add_flag("--skip-missing", o.skip_missing, "exit 77 (skipped) when the profile has no data table");
  check_cmd->add_flag("--controls", o.controls_only,
                      "only the controls: exit 1 unless each fails a condition carrying its mechanism (77 where "
                      "the figure is not expected to be reproduced)");
  auto* movie_cmd = app.add_subcommand("movie", "a run's stored frames as a movie (.mp4 or .gif), drawn as Fig. 1");
  movie_cmd->add_option("run", o.movie_source, "a run file (.h5), or a figure (fig1 ...) whose first run to show")
      ->required();
  movie_cmd->add_option("-o,--output", o.movie.output, "the movie: .mp4 (H.264) or .gif")->required();
  movie_cmd->add_option("--fps", o.movie.frames_per_second, "frames per second")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 120.0));
  movie_cmd->add_option("--width", o.movie.width, "width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(64, 7680));
  movie_cmd->add_option("--frames", o.movie.frames,
                        "stored frames FIRST:LAST[:STRIDE], 0-based, inclusive (default: all)");
  movie_cmd->add_option("-j,--jobs", o.movie.jobs, "gnuplot processes drawing frames at a time")
      ->check(CLI::Range(1, 256));
  movie_cmd->add_option("--profile", o.profile, "for a figure: quick or paper");
  movie_cmd->add_option("--source", o.source, "source tree");
  movie_cmd->add_option("--cache", o.cache, "run cache (default <source>/runs/cache)");
  movie_cmd->add_option("--first-seed", o.first_seed, "for a figure: the realisation, as for make")
      ->check(CLI::Range(0, 1000000000));
  movie_cmd->add_option("--launcher", o.launcher, "for a figure's run: local or slurm")
      ->check(CLI::IsMember({"local", "slurm"}));
  movie_cmd->add_option("--granseg", granseg, "the granseg executable");
  auto* report_cmd = app.add_subcommand("report", "check every figure and write figures/out/REPORT.md");
  report_cmd->add_option("--profile", o.profile, "quick, nightly or paper");
  report_cmd->add_option("--source", o.source, "source tree");
  report_cmd->add_option("--out", o.out, "output folder");
  report_cmd->add_option("--first-seed", o.first_seed, "as for make")->check(CLI::Range(0, 1000000000));
  report_cmd->add_option("--reference", o.reference, "compare each figure's measures with DIR/figN.measures.dat")
      ->check(CLI::ExistingDirectory);
  auto* reference_cmd =
      app.add_subcommand("reference", "write each figure's measures from its data table, as an accepted reference");
  common(reference_cmd);
  reference_cmd->add_option("--to", o.reference, "folder for figN.measures.dat")->required();
  reference_cmd
      ->add_option("--second-seed", o.second_seed,
                   "first seed of the second realisation (<out>/<profile>-seed<N>), for figures of one run "
                   "per point")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000000));
  reference_cmd->add_flag("--make", o.simulate,
                          "first simulate what the cache lacks and write the tables of both realisations (the "
                          "second only for figures of one run per point)");
  reference_cmd->add_option("-j,--jobs", o.jobs, "with --make: engine runs at a time")->check(CLI::Range(1, 256));
  reference_cmd->add_option("--launcher", o.launcher, "with --make: local or slurm")
      ->check(CLI::IsMember({"local", "slurm"}));
  reference_cmd->add_option("--granseg", granseg, "with --make: the granseg executable");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;  // command-line errors exit 2, as bad figures and profiles do
  }
  // A --source of one's own also holds the runs and figures, as it always has.
  if (o.source != layout.source) o.work = o.source;
  try {
    if (*make_cmd) return make(o, granseg);
    if (*plan_cmd) return show_plan(o);
    if (*check_cmd) return check(o);
    if (*report_cmd) return report(o);
    if (*reference_cmd) return write_reference(o, granseg);
    if (*movie_cmd) return movie(o, granseg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granseg-figure: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
