// SPDX-License-Identifier: MIT
// libjb_write_stall.so: an LD_PRELOAD library that stops a process in the middle of a write, so
// that a test can kill it there (tests/bench/cli/atomic_write_test.cc,
// tests/python/test_atomic_writes.py) or signal it there (tests/bench/harness/interrupt_test.cc).
//
// It interposes write() and writev(). A write to a regular file whose path starts with
// $JB_STALL_PATH (a folder with its trailing '/', or a file), once $JB_STALL_LINES newlines
// (default 0) have been written to such files, is stalled: the first half of its bytes is
// written, $JB_STALL_MARKER is created (atomically, holding "PID TID" of the stalled thread), and
// the thread waits until a signal is handled in it; SIGKILL ends it there. After a
// handled signal (sent to that thread with tgkill: a signal to the process may be handled by
// another thread) the rest of the bytes is written and the process goes on; only the first such
// write stalls. Without JB_STALL_PATH nothing changes. The thread blocks every signal before it
// creates the marker and waits in sigsuspend with its old mask: a signal sent as soon as the
// marker appears stays pending until the wait begins, instead of being handled before a pause()
// that would then wait for ever (a test hung so in CI).
//
// Whatever strategy the writer uses, the kill lands in the middle of its first write into the
// folder: a writer that writes its destination in place leaves it cut there, one that writes a
// temporary file and renames it leaves the destination as it was.
#include <dlfcn.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using WriteFn = ssize_t (*)(int, const void*, size_t);
using WritevFn = ssize_t (*)(int, const struct iovec*, int);

WriteFn RealWrite() {
  static const WriteFn f = reinterpret_cast<WriteFn>(dlsym(RTLD_NEXT, "write"));
  return f;
}
WritevFn RealWritev() {
  static const WritevFn f = reinterpret_cast<WritevFn>(dlsym(RTLD_NEXT, "writev"));
  return f;
}

std::atomic<bool> g_stalled{false};
std::atomic<long> g_newlines{0};

bool Matches(int fd) {
  const char* prefix = std::getenv("JB_STALL_PATH");
  if (prefix == nullptr || *prefix == '\0' || g_stalled.load()) return false;
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return false;
  char link[64], path[PATH_MAX];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  return std::strncmp(path, prefix, std::strlen(prefix)) == 0;
}

long Threshold() {
  const char* s = std::getenv("JB_STALL_LINES");
  return s ? std::atol(s) : 0;
}

// Writes all of [p, p + n) with the real write(); false on an error.
bool WriteAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = RealWrite()(fd, p, n);
    if (k < 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

void CreateMarker() {
  const char* marker = std::getenv("JB_STALL_MARKER");
  if (marker == nullptr || *marker == '\0') return;
  char tmp[PATH_MAX], text[48];
  std::snprintf(tmp, sizeof tmp, "%s.%d", marker, static_cast<int>(getpid()));
  const int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  const int len = std::snprintf(text, sizeof text, "%d %ld\n", static_cast<int>(getpid()),
                                static_cast<long>(syscall(SYS_gettid)));
  WriteAll(fd, text, static_cast<size_t>(len));
  close(fd);
  rename(tmp, marker);
}

// A write of n bytes to a matching fd: stalls it when due, else writes and counts newlines.
ssize_t Write(int fd, const char* buf, size_t n) {
  bool expected = false;
  if (g_newlines.load() >= Threshold() && g_stalled.compare_exchange_strong(expected, true)) {
    const size_t half = n / 2;
    if (!WriteAll(fd, buf, half)) return -1;
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    CreateMarker();
    sigsuspend(&old);  // until a signal is handled (SIGKILL: never returns)
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    if (!WriteAll(fd, buf + half, n - half)) return -1;
    return static_cast<ssize_t>(n);
  }
  const ssize_t k = RealWrite()(fd, buf, n);
  if (k > 0) {
    long lines = 0;
    for (ssize_t i = 0; i < k; ++i) lines += buf[i] == '\n';
    g_newlines += lines;
  }
  return k;
}

}  // namespace

extern "C" ssize_t write(int fd, const void* buf, size_t n) {
  if (!Matches(fd)) return RealWrite()(fd, buf, n);
  return Write(fd, static_cast<const char*>(buf), n);
}

extern "C" ssize_t writev(int fd, const struct iovec* iov, int count) {
  if (!Matches(fd)) return RealWritev()(fd, iov, count);
  // One write per buffer: the stall then lands inside the first of them that is due.
  ssize_t total = 0;
  for (int i = 0; i < count; ++i) {
    if (iov[i].iov_len == 0) continue;
    const ssize_t k = Write(fd, static_cast<const char*>(iov[i].iov_base), iov[i].iov_len);
    if (k < 0) return total > 0 ? total : -1;
    total += k;
    if (static_cast<size_t>(k) < iov[i].iov_len) break;
  }
  return total;
}
