#pragma once
// The disks a sifter remembers for one pair (N: those that can bound its void), in the manner
// of Geogram's delaunay/cavity.h: a fixed capacity, filled without a branch on whether a disk
// is taken, and an overflow flag that sends the caller to its slow path (a larger list and a
// second gather) instead of a reallocation in the hot loop. Every accessor DCHECKs its index;
// the counters (SiftStats::near_list_gathers, near_list_overflows) measure how often the
// capacity sufficed. Internal to the sampling library.

#include <cstddef>
#include <span>
#include <vector>

#include "stipple/sampling/check.hpp"

namespace stipple::sift_detail {

template <class Disk>
class NearDisks {
 public:
  explicit NearDisks(std::size_t capacity = 64) { reserve(capacity); }

  // Room for `capacity` disks (a slow path: it reallocates).
  void reserve(std::size_t capacity) {
    DCHECK_GT(capacity, std::size_t(0));
    storage_.resize(capacity + 1);  // one slot past the last for the branch-free offer()
    capacity_ = capacity;
  }
  std::size_t capacity() const { return capacity_; }

  // Starts a gather.
  void clear() {
    size_ = 0;
    overflow_ = false;
    ++gathers_;
  }
  // Writes d into the next slot and keeps it when `take`; past the capacity, sets the
  // overflow flag instead (the list then holds the first capacity() disks taken).
  void offer(const Disk& d, bool take) {
    DCHECK_LE(size_, capacity_);
    storage_[size_] = d;
    size_ += take;
    if (size_ > capacity_) [[unlikely]] {
      size_ = capacity_;
      if (!overflow_) ++overflows_;
      overflow_ = true;
    }
  }
  // Whether a disk was lost since clear(): the caller must reserve more and gather again.
  bool overflow() const { return overflow_; }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  Disk& operator[](std::size_t i) {
    DCHECK_LT(i, size_);
    return storage_[i];
  }
  const Disk& operator[](std::size_t i) const {
    DCHECK_LT(i, size_);
    return storage_[i];
  }
  Disk* begin() { return storage_.data(); }
  Disk* end() { return storage_.data() + size_; }
  const Disk* begin() const { return storage_.data(); }
  const Disk* end() const { return storage_.data() + size_; }
  std::span<Disk> disks() { return {storage_.data(), size_}; }

  std::size_t gathers() const { return gathers_; }
  std::size_t overflows() const { return overflows_; }
  // Adds the counts of a copy's gathers (a sifter's copy for a strip), made after it was
  // copied from this one with `gathers` and `overflows` already counted.
  void add_counts_since(const NearDisks& copy, std::size_t gathers, std::size_t overflows) {
    DCHECK_GE(copy.gathers_, gathers);
    DCHECK_GE(copy.overflows_, overflows);
    gathers_ += copy.gathers_ - gathers;
    overflows_ += copy.overflows_ - overflows;
  }

 private:
  std::vector<Disk> storage_;
  std::size_t size_ = 0, capacity_ = 0;
  bool overflow_ = false;
  std::size_t gathers_ = 0, overflows_ = 0;
};

}  // namespace stipple::sift_detail
