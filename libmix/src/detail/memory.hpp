#pragma once
// Large arrays on transparent huge pages. On the virtualised machines this project
// is timed on, the first touch of a 4 KiB page costs about 10 us, so a 16 MB column
// filled page by page spends 40 ms in page faults; with 2 MiB pages it is a handful
// of faults. The hint only marks the address range (MADV_HUGEPAGE, honoured when
// /sys/kernel/mm/transparent_hugepage/enabled is "madvise" or "always") and is
// harmless where huge pages are unavailable. Shared by the CSV reader and the
// statistics (a detail of libmix/src, not installed, in no module's layer).
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

namespace mix::detail {

// Marks the 2 MiB-aligned interior of [p, p + bytes) for huge pages; small ranges
// (under 4 MiB) are left alone.
inline void advise_huge_pages(const void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t huge = std::uintptr_t(1) << 21;
  if (bytes < 2 * huge) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t lo = (begin + huge - 1) & ~(huge - 1);
  const std::uintptr_t hi = (begin + bytes) & ~(huge - 1);
  if (hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

// v.reserve(n), with the new storage marked for huge pages before it is touched.
template <class T, class A>
void reserve_huge(std::vector<T, A>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  std::vector<T, A> w;
  w.reserve(n);
  advise_huge_pages(w.data(), w.capacity() * sizeof(T));
  w.insert(w.end(), std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  v.swap(w);
}

}  // namespace mix::detail
