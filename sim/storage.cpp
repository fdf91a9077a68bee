#include "sim/storage.hpp"

#include <sys/resource.h>
#include <sys/statvfs.h>

#include <cstdio>
#include <filesystem>

namespace granseg {
namespace {
std::string megabytes(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g MB", bytes / 1e6);
  return b;
}
}  // namespace

void ensure_room(const std::string& file, std::uintmax_t bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::uintmax_t size = fs::exists(file, ec) ? fs::file_size(file, ec) : 0;
  rlimit limit{};
  if (getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY && size + bytes > limit.rlim_cur)
    throw StorageError(file + ": the file-size limit (ulimit -f) of " + megabytes(static_cast<double>(limit.rlim_cur)) +
                       " would be passed (the file has " + megabytes(static_cast<double>(size)) +
                       ", the next write needs up to " + megabytes(static_cast<double>(bytes)) + ")");
  const fs::path directory = fs::absolute(fs::path(file), ec).parent_path();
  struct statvfs fsys {};
  if (statvfs(directory.c_str(), &fsys) == 0) {
    const double free = static_cast<double>(fsys.f_bavail) * static_cast<double>(fsys.f_frsize);
    if (free < static_cast<double>(bytes))
      throw StorageError(file + ": no space left on " + directory.string() + " (" + megabytes(free) +
                         " free, the next write needs up to " + megabytes(static_cast<double>(bytes)) + ")");
  }
}

}  // namespace granseg
