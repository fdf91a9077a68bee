#include "figures/pipeline/runner.hpp"

#include "analysis/run_file.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "analysis/run_file.hpp"
#include "sim/granseg_version.hpp"
#include "sim/h5md_writer.hpp"
#include "sim/run_lock.hpp"

namespace granseg::figures {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  const RunSpec* run;
  Clock::time_point start;
  bool resumed;  // started with --resume
};

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execv(args[0], args.data());
  std::perror("granseg-figure: cannot start granseg");
  _exit(127);
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Whether `granseg run` left a .part and a checkpoint beside the run file, to resume from.
bool resumable(const std::string& out) {
  return fs::exists(H5mdWriter::part_path(out)) && fs::exists(H5mdWriter::checkpoint_path(out));
}

// A run whose resume failed (`why`: its log's last line) is run once more from the start.
void report_rerun_from_start(const RunSpec& r, const std::string& why) {
  std::fprintf(stderr, "granseg-figure: resuming %s failed (%s); running it from the start\n", r.label.c_str(),
               why.c_str());
}

// The run's command line. A .part left by a killed run is continued where its last checkpoint
// stopped, unless `afresh`; one killed before its first checkpoint starts afresh (which
// replaces the .part).
std::vector<std::string> run_command(const RunSpec& r, const PlanPaths& paths, const RunnerOptions& options,
                                     bool afresh = false) {
  const std::string out = run_file_path(paths, r);
  std::vector<std::string> argv = {options.granseg, "run", run_scene_path(paths, r), "-o", out};
  if (!options.insitu_measures.empty()) {
    argv.push_back("--measure");
    argv.push_back(options.insitu_measures);
  }
  if (!afresh && resumable(out)) argv.push_back("--resume");
  return argv;
}

// One Slurm job array, a task per run; `sbatch --wait` returns when all tasks have ended and
// passes a failure through. Progress goes to each run's log as for local runs. Returns sbatch's
// status and the runs that failed, each with its log's last line; those in `afresh` ran from
// the start.
struct SlurmFailure {
  const RunSpec* run;
  bool resumed;
  std::string why;
};
struct SlurmOutcome {
  int sbatch_status;
  std::vector<SlurmFailure> failures;
};
SlurmOutcome run_on_slurm(const std::vector<const RunSpec*>& todo, const PlanPaths& paths, const RunnerOptions& options,
                          const std::set<const RunSpec*>& afresh) {
  const std::string list = paths.cache_dir + "/.slurm-" + std::to_string(::getpid()) + ".tasks";
  const std::string script = list + ".sh";
  std::set<const RunSpec*> resumed;
  {
    std::ofstream f(list);
    for (const RunSpec* r : todo) {
      const std::vector<std::string> argv = run_command(*r, paths, options, afresh.count(r) > 0);
      if (argv.back() == "--resume") resumed.insert(r);
      std::string line;
      for (const auto& a : argv) line += quoted(a) + " ";
      f << line << ">> " << quoted(run_log_path(paths, *r)) << " 2>&1\n";
    }
    std::ofstream s(script);
    s << "#!/bin/bash\n# granseg-figure: one engine run per array task\n"
      << "exec bash -c \"$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << quoted(list) << ")\"\n";
  }
  const std::string cmd = "sbatch --wait --job-name=granseg --output=/dev/null --array=0-" +
                          std::to_string(todo.size() - 1) + "%" + std::to_string(options.jobs) + " " + quoted(script);
  std::fprintf(stderr, "granseg-figure: submitting %zu runs to Slurm: %s\n", todo.size(), cmd.c_str());
  const auto start = Clock::now();
  const int status = std::system(cmd.c_str());
  fs::remove(list);
  fs::remove(script);
  std::fprintf(stderr, "granseg-figure: Slurm array ended after %.1f s wall (sbatch status %d)\n", seconds_since(start),
               status);
  SlurmOutcome outcome{status, {}};
  for (const RunSpec* r : todo)
    if (!is_cached(paths, *r))
      outcome.failures.push_back({r, resumed.count(r) > 0, last_line(run_log_path(paths, *r))});
  return outcome;
}

// The Slurm array, and a second one for the runs whose resume failed, from the start (as the
// local runner does).
void run_all_on_slurm(const std::vector<const RunSpec*>& todo, const PlanPaths& paths, const RunnerOptions& options) {
  std::set<const RunSpec*> afresh;
  SlurmOutcome outcome = run_on_slurm(todo, paths, options, afresh);
  std::vector<SlurmFailure>& failures = outcome.failures;
  std::vector<const RunSpec*> again;
  for (const SlurmFailure& f : failures)
    if (f.resumed) {
      report_rerun_from_start(*f.run, f.why);
      again.push_back(f.run);
      afresh.insert(f.run);
    }
  if (!again.empty()) {
    const SlurmOutcome rest = run_on_slurm(again, paths, options, afresh);
    std::erase_if(failures, [](const SlurmFailure& f) { return f.resumed; });
    failures.insert(failures.end(), rest.failures.begin(), rest.failures.end());
    if (failures.empty()) return;  // the first array's failures were all resumes, now run
    if (rest.sbatch_status != 0) outcome.sbatch_status = rest.sbatch_status;
  }
  if (failures.empty() && outcome.sbatch_status == 0) return;
  std::string m = "Slurm runs failed (sbatch status " + std::to_string(outcome.sbatch_status) + ")" +
                  (failures.empty() ? " though every run file is there" : ":");
  for (const SlurmFailure& f : failures) m += "\n  " + f.run->label + ": " + f.why;
  throw PlanError(m);
}

}  // namespace

