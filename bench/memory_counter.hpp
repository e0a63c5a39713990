#pragma once
// Counts the bytes the program holds through operator new, and the peak since a reset, so a
// benchmark can print the peak bytes per point of one call. Include in exactly one .cpp of a
// benchmark executable (it replaces the global operator new and delete, aligned ones too).

#include <malloc.h>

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

inline void* counted_aligned_allocate(std::size_t n, std::align_val_t alignment) {
  const std::size_t a = static_cast<std::size_t>(alignment);
  // glibc's aligned_alloc takes any size (C17 dropped the multiple-of-alignment rule), and
  // counting a size rounded up to a 2 MiB alignment would count memory never allocated.
  void* p = std::aligned_alloc(a, n);
  if (!p) throw std::bad_alloc();
  const std::size_t now = stipple::bench::current_bytes += malloc_usable_size(p);
  std::size_t peak = stipple::bench::peak_bytes.load();
  while (now > peak && !stipple::bench::peak_bytes.compare_exchange_weak(peak, now)) {
  }
  return p;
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
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
