/* Loaded with LD_PRELOAD by the durability tests: faults at chosen points of a job's writes,
 * chosen by SEATBENCH_FAULT:
 *   kill-before-record:N  SIGKILL at the N-th write to a runs.journal, before it is written
 *   stop-before-record:N  SIGSTOP there instead (the job holds its folder until killed)
 *   tear-record:N         the N-th write to a runs.journal writes half its bytes, then SIGKILL
 *   enospc-at-record:N    the N-th and every later write to a runs.journal fails with ENOSPC
 *   kill-at-file:NAME     SIGKILL at the first write to a file named NAME (e.g. report.html)
 * Every other write is libc's. */
#define _GNU_SOURCE /* NOLINT(bugprone-reserved-identifier): glibc feature macro */
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef ssize_t (*WriteFn)(int, const void*, size_t);

static int EndsWith(const char* text, const char* tail) {
  const size_t n = strlen(text), m = strlen(tail);
  return n >= m && strcmp(text + n - m, tail) == 0 && (n == m || text[n - m - 1] == '/');
}

ssize_t write(int fd, const void* buf, size_t count) {
  static WriteFn real = NULL;
  static int journal_writes = 0;
  if (real == NULL) real = (WriteFn)dlsym(RTLD_NEXT, "write");
  const char* fault = getenv("SEATBENCH_FAULT");
  if (fault == NULL || fd <= 2) return real(fd, buf, count);
  char link[64], path[PATH_MAX];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return real(fd, buf, count);
  path[n] = '\0';
  const char* arg = strchr(fault, ':');
  if (arg == NULL) return real(fd, buf, count);
  ++arg;
  if (strncmp(fault, "kill-at-file:", 13) == 0) {
    if (EndsWith(path, arg)) raise(SIGKILL);
    return real(fd, buf, count);
  }
  if (!EndsWith(path, "runs.journal")) return real(fd, buf, count);
  const int at = ++journal_writes, chosen = atoi(arg);
  if (strncmp(fault, "kill-before-record:", 19) == 0 && at == chosen) raise(SIGKILL);
  if (strncmp(fault, "stop-before-record:", 19) == 0 && at == chosen) raise(SIGSTOP);
  if (strncmp(fault, "tear-record:", 12) == 0 && at == chosen) {
    real(fd, buf, count / 2);
    raise(SIGKILL);
  }
  if (strncmp(fault, "enospc-at-record:", 17) == 0 && at >= chosen) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd, buf, count);
}