bool is_cached(const PlanPaths& paths, const RunSpec& run) { return fs::exists(run_file_path(paths, run)); }

namespace {

// The in-situ measures of a comma list, each once.
std::set<std::string> measure_set(const std::string& list) {
  std::set<std::string> out;
  std::stringstream in(list);
  for (std::string m; std::getline(in, m, ',');)
    if (!m.empty()) out.insert(m);
  return out;
}

// "<size> <modification time>" of a file: what its verification stamp records.
std::string size_and_time(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto time = fs::last_write_time(path, ec).time_since_epoch().count();
  return std::to_string(size) + " " + std::to_string(time);
}

// Reads the whole run file through its checksums, once: a stamp beside it records the size and
// time of the file that passed, and a file changed since is read again.
std::string checked_damage(const std::string& path) {
  const std::string stamp = verified_stamp_path(path);
  std::ifstream in(stamp);
  std::string recorded;
  if (in && std::getline(in, recorded) && recorded == size_and_time(path)) return "";
  const std::string why = analysis::run_file_damage(path);
  if (why.empty()) write_atomically(stamp, size_and_time(path) + "\n");
  return why;
}

}  // namespace

std::string verified_stamp_path(const std::string& run_file) { return run_file + ".verified"; }

std::string stale_reason(const PlanPaths& paths, const RunSpec& run, const std::string& insitu_measures) {
  const std::string path = run_file_path(paths, run);
  if (!fs::exists(path)) return "";
  try {
    const analysis::RunFile f(path);
    if (!f.complete()) return "the run is not complete (parameters/complete is not 1)";
    if (f.model_version() != GRANSEG_MODEL_VERSION)
      return "made by model version " + std::to_string(f.model_version()) + ", not this program's " +
             std::to_string(GRANSEG_MODEL_VERSION);
    if (scene_settings(f.scene_text()) != scene_settings(run.resolved_scene))
      return "its stored scene is not the one of " + run.label + " (another scene or seed)";
    const std::set<std::string> has = measure_set(f.insitu_measures());
    for (const std::string& m : measure_set(insitu_measures))
      if (!has.count(m))
        return "it was run without the in-situ measure " + m + " the figures need (--measure " + insitu_measures +
               "; it has '" + f.insitu_measures() + "')";
  } catch (const std::exception& e) { return std::string("it cannot be read as a run file (") + e.what() + ")"; }
  return checked_damage(path);
}

