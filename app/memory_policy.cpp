#include "memory_policy.hpp"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define STIPPLE_GLIBC_HEAP 1
#include <malloc.h>
#include <unistd.h>
#endif

#include "stipple/sampling/huge_pages.hpp"

namespace stipple::app {

void use_fast_heap(unsigned long huge_bytes) {
#if defined(STIPPLE_GLIBC_HEAP)  // not under AddressSanitizer, whose allocator this is not
  // One arena: worker threads' blocks come from the heap advised below, not from arenas of
  // their own in 4 KiB pages.
  mallopt(M_ARENA_MAX, 1);
  // Large blocks from the heap as well (not mmap, whose pages are new and faulted in every
  // time), and freed memory kept there for the next stage instead of trimmed.
  if (!mallopt(M_MMAP_THRESHOLD, static_cast<int>(huge_bytes + (4 << 20)))) return;
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * huge_bytes + (64 << 20)));
  // The heap grows by huge_bytes now (address space only: untouched pages cost nothing), and
  // that range is advised for huge pages: one fault per 2 MiB touched. Freed, the block stays
  // in the heap for the allocations to come.
  mallopt(M_TOP_PAD, 0);
  void* block = std::malloc(huge_bytes);
  if (!block) return;
  // From the block to the heap's top (the break), which the growth may have rounded past it;
  // nothing when the block was mapped elsewhere after all.
  const auto from = reinterpret_cast<std::uintptr_t>(block);
  const auto top = reinterpret_cast<std::uintptr_t>(sbrk(0));
  if (top > from) advise_huge_pages(block, top - from);
  std::free(block);
  mallopt(M_TOP_PAD, 16 << 20);  // later growth, if any, in the usual pages
#else
  (void)huge_bytes;
#endif
}

}  // namespace stipple::app
