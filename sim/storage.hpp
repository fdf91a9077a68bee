// Room on the disk for what a run is about to write. HDF5 has no transactions: a write that
// fails half-way (ENOSPC, or EFBIG past `ulimit -f`) can leave a run's .part unreadable, and the
// run lost. The writer asks first, with a margin, and stops cleanly while everything written is
// still whole; the run then resumes from its last checkpoint once there is room.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace granseg {

struct StorageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws StorageError naming `file` and the cause when writing `bytes` more to it would pass the
// free space of its file system or the process's file-size limit (RLIMIT_FSIZE).
void ensure_room(const std::string& file, std::uintmax_t bytes);

}  // namespace granseg
