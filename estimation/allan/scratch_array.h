// An uninitialised array for the Allan covariance's lag tables (the second differences V_M of
// allan_covariance.cc: 16 bytes a lag, 12.6 MB for the largest τ of a 10^6-sample series), every
// entry written before it is read. std::vector would zero it first (a memset of the whole
// table), and a fresh table is first touched page by page: on the virtual machines the
// benchmarks run on, a 4 KiB page fault costs ~8 µs, so 30 MB of tables took ~60 ms, more than
// the sums over them. Large tables are aligned to 2 MiB and advised to transparent huge pages
// (estimation/huge_pages.h), which made the first touch of 30 MB ~10× cheaper there (6.6 ms
// instead of 61 ms).
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#include "estimation/huge_pages.h"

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
    // Huge-page alignment only where AdviseHugePages acts (≥ 4 MiB): the many small tables of a
    // campaign's short flights stay ordinary heap blocks.
    const std::size_t alignment = size * sizeof(T) >= 2 * kHugePage ? kHugePage : kLine;
    const std::size_t bytes = (size * sizeof(T) + alignment - 1) / alignment * alignment;
    data_ = static_cast<T*>(std::aligned_alloc(alignment, bytes));
    if (data_ == nullptr) throw std::bad_alloc();
    AdviseHugePages(data_, bytes);  // the whole range: it starts on a huge page
    capacity_ = size;
  }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;  // one x86-64 huge page
  static constexpr std::size_t kLine = 64;
  T* data_ = nullptr;
  std::size_t capacity_ = 0;
};

}  // namespace vodoe::estimation
