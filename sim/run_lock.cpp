#include "sim/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace granseg {

RunLock::Outcome RunLock::try_acquire(const std::string& run_path) {
  release();
  const std::string path = lock_path(run_path);
  for (;;) {
    const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      close(fd);
      if (error == EWOULDBLOCK) return Outcome::kBusy;
      if (error == ENOLCK || error == EOPNOTSUPP || error == ENOSYS) return Outcome::kUnsupported;
      throw std::runtime_error("cannot lock " + path + ": " + std::strerror(error));
    }
    // The holder before may have removed the file between our open and our lock: then the lock
    // is on a file no one else will see, and the path is tried again.
    struct stat held {
    }, at_path{};
    if (fstat(fd, &held) == 0 && stat(path.c_str(), &at_path) == 0 && held.st_dev == at_path.st_dev &&
        held.st_ino == at_path.st_ino) {
      fd_ = fd;
      path_ = path;
      return Outcome::kHeld;
    }
    close(fd);
  }
}

bool RunLock::held_elsewhere(const std::string& run_path) {
  const int fd = open(lock_path(run_path).c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;  // no lock file: no holder
  const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  close(fd);  // lets go of it if it was taken here
  return held;
}

void RunLock::release() {
  if (fd_ < 0) return;
  unlink(path_.c_str());  // before letting go: a newcomer then makes a file of its own
  close(fd_);
  fd_ = -1;
}

}  // namespace granseg
