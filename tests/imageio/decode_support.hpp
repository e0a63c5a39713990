#pragma once
// Decoding a file whole through a reader, and comparing the in-process readers with
// OpenImageIO value for value.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "stipple/imageio/image_io.hpp"

namespace stipple::imageio::test_decode {

struct Decoded {
  ImageHeader header;
  std::vector<float> values;
};

inline Decoded decode(std::unique_ptr<ImageReader> in) {
  EXPECT_TRUE(in);
  Decoded d;
  if (!in) return d;
  d.header = in->header();
  d.values.resize(std::size_t(d.header.width) * d.header.height * d.header.channels);
  if (d.header.tiled) {
    EXPECT_TRUE(in->read_all(d.values.data())) << in->error();
    return d;
  }
  // Two strips, as the gray-image loader reads them.
  const int half = d.header.height / 2;
  const std::size_t row = std::size_t(d.header.width) * d.header.channels;
  EXPECT_TRUE(in->read_rows(0, half, d.values.data())) << in->error();
  EXPECT_TRUE(in->read_rows(half, d.header.height, d.values.data() + row * half)) << in->error();
  return d;
}

/// open_image and OpenImageIO give the same header and values; `expected_format` is the
/// format both must name.
inline void expect_same_decoding(const std::filesystem::path& file,
                                 const std::string& expected_format = "") {
  std::string error;
  auto fast = open_image(file, error);
  ASSERT_TRUE(fast) << file << ": " << error;
  const Decoded a = decode(std::move(fast));
  auto slow = open_image_with_openimageio(file, error);
  ASSERT_TRUE(slow) << file << ": " << error;
  const Decoded b = decode(std::move(slow));
  if (!expected_format.empty()) {
    EXPECT_EQ(a.header.format, expected_format) << file;
  }
  EXPECT_EQ(a.header.width, b.header.width) << file;
  EXPECT_EQ(a.header.height, b.header.height) << file;
  EXPECT_EQ(a.header.depth, b.header.depth) << file;
  EXPECT_EQ(a.header.channels, b.header.channels) << file;
  EXPECT_EQ(a.header.alpha, b.header.alpha) << file;
  EXPECT_EQ(a.header.straight_alpha, b.header.straight_alpha) << file;
  EXPECT_EQ(a.header.linear, b.header.linear) << file;
  EXPECT_EQ(a.header.tiled, b.header.tiled) << file;
  EXPECT_EQ(a.header.orientation, b.header.orientation) << file;
  EXPECT_EQ(a.header.format, b.header.format) << file;
  ASSERT_EQ(a.values.size(), b.values.size()) << file;
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.values.size(); ++k) differing += a.values[k] != b.values[k];
  EXPECT_EQ(differing, 0u) << file << ": " << differing << " of " << a.values.size()
                           << " values differ";
}

inline std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

}  // namespace stipple::imageio::test_decode
