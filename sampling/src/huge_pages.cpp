#include "stipple/sampling/huge_pages.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace stipple {

void advise_huge_pages(void* p, std::size_t bytes) {
#if defined(__linux__)
  constexpr std::uintptr_t page = huge_page_bytes;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) / page * page;
  if (end > begin) {
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice: may be ignored
  }
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace stipple
