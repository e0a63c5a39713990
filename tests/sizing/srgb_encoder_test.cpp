// SrgbEncoder (srgb_encoder.hpp) returns linear_to_srgb itself, bit for bit, whatever the
// order of the values and however they share its table's slots.

#include "stipple/sizing/srgb_encoder.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace stipple::sizing {
namespace {

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

TEST(SrgbEncoder, GivesLinearToSrgbBitForBit) {
  std::vector<float> values = {0.0f,
                               -0.0f,
                               1.0f,
                               0.0031308f,
                               std::nextafter(0.0031308f, 1.0f),
                               -0.5f,
                               2.0f,
                               std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity(),
                               std::numeric_limits<float>::quiet_NaN(),
                               std::numeric_limits<float>::denorm_min()};
  for (int k = 0; k < 256; ++k) values.push_back(float(srgb_to_linear(k / 255.0)));
  std::uint32_t state = 1;
  for (int k = 0; k < 200'000; ++k) {  // far more values than slots: many share one
    state = state * 1664525u + 1013904223u;
    values.push_back(float(state >> 8) / float(1 << 24));
  }
  SrgbEncoder encode;
  for (int pass = 0; pass < 2; ++pass) {  // the second pass finds values remembered or not
    for (const float v : values) {
      ASSERT_EQ(bits(encode(v)), bits(linear_to_srgb(double(v)))) << v;
    }
  }
}

}  // namespace
}  // namespace stipple::sizing
