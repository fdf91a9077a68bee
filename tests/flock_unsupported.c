/* LD_PRELOAD shim for the test `cli_run_without_locks`: flock fails as on a file system that keeps
   no locks (an NFS mount with nolock). */
#include <errno.h>

int flock(int fd, int operation) {
  (void)fd;
  (void)operation;
  errno = ENOLCK;
  return -1;
}