int run_missing(const std::vector<const RunSpec*>& runs, const PlanPaths& paths, const RunnerOptions& options) {
  fs::create_directories(paths.cache_dir);
  std::vector<const RunSpec*> todo;
  std::set<std::string> seen;
  for (const RunSpec* r : runs) {
    if (!seen.insert(r->hash).second) continue;
    if (const std::string why = stale_reason(paths, *r, options.insitu_measures); !why.empty()) {
      const std::string file = run_file_path(paths, *r);
      std::fprintf(stderr, "granseg-figure: warning: %s: %s; moved to %s.stale, running %s again\n", file.c_str(),
                   why.c_str(), file.c_str(), r->label.c_str());
      // Another make on this cache may have moved it first: then it is gone, as wanted.
      std::error_code ec;
      fs::rename(file, file + ".stale", ec);
      if (ec && fs::exists(file)) throw PlanError("cannot move " + file + " aside: " + ec.message());
      fs::remove(verified_stamp_path(file), ec);
    }
    if (!is_cached(paths, *r)) todo.push_back(r);
  }
  const std::size_t total = todo.size(), cached = seen.size() - todo.size();
  if (total == 0) {
    std::fprintf(stderr, "granseg-figure: all %zu runs cached in %s\n", cached, paths.cache_dir.c_str());
    return 0;
  }
  double estimate = 0;
  std::vector<double> costs;
  for (const RunSpec* r : todo) estimate += r->cost, costs.push_back(r->cost);
  std::fprintf(stderr,
               "granseg-figure: %zu runs to simulate (%zu cached), %d at a time: about %s, %.0f min wall "
               "(the cost model of docs/performance.md)\n",
               total, cached, options.jobs, core_time_text(estimate).c_str(),
               estimated_wall_seconds(costs, options.jobs) / 60);
  // Dearest first, so that the last run to finish is a short one and no job slot idles long.
  std::stable_sort(todo.begin(), todo.end(), [](const RunSpec* a, const RunSpec* b) { return a->cost > b->cost; });
  for (const RunSpec* r : todo) write_atomically(run_scene_path(paths, *r), r->scene_text);
  if (options.launcher == "slurm") {
    run_all_on_slurm(todo, paths, options);
    return static_cast<int>(total);
  }
  std::map<pid_t, Running> running;
  std::size_t next = 0, done = 0;
  std::vector<std::string> failures;
  // Runs another granseg-figure on this cache was found simulating (its granseg held the run's
  // lock): each is taken from the cache when that one has finished it, or run here from its
  // checkpoint if that one stopped first.
  std::vector<const RunSpec*> elsewhere;
  // Runs whose resume failed (a .part torn by a kill during its own write, say): each is run
  // once more from the start, which costs time but never a make that fails until someone
  // deletes the .part by hand.
  std::set<const RunSpec*> afresh;
  auto finished_elsewhere = [&](const RunSpec* r) {
    std::fprintf(stderr, "granseg-figure: [%zu/%zu] finished %s (by another granseg-figure)\n", ++done, total,
                 r->label.c_str());
  };
  auto last_report = Clock::now();
  double left = 0, estimated_done = 0, measured_done = 0;  // core-s of the cost model; wall s measured
  for (const RunSpec* r : todo) left += r->cost;
  while (next < todo.size() || !running.empty() || !elsewhere.empty()) {
    for (auto it = elsewhere.begin(); it != elsewhere.end();) {
      const RunSpec* r = *it;
      if (is_cached(paths, *r)) {
        finished_elsewhere(r);
      } else if (!RunLock::held_elsewhere(run_file_path(paths, *r))) {
        todo.push_back(r);  // that one stopped: this one goes on with it
      } else {
        ++it;
        continue;
      }
      it = elsewhere.erase(it);
    }
    while (next < todo.size() && static_cast<int>(running.size()) < options.jobs) {
      const RunSpec* r = todo[next++];
      const std::string log = run_log_path(paths, *r);
      const std::vector<std::string> argv = run_command(*r, paths, options, afresh.count(r) > 0);
      const bool resumed = argv.back() == "--resume";
      std::fprintf(stderr, "granseg-figure: [%zu/%zu] started  %s (%s%s)\n", std::min(next, total), total,
                   r->label.c_str(), r->hash.c_str(), resumed ? ", resuming" : "");
      running[spawn(argv, log)] = {r, Clock::now(), resumed};
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const Running done_run = running[pid];
      running.erase(pid);
      const bool succeeded = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (WIFEXITED(status) && WEXITSTATUS(status) == RunLock::kBusyExitCode) {
        std::fprintf(stderr, "granseg-figure: %s is being simulated by another granseg-figure; waiting for it\n",
                     done_run.run->label.c_str());
        elsewhere.push_back(done_run.run);
        continue;
      }
      // A failure may be a late view of the same: told to resume a .part that another
      // granseg-figure's granseg finished just before this one's started.
      if (!succeeded && is_cached(paths, *done_run.run)) {
        finished_elsewhere(done_run.run);
        continue;
      }
      if (!succeeded && done_run.resumed && afresh.insert(done_run.run).second) {
        report_rerun_from_start(*done_run.run, last_line(run_log_path(paths, *done_run.run)));
        todo.push_back(done_run.run);
        continue;
      }
      ++done;
      const double wall = seconds_since(done_run.start);
      if (succeeded) {
        // What is left, by the cost model scaled by how the finished runs compare with it.
        estimated_done += done_run.run->cost;
        measured_done += wall;
        left -= done_run.run->cost;
        const double scale = estimated_done > 0 ? measured_done / estimated_done : 1.0;
        const double eta = std::max(0.0, left) * scale / options.jobs;
        std::fprintf(stderr, "granseg-figure: [%zu/%zu] finished %s in %.1f s wall; about %.0f min left\n", done, total,
                     done_run.run->label.c_str(), wall, eta / 60);
      } else {
        const std::string log = run_log_path(paths, *done_run.run);
        std::fprintf(stderr, "granseg-figure: [%zu/%zu] FAILED   %s after %.1f s: %s (log %s)\n", done, total,
                     done_run.run->label.c_str(), wall, last_line(log).c_str(), log.c_str());
        failures.push_back(done_run.run->label + ": " + last_line(log) + " (log " + log + ")");
      }
      continue;
    }
    if (seconds_since(last_report) > 15) {
      for (const auto& [p, r] : running)
        std::fprintf(stderr, "granseg-figure:   %s: %s\n", r.run->label.c_str(),
                     last_line(run_log_path(paths, *r.run)).c_str());
      last_report = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!failures.empty()) {
    std::string m = std::to_string(failures.size()) + " run(s) failed:";
    for (const auto& f : failures) m += "\n  " + f;
    throw PlanError(m);
  }
  return static_cast<int>(total);
}

}  // namespace granseg::figures
