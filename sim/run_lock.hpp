// Which process writes a run file. `granseg run -o FILE` holds an exclusive lock (flock) on
// FILE.lock from before it touches FILE.part until FILE is complete, or the run has failed, so
// that two runs to one file (two `make` of figures that share a run, say) cannot write the same
// .part; the second stops with kBusyExitCode. The holder removes FILE.lock before letting go,
// and whoever takes it checks that the file it locked is still the one at that path, so a lock
// on a removed file never counts. POSIX only; on NFS Linux maps flock to byte-range locks, which
// the server keeps across machines.
#pragma once
#include <string>

namespace granseg {

class RunLock {
 public:
  // EX_TEMPFAIL of sysexits.h: another granseg is writing the file; try again later.
  static constexpr int kBusyExitCode = 75;
  static std::string lock_path(const std::string& run_path) { return run_path + ".lock"; }
  // kUnsupported: the file system keeps no locks (an NFS mount with nolock, say); the run may go
  // on unguarded.
  enum class Outcome { kHeld, kBusy, kUnsupported };
  // Takes the lock of run_path, unless another process holds it.
  Outcome try_acquire(const std::string& run_path);
  // Whether another process holds run_path's lock now (taking and releasing it if free).
  static bool held_elsewhere(const std::string& run_path);
  RunLock() = default;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  ~RunLock() { release(); }
  void release();

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace granseg
