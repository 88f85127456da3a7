// RunDirectoryLock (results/run_directory_lock.h): a second holder is refused naming the first
// one's PID and command, the lock is released with its owner (and a left-behind file does not
// block), different stems of one directory lock independently, a missing directory is an error
// naming the path, and a child process started while the lock is held does not inherit it.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "results/run_directory_lock.h"

namespace vodoe::results {
namespace {

std::string TempDir(const std::string& name) {
  const std::string dir = std::string(VODOE_BUILD_DIR) + "/test-scratch/" + name + "-" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string ErrorOf(const std::string& dir, const std::string& name) {
  try {
    RunDirectoryLock::Acquire(dir, name, "second");
  } catch (const RunDirectoryLockError& e) {
    return e.what();
  }
  return "";
}

TEST(RunDirectoryLock, SecondHolderIsRefusedNamingTheFirst) {
  const std::string dir = TempDir("lock_second");
  {
    const RunDirectoryLock first = RunDirectoryLock::Acquire(dir, "results", "vodoe run --resume");
    EXPECT_EQ(first.path(), dir + "/results.lock");
    EXPECT_EQ(ErrorOf(dir, "results"), "'" + dir + "' is in use by process " + std::to_string(::getpid()) +
                                            " (vodoe run --resume), which holds the lock '" + dir +
                                            "/results.lock'; wait for it to end, or choose another output directory.");
    EXPECT_EQ(ErrorOf(dir, "results.shard-1-of-2"), "");  // another stem
  }
  // Released with its owner, which removes the file; a file left by a holder that died (kill -9)
  // does not block.
  EXPECT_FALSE(std::filesystem::exists(dir + "/results.lock"));
  EXPECT_EQ(ErrorOf(dir, "results"), "");
  { std::ofstream(dir + "/results.lock") << "999999 vodoe run\n"; }
  EXPECT_EQ(ErrorOf(dir, "results"), "");
}

TEST(RunDirectoryLock, MovedLockIsHeldOnce) {
  const std::string dir = TempDir("lock_move");
  std::optional<RunDirectoryLock> outer;
  {
    RunDirectoryLock inner = RunDirectoryLock::Acquire(dir, "results", "x");
    outer.emplace(std::move(inner));
  }
  EXPECT_NE(ErrorOf(dir, "results"), "");
  outer.reset();
  EXPECT_EQ(ErrorOf(dir, "results"), "");
}

TEST(RunDirectoryLock, LockOfAKilledProcessDoesNotBlock) {
  const std::string dir = TempDir("lock_killed");
  // The child writes one byte once it holds the lock and has written its line. (Polling for a
  // refusal was flaky under load: Acquire takes the flock, then writes the holder, and a poll
  // could come between the two, or take the lock before the child did.)
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(ready[0]);
    try {
      const RunDirectoryLock held = RunDirectoryLock::Acquire(dir, "results", "child");
      const char byte = 1;
      if (::write(ready[1], &byte, 1) != 1) ::_exit(1);
      ::pause();  // until killed
    } catch (...) {
    }
    ::_exit(1);
  }
  ::close(ready[1]);
  char byte = 0;
  const bool held = ::read(ready[0], &byte, 1) == 1;
  ::close(ready[0]);
  const std::string refusal = held ? ErrorOf(dir, "results") : "";
  // kill -9 before any check: a failed check must not leave the child paused, holding ctest's
  // output pipe open (ctest, and CI with it, would wait for it).
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  ASSERT_TRUE(held) << "the child could not take the lock";
  ASSERT_NE(refusal.find("process " + std::to_string(child) + " (child)"), std::string::npos) << refusal;
  EXPECT_EQ(ErrorOf(dir, "results"), "");
}

TEST(RunDirectoryLock, ChildProcessesDoNotInheritTheLock) {
  const std::string dir = TempDir("lock_cloexec");
  std::optional<RunDirectoryLock> held(RunDirectoryLock::Acquire(dir, "results", "parent"));
  // A child that outlives the lock's release, as gnuplot drawing the report might.
  ASSERT_EQ(std::system("sleep 2 & exit 0"), 0);
  held.reset();
  EXPECT_EQ(ErrorOf(dir, "results"), "");
}

TEST(RunDirectoryLock, MissingDirectoryIsAnErrorNamingThePath) {
  const std::string dir = TempDir("lock_missing") + "/nope";
  EXPECT_NE(ErrorOf(dir, "results").find("Cannot create the lock file '" + dir + "/results.lock' (No such file or directory)"),
            std::string::npos);
}

}  // namespace
}  // namespace vodoe::results
