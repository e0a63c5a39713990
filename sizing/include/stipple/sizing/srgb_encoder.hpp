#pragma once
// linear_to_srgb (gray_image.hpp) for the millions of pixels of a photo: a photo has far fewer
// distinct gray values than pixels (an 8-bit gray one 256), and a pow costs tens of
// nanoseconds, so the results are remembered in a small direct-mapped table keyed by the
// value's bits. Exact: every call returns linear_to_srgb(double(v)) itself.

#include <array>
#include <bit>
#include <cstdint>

#include "stipple/sizing/gray_image.hpp"

namespace stipple::sizing {

class SrgbEncoder {
 public:
  SrgbEncoder() {
    // Every slot starts as the value +0.0 (bits 0), which is what it holds.
    const double zero = linear_to_srgb(0.0);
    for (Entry& e : table_) e = {0, zero};
  }

  /// linear_to_srgb(double(linear)).
  double operator()(float linear) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(linear);
    Entry& e = table_[(bits * 0x9E3779B1u) >> (32 - kSlotBits)];
    if (e.bits != bits) e = {bits, linear_to_srgb(double(linear))};
    return e.value;
  }

 private:
  static constexpr int kSlotBits = 12;  // 4096 slots, 64 kB
  struct Entry {
    std::uint32_t bits;
    double value;
  };
  std::array<Entry, std::size_t(1) << kSlotBits> table_;
};

}  // namespace stipple::sizing
