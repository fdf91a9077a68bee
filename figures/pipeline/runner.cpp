#include "runner.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <fcntl.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

namespace granseg::figures {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  const RunSpec* run;
  Clock::time_point start;
};

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) if (!line.empty()) last = line;
  return last;
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) { dup2(fd, 1); dup2(fd, 2); close(fd); }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execv(args[0], args.data());
  std::perror("granseg-figure: cannot start granseg");
  _exit(127);
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

bool is_cached(const PlanPaths& paths, const RunSpec& run) { return fs::exists(run_file_path(paths, run)); }

int run_missing(const std::vector<const RunSpec*>& runs, const PlanPaths& paths, const RunnerOptions& options) {
  fs::create_directories(paths.cache_dir);
  std::vector<const RunSpec*> todo;
  std::set<std::string> seen;
  for (const RunSpec* r : runs) {
    if (!seen.insert(r->hash).second || is_cached(paths, *r)) continue;
    todo.push_back(r);
  }
  const std::size_t total = todo.size(), cached = seen.size() - todo.size();
  if (total == 0) {
    std::fprintf(stderr, "granseg-figure: all %zu runs cached in %s\n", cached, paths.cache_dir.c_str());
    return 0;
  }
  std::fprintf(stderr, "granseg-figure: %zu runs to simulate (%zu cached), %d at a time\n", total, cached, options.jobs);
  std::map<pid_t, Running> running;
  std::size_t next = 0, done = 0;
  std::vector<std::string> failures;
  auto last_report = Clock::now();
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < options.jobs) {
      const RunSpec* r = todo[next++];
      const std::string scene = run_scene_path(paths, *r), out = run_file_path(paths, *r), log = run_log_path(paths, *r);
      { std::ofstream f(scene); f << r->scene_text; }
      std::vector<std::string> argv = {options.granseg, "run", scene, "-o", out};
      if (!options.insitu_measures.empty()) { argv.push_back("--measure"); argv.push_back(options.insitu_measures); }
      // A .part left by a killed run is continued where its last checkpoint stopped.
      if (fs::exists(out + ".part")) argv.push_back("--resume");
      std::fprintf(stderr, "granseg-figure: [%zu/%zu] started  %s (%s%s)\n", next, total, r->label.c_str(),
                   r->hash.c_str(), fs::exists(out + ".part") ? ", resuming" : "");
      running[spawn(argv, log)] = {r, Clock::now()};
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const Running done_run = running[pid];
      running.erase(pid);
      ++done;
      const double wall = seconds_since(done_run.start);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        std::fprintf(stderr, "granseg-figure: [%zu/%zu] finished %s in %.1f s wall\n", done, total,
                     done_run.run->label.c_str(), wall);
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
        std::fprintf(stderr, "granseg-figure:   %s: %s\n", r.run->label.c_str(), last_line(run_log_path(paths, *r.run)).c_str());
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
