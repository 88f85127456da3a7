// Transparent huge pages for the few large buffers of a long-series analysis (the column of a
// 10^6-row CSV, the cumulative sum of the lag-1 noise identification): asked for before a fresh
// buffer is first touched, an 8 MB buffer costs 4 page faults instead of 2 048. In this
// workplace's VMs a fault costs ~8 µs, so the faults were a third of `vodoe allan`'s time on
// 10^6 samples (bench/RESULTS.md). Debian's kernels default to THP "madvise", i.e. only for
// memory advised like this.
//
//   std::vector<double> v;
//   v.reserve(rows);
//   AdviseHugePages(v.data(), rows * sizeof(double));   // before v is filled
//
// Only the 2 MiB-aligned part of the range is advised; below 4 MiB, or where the kernel has no
// THP, nothing happens. It never changes a value, only how the memory is mapped.
#pragma once

#include <cstddef>
#include <cstdint>

#include <sys/mman.h>

namespace vodoe::estimation {

inline void AdviseHugePages(const void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  if (data == nullptr || bytes < 2 * kHugePage) return;
  const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (first + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t end = (first + bytes) & ~(kHugePage - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice: failure is harmless
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace vodoe::estimation
