// The worker pool outside the Concurrency suite (which ThreadSanitizer runs).
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>

#include <gtest/gtest.h>

#include "base/parallel_for.h"

namespace incal {
namespace {

// A child forked while the pool exists (Python's multiprocessing does) has
// none of its helpers and runs on threads of its own. Not a Concurrency
// test: ThreadSanitizer does not allow threads after a fork.
TEST(WorkerPool, ParallelForWorksInAForkedChild) {
#if defined(__SANITIZE_ADDRESS__)
  // GCC 12's AddressSanitizer allocator does not take its locks around
  // fork(): a child may inherit one held and hang in its first thread's
  // start-up (seen 2 runs in 20), whatever this code does. glibc's malloc
  // is fork-safe, so the plain build is the one that tests this.
  GTEST_SKIP() << "the AddressSanitizer runtime's allocator is not fork-safe";
#endif
  std::atomic<int> before{0};
  ParallelFor(2, 64, [&](size_t, int) { ++before; });
  ASSERT_EQ(before, 64);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::atomic<int> n{0};
    ParallelFor(2, 1000, [&](size_t, int) { ++n; });
    ::_exit(n == 1000 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
}

}  // namespace
}  // namespace incal
