#include "results/run_directory_lock.h"

#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace vodoe::results {
namespace {

// What the holder wrote into the lock file ("12345 vodoe run"), or "" when it cannot be read.
std::string ReadHolder(int fd) {
  char buffer[256];
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  if (n <= 0) return {};
  std::string text(buffer, static_cast<std::size_t>(n));
  const auto end = text.find('\n');
  if (end != std::string::npos) text.resize(end);
  return text;
}

}  // namespace

RunDirectoryLock RunDirectoryLock::Acquire(const std::string& directory, const std::string& name,
                                           const std::string& command) {
  const std::string path = (directory.empty() ? std::string(".") : directory) + "/" + name + ".lock";
  // O_NOFOLLOW: a symbolic link planted at the lock's name would otherwise have its target
  // truncated and overwritten with our PID line.
  //
  // The holder removes the file on release (below); a process that opened it just before, and
  // takes the flock just after, holds a lock on a file no longer at the path — it must open the
  // path again, or it and a process that creates the new file would both "hold" the lock.
  int fd = -1;
  for (int attempt = 0;; ++attempt) {
    fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      const int error = errno;
      if (error == ELOOP) {
        throw RunDirectoryLockError(
            "The lock file '" + path +
            "' is a symbolic link; vodoe does not follow links there. Remove it, or choose another "
            "output directory.");
      }
      throw RunDirectoryLockError("Cannot create the lock file '" + path + "' (" + std::strerror(error) + ").");
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = ReadHolder(fd);
      ::close(fd);
      if (error != EWOULDBLOCK) {
        throw RunDirectoryLockError("Cannot lock '" + path + "' (" + std::strerror(error) + ").");
      }
      const auto space = holder.find(' ');
      const std::string pid = holder.substr(0, space);
      const std::string what = space == std::string::npos ? std::string() : holder.substr(space + 1);
      throw RunDirectoryLockError("'" + directory + "' is in use by " +
                                  (pid.empty() ? std::string("another process") : "process " + pid) +
                                  (what.empty() ? std::string() : " (" + what + ")") + ", which holds the lock '" +
                                  path + "'; wait for it to end, or choose another output directory.");
    }
    struct stat held {}, at_path {};
    if (::fstat(fd, &held) == 0 && ::lstat(path.c_str(), &at_path) == 0 && held.st_dev == at_path.st_dev &&
        held.st_ino == at_path.st_ino) {
      break;
    }
    ::close(fd);
    if (attempt == 100) {
      throw RunDirectoryLockError("Cannot lock '" + path +
                                  "': it is removed and created again by other processes faster "
                                  "than it can be taken.");
    }
  }
  // Ours now: replace the previous holder's line (a process that has ended) with ours.
  const std::string line = std::to_string(::getpid()) + " " + command + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
    // The lock is held all the same; only the next process's message loses the PID.
  }
  return RunDirectoryLock(fd, path);
}

RunDirectoryLock::RunDirectoryLock(RunDirectoryLock&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

RunDirectoryLock::~RunDirectoryLock() {
  if (fd_ < 0) return;
  // Removed while still held, so that no lock file outlives a command that ended normally or
  // refused (issue 25); a process that opened it meanwhile sees it gone and opens the path again.
  ::unlink(path_.c_str());
  ::close(fd_);  // closing the last descriptor of the open file releases the flock
}

}  // namespace vodoe::results
