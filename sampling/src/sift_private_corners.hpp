#pragma once
// The grid sifter's private-corner cache (see sift_grid.cpp, "private corners"): for the
// samples the sweep is passing, their private corners and the cells of their neighbours.
// Fixed capacity, in the manner of Geogram's delaunay/cavity.h: a direct-mapped table of
// kColumns x kRows cells (the sweep's 16 columns of a strip, 64 rows), and per entry at most
// kMaxListed neighbour cells, past which the entry is marked kNotListed, an overflow flag that
// sends the caller to the slow path (a scan of the grid). Every accessor DCHECKs its slot and
// its state; counters measure the hit rates (SiftStats::corner_cache_*, neighbour_lists_*).
// Internal to the sampling library.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "sift_common.hpp"
#include "stipple/sampling/check.hpp"

namespace stipple::sift_detail {

class PrivateCornerCache {
 public:
  static constexpr int kMaxPrivate = 12;  // a multiple of 4 (the vector loops)
  static constexpr std::uint16_t kNotListed = 0xFFFF;
  static constexpr std::size_t kMaxListed = 24;  // neighbours' cells kept per entry
  static constexpr std::size_t kColumns = 16, kRows = 64;
  static_assert(kMaxPrivate % 4 == 0 && kMaxListed < kNotListed);

  struct Entry {
    std::uint32_t cell = kNoIndex;  // whose corners these are; kNoIndex: none cached
    std::uint16_t count = 0;
    // All of them (up to kMaxPrivate), or what was left of them after a replacement nearby
    // (those still private: a subset, so still sound, but perhaps too few to reject).
    std::uint16_t complete = 0;
    // How many neighbours' cells remember() kept (kNotListed: none, too many, or a
    // replacement came within 2 r since).
    std::uint16_t listed = kNotListed;
    // Relative to the sample, in units of r; the slots past count are finite (zero at first),
    // as the vector loops read all of them.
    float x[kMaxPrivate] = {}, y[kMaxPrivate] = {};
  };

  PrivateCornerCache() : entries_(kColumns * kRows), cells_(kColumns * kRows * kMaxListed) {}

  std::size_t size() const { return entries_.size(); }
  static std::size_t slot(std::size_t cx, std::size_t cy) {
    return ((cx & (kColumns - 1)) << 6) | (cy & (kRows - 1));
  }
  Entry& entry(std::size_t slot) {
    DCHECK_LT(slot, entries_.size());
    DCHECK(entries_[slot].listed == kNotListed || entries_[slot].listed <= kMaxListed);
    DCHECK_LE(entries_[slot].count, std::uint16_t(kMaxPrivate));
    return entries_[slot];
  }
  // Whether the entry in `slot` holds the corners of `cell` (a counted lookup).
  bool holds(std::size_t slot, std::uint32_t cell) {
    const bool hit = entry(slot).cell == cell;
    ++lookups_;
    hits_ += hit;
    return hit;
  }
  // Whether the entry holds cell's neighbours too (a counted lookup of the lists).
  bool lists(std::size_t slot, std::uint32_t cell) {
    const Entry& e = entry(slot);
    const bool hit = e.cell == cell && e.listed != kNotListed;
    ++list_lookups_;
    list_hits_ += hit;
    return hit;
  }
  // The neighbours' cells the entry in `slot` keeps (entry(slot).listed of them).
  std::uint32_t* listed(std::size_t slot) {
    DCHECK_NE(entry(slot).listed, kNotListed);
    return &cells_[slot * kMaxListed];
  }
  // Keeps `count` neighbour cells for the entry in `slot`, or marks it kNotListed (overflow:
  // the caller gathers them from the grid instead). `e` is that entry, or a copy of it that the
  // caller stores back into it.
  void remember(std::size_t slot, const std::uint32_t* cells, std::size_t count, Entry& e) {
    DCHECK_LT(slot, entries_.size());
    if (count > kMaxListed) {
      e.listed = kNotListed;
      return;
    }
    std::memcpy(&cells_[slot * kMaxListed], cells, count * sizeof(std::uint32_t));
    e.listed = static_cast<std::uint16_t>(count);
  }

  std::size_t lookups() const { return lookups_; }
  std::size_t hits() const { return hits_; }
  std::size_t list_lookups() const { return list_lookups_; }
  std::size_t list_hits() const { return list_hits_; }

 private:
  std::vector<Entry> entries_;
  std::vector<std::uint32_t> cells_;  // kMaxListed per entry
  std::size_t lookups_ = 0, hits_ = 0, list_lookups_ = 0, list_hits_ = 0;
};

}  // namespace stipple::sift_detail
