#pragma once
// Counts the bytes the program holds through operator new, and the peak since a reset, so a
// benchmark can print the peak bytes per point of one call. Include in exactly one .cpp of a
// benchmark executable (it replaces the global operator new and delete, aligned ones too).

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace stipple::bench {

inline std::atomic<std::size_t> current_bytes{0};
inline std::atomic<std::size_t> peak_bytes{0};

/// Starts a measurement; returns the bytes held now (the baseline).
inline std::size_t reset_peak() {
  peak_bytes = current_bytes.load();
  return current_bytes.load();
}

}  // namespace stipple::bench

inline void* counted_allocate(std::size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (!p) throw std::bad_alloc();
  const std::size_t now = stipple::bench::current_bytes += malloc_usable_size(p);
  std::size_t peak = stipple::bench::peak_bytes.load();
  while (now > peak && !stipple::bench::peak_bytes.compare_exchange_weak(peak, now)) {
  }
  return p;
}

// An aligned block counts the bytes asked for: its size and alignment sit in a header one
// alignment long in front of it. (malloc_usable_size would count the slack of a memalign'd
// mapping, up to the alignment, 2 MiB for the sampler's arrays, though it is never touched.)
inline void* counted_aligned_allocate(std::size_t n, std::align_val_t alignment) {
  const std::size_t a = std::max(static_cast<std::size_t>(alignment), 2 * sizeof(std::size_t));
  // aligned_alloc wants a multiple of the alignment (AddressSanitizer insists).
  char* raw = static_cast<char*>(std::aligned_alloc(a, (n + a + a - 1) / a * a));
  if (!raw) throw std::bad_alloc();
  char* p = raw + a;
  reinterpret_cast<std::size_t*>(p)[-1] = n;
  reinterpret_cast<std::size_t*>(p)[-2] = a;
  const std::size_t now = stipple::bench::current_bytes += n;
  std::size_t peak = stipple::bench::peak_bytes.load();
  while (now > peak && !stipple::bench::peak_bytes.compare_exchange_weak(peak, now)) {
  }
  return p;
}

inline void counted_aligned_free(void* p) {
  if (!p) return;
  const std::size_t n = static_cast<std::size_t*>(p)[-1];
  const std::size_t a = static_cast<std::size_t*>(p)[-2];
  stipple::bench::current_bytes -= n;
  std::free(static_cast<char*>(p) - a);
}

inline void counted_free(void* p) {
  if (!p) return;
  stipple::bench::current_bytes -= malloc_usable_size(p);
  std::free(p);
}

void* operator new(std::size_t n) { return counted_allocate(n); }
void* operator new[](std::size_t n) { return counted_allocate(n); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned_allocate(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned_allocate(n, a); }
void operator delete(void* p, std::align_val_t) noexcept { counted_aligned_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_aligned_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_aligned_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  counted_aligned_free(p);
}
