// The process's heap policy (app/memory_policy): large blocks freed by one stage are reused by
// the next without new page faults (each costs microseconds in a virtual machine).

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstddef>
#include <cstdlib>

#include "memory_policy.hpp"

namespace {

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Allocates `bytes`, writes one byte a page, frees them; the faults this took.
long faults_to_use(std::size_t bytes) {
  const long before = minor_faults();
  volatile char* block = static_cast<volatile char*>(std::malloc(bytes));
  if (!block) return -1;
  for (std::size_t i = 0; i < bytes; i += 4096) block[i] = static_cast<char>(i >> 12);
  std::free(const_cast<char*>(block));
  return minor_faults() - before;
}

}  // namespace

TEST(MemoryPolicy, AFreedLargeBlockIsReusedWithoutPageFaults) {
#if !defined(__linux__) || !defined(__GLIBC__) || defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the policy applies to glibc's heap only";
#else
  // 48 MiB is above glibc's largest automatic mmap threshold (32 MiB): without the policy
  // every such block is mapped anew and faulted in page by page (12,288 faults of 4 KiB).
  stipple::app::use_fast_heap(128ul << 20);
  const std::size_t bytes = std::size_t(48) << 20;
  const long first = faults_to_use(bytes);
  ASSERT_GE(first, 0);
  const long again = faults_to_use(bytes);
  EXPECT_LT(again, 64) << "the block was not reused (first use: " << first << " faults)";
#endif
}
