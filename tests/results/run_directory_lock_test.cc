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
  const pid_t child = ::fork();
  if (child == 0) {
    const RunDirectoryLock held = RunDirectoryLock::Acquire(dir, "results", "child");
    ::pause();  // until killed
    ::_exit(0);
  }
  // Wait until the child holds it, then kill -9.
  for (int i = 0; i < 500 && ErrorOf(dir, "results").empty(); ++i) ::usleep(10000);
  ASSERT_NE(ErrorOf(dir, "results").find("process " + std::to_string(child) + " (child)"), std::string::npos);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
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
