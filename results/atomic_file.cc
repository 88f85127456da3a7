#include "results/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace vodoe::results {
namespace {

std::string Reason(int error) { return std::strerror(error); }

}  // namespace

void RefuseSymbolicLink(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    throw std::runtime_error("'" + path + "' (" + what +
                             ") is a symbolic link; vodoe does not write through links there. Remove it, or choose "
                             "another output directory.");
  }
}

void PreparePartialPath(const std::string& partial) {
  struct stat st {};
  if (::lstat(partial.c_str(), &st) != 0) return;  // nothing there (or nothing we can see: the create will say)
  if (!S_ISREG(st.st_mode)) {
    throw std::runtime_error("'" + partial + "' is " +
                             (S_ISLNK(st.st_mode) ? std::string("a symbolic link") : std::string("not a regular file")) +
                             ", where vodoe writes a partial file before renaming it into place; remove it and run again.");
  }
  if (::unlink(partial.c_str()) != 0 && errno != ENOENT) {
    throw std::runtime_error("Cannot remove the partial file '" + partial + "' left by an earlier run (" + Reason(errno) +
                             ").");
  }
}

void WriteFileAtomically(const std::string& path, const std::string& text, const std::string& what) {
  const std::string partial = path + ".partial";
  PreparePartialPath(partial);
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int error = errno;
    throw std::runtime_error("Cannot write " + what + " to '" + path + "': creating '" + partial + "' failed (" +
                             Reason(error) + "); check that the directory exists and is writable.");
  }
  auto fail = [&](const std::string& step, int error) {
    ::close(fd);
    ::unlink(partial.c_str());
    throw std::runtime_error("Writing " + what + " to '" + path + "' failed: " + step + " '" + partial + "' (" +
                             Reason(error) + "); the earlier '" + path + "', if any, is unchanged.");
  };
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("writing", errno);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  // Space on some file systems (NFS, delayed allocation) is only claimed at fsync or close.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) fail("syncing", errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(partial.c_str());
    throw std::runtime_error("Writing " + what + " to '" + path + "' failed: closing '" + partial + "' (" +
                             Reason(error) + "); the earlier '" + path + "', if any, is unchanged.");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(partial.c_str());
    throw std::runtime_error("Cannot rename '" + partial + "' to '" + path + "' (" + Reason(error) + ").");
  }
}

}  // namespace vodoe::results
