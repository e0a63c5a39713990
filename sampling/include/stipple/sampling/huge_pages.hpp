#pragma once
// Transparent huge pages on Linux, in one place: the sampler's large arrays
// (sampling/src/huge_page_allocator.hpp), the program's heap (app/memory_policy.cpp) and the
// renderer's page buffers ask for them through this. With 4 KiB pages, first touching memory
// costs a page fault per page (microseconds each in a virtual machine) and random reads miss
// the TLB; a 2 MiB page takes one fault and one TLB entry.

#include <cstddef>

namespace stipple {

/// The size of a huge page as these functions assume it (x86-64 Linux: 2 MiB).
inline constexpr std::size_t huge_page_bytes = std::size_t(2) << 20;

/// Asks Linux to back the whole huge pages inside [p, p + bytes) with huge pages: the range is
/// rounded inwards to multiples of huge_page_bytes, so memory outside it is never advised.
/// Advice only (madvise MADV_HUGEPAGE): the kernel may ignore it, nothing else changes, and
/// elsewhere it does nothing. Pages already touched stay small until the kernel merges them,
/// so advise memory before first writing to it.
void advise_huge_pages(void* p, std::size_t bytes);

}  // namespace stipple
