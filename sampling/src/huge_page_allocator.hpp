#pragma once
// An allocator for the sampler's large arrays that asks Linux for transparent huge pages
// (madvise) before the memory is first touched. The sampler reads these arrays at random
// (darts land anywhere), and with 4 KiB pages nearly every dart also misses the TLB; 2 MiB
// pages remove most of those misses (see stipple/sampling/huge_pages.hpp). Small arrays and
// other systems use plain new.

#include <cstddef>
#include <new>
#include <vector>

#include "stipple/sampling/huge_pages.hpp"

namespace stipple::detail {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t huge_page = huge_page_bytes;
  // From one huge page up (a smaller array holds no whole one): one fault per 2 MiB beats
  // 512 faults of 4 KiB (a fault costs microseconds in a virtual machine).
  static constexpr std::size_t threshold = huge_page;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= threshold) {
      // Aligned, so that the whole huge pages start at the array; the tail past the last
      // whole one stays in small pages (no rounding up: nothing is wasted).
      void* p = ::operator new(bytes, std::align_val_t{huge_page});
      advise_huge_pages(p, bytes);
      return static_cast<T*>(p);
    }
#endif
    return static_cast<T*>(::operator new(bytes));
  }

  void deallocate(T* p, std::size_t n) noexcept {
#if defined(__linux__)
    if (n * sizeof(T) >= threshold) {
      ::operator delete(p, std::align_val_t{huge_page});
      return;
    }
#endif
    ::operator delete(p);
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace stipple::detail
