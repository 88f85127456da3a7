// An uninitialised array for the Allan covariance's lag tables (K_S and its second differences:
// 16 bytes a lag, up to ~30 MB for a 10^6-sample series), every entry written
// before it is read. std::vector would zero it first (a memset of the whole table), and a fresh
// table is first touched page by page: on the virtual machines the benchmarks run on a 4 KiB page
// fault costs ~8 µs, so 30 MB of tables took ~60 ms, more than the sums over them. The storage is
// aligned to 2 MiB and advised MADV_HUGEPAGE (Linux transparent huge pages in "madvise" mode; a
// no-op where they are off), which makes the first touch ~10× cheaper.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vodoe::estimation {

template <typename T>
class ScratchArray {
 public:
  ScratchArray() = default;
  explicit ScratchArray(std::size_t size) { Reserve(size); }
  ScratchArray(const ScratchArray&) = delete;
  ScratchArray& operator=(const ScratchArray&) = delete;
  ~ScratchArray() { std::free(data_); }

  // At least `size` entries, contents unspecified (kept only when no reallocation is needed).
  void Reserve(std::size_t size) {
    if (size <= capacity_) return;
    std::free(data_);
    data_ = nullptr;
    capacity_ = 0;
    const std::size_t bytes = (size * sizeof(T) + kAlignment - 1) / kAlignment * kAlignment;
    data_ = static_cast<T*>(std::aligned_alloc(kAlignment, bytes));
    if (data_ == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (bytes >= kAlignment) madvise(data_, bytes, MADV_HUGEPAGE);  // advice only: failure is harmless
#endif
    capacity_ = size;
  }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  static constexpr std::size_t kAlignment = std::size_t{2} << 20;  // one x86-64 huge page
  T* data_ = nullptr;
  std::size_t capacity_ = 0;
};

using ScratchTable = ScratchArray<long double>;

}  // namespace vodoe::estimation
