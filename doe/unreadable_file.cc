#include "doe/unreadable_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>

namespace vodoe::doe {

std::string WhyUnreadable(const std::string& path) {
  // O_NONBLOCK: a FIFO given as an input must not block this check (the reader opens it again).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int error = errno;
    switch (error) {
      case EACCES:
      case EPERM: return "permission denied";
      case ENOENT: return path.empty() ? "the path is empty" : "it does not exist";
      case ENOTDIR: return "a part of the path is not a directory";
      case ELOOP: return "its symbolic links form a loop";
      case ENAMETOOLONG: return "the path is too long";
      default: {
        std::string text = std::strerror(error);
        if (!text.empty()) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
        return text;
      }
    }
  }
  struct stat st {};
  const bool directory = ::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode);
  ::close(fd);
  return directory ? "it is a directory" : "";
}

}  // namespace vodoe::doe
