/* Loaded with LD_PRELOAD by the user-data tests: renameat2 as on a file system without its
 * flags (NFS, CIFS, 9p), so that seatbench's plain-rename fallback is what runs. */
#define _GNU_SOURCE /* NOLINT(bugprone-reserved-identifier): glibc feature macro */
#include <errno.h>

int renameat2(int olddirfd, const char* oldpath, int newdirfd, const char* newpath, unsigned int flags) {
  (void)olddirfd;
  (void)oldpath;
  (void)newdirfd;
  (void)newpath;
  (void)flags;
  errno = EINVAL;
  return -1;
}
