#include "results/hdf5_file_image.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace vodoe::results {

hid_t CreateInMemoryHdf5() {
  // HDF5's earliest file format: with the metadata-checksummed formats of 1.8 and 1.10 the image
  // that H5Fget_file_image gives fails its own superblock checksum when opened (HDF5 1.10.8), so
  // only the datasets carry checksums here (results/hdf5_checksum.h).
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return fapl;
  hid_t file = -1;
  if (H5Pset_fapl_core(fapl, std::size_t{4} << 20, /*backing_store=*/0) >= 0) {
    // The name only identifies the image among the open files: unique per process and call.
    static std::atomic<unsigned long> counter{0};
    const std::string name = "vodoe-image-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    file = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  }
  H5Pclose(fapl);
  return file;
}

std::string WriteHdf5Image(hid_t file, const std::string& path) {
  if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) return "HDF5 could not complete the file in memory";
  const ssize_t size = H5Fget_file_image(file, nullptr, 0);
  if (size < 0) return "HDF5 could not give the file's image";
  std::vector<char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file, image.data(), image.size()) != size) return "HDF5 could not give the file's image";

  // Created afresh, never through a link: a symbolic link planted at `path` would otherwise have
  // its target overwritten (the caller removes a partial file left by a killed run first).
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int error = errno;
    if (error == EEXIST || error == ELOOP) return "it exists (a symbolic link?); vodoe creates it afresh";
    return std::strerror(error);
  }
  std::size_t done = 0;
  while (done < image.size()) {
    const ssize_t n = ::write(fd, image.data() + done, image.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      return std::strerror(error);
    }
    done += static_cast<std::size_t>(n);
  }
  // Space on some file systems (NFS, delayed allocation) is only claimed at fsync or close.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int error = errno;
    ::close(fd);
    return std::strerror(error);
  }
  if (::close(fd) != 0) return std::strerror(errno);
  return {};
}

}  // namespace vodoe::results
