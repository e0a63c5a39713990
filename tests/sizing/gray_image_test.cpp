#include "stipple/sizing/gray_image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>

#include "image_writer.hpp"
#include "stipple/sampling/types.hpp"
#include "test_support.hpp"

namespace stipple::sizing {
namespace {

using stipple::test::TempDir;
using stipple::test::write_test_image;

TEST(GrayImage, EightBitGrayDecodesSrgbToLinearLuminance) {
  TempDir dir;
  const std::vector<float> px = {0.0f, 128 / 255.0f, 1.0f, 64 / 255.0f};
  write_test_image(dir / "g.png", 2, 2, 1, px);
  const GrayImage image = load_gray_image(dir / "g.png");
  ASSERT_EQ(image.width, 2);
  ASSERT_EQ(image.height, 2);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(image.values[i], srgb_to_linear(px[i]), 1e-5);
  EXPECT_NEAR(image.values[1], 0.2158, 1e-3);  // sRGB 128 is about 21.6% reflectance
}

TEST(GrayImage, SixteenBitRgbTiffUsesRec709Weights) {
  TempDir dir;
  // Pure red, green, blue and a 16-bit value no 8-bit code reaches.
  const std::vector<float> px = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1000 / 65535.f, 1000 / 65535.f,
                                 1000 / 65535.f};
  write_test_image(dir / "c.tif", 4, 1, 3, px, OIIO::TypeDesc::UINT16);
  const GrayImage image = load_gray_image(dir / "c.tif");
  ASSERT_EQ(image.width, 4);
  EXPECT_NEAR(image.values[0], 0.2126, 1e-4);
  EXPECT_NEAR(image.values[1], 0.7152, 1e-4);
  EXPECT_NEAR(image.values[2], 0.0722, 1e-4);
  EXPECT_NEAR(image.values[3], srgb_to_linear(1000 / 65535.0), 1e-6);
}

TEST(GrayImage, ExrIsTakenAsLinear) {
  TempDir dir;
  write_test_image(dir / "l.exr", 2, 1, 1, {0.25f, 2.0f}, OIIO::TypeDesc::HALF);
  const GrayImage image = load_gray_image(dir / "l.exr");
  EXPECT_NEAR(image.values[0], 0.25, 1e-3);
  EXPECT_EQ(image.values[1], 1.0f);  // HDR white clamps to paper
}

TEST(GrayImage, AlphaIsCompositedOverThePaper) {
  TempDir dir;
  // Black opaque, black fully transparent, black half transparent.
  const std::vector<float> px = {0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0.5f};
  write_test_image(dir / "a.png", 3, 1, 4, px);
  const GrayImage white = load_gray_image(dir / "a.png");
  EXPECT_NEAR(white.values[0], 0.0, 1e-6);
  EXPECT_NEAR(white.values[1], 1.0, 1e-6);
  EXPECT_NEAR(white.values[2], 0.5, 0.01);  // half the light of white paper, in linear light
  ToneOptions red_paper;
  red_paper.paper = {1.0, 0.0, 0.0};
  const GrayImage red = load_gray_image(dir / "a.png", red_paper);
  EXPECT_NEAR(red.values[1], 0.2126, 1e-4);
}

TEST(GrayImage, GrayWithAlphaIsComposited) {
  TempDir dir;
  write_test_image(dir / "ga.png", 2, 1, 2, {0, 1, 0, 0});
  const GrayImage image = load_gray_image(dir / "ga.png");
  EXPECT_NEAR(image.values[0], 0.0, 1e-6);
  EXPECT_NEAR(image.values[1], 1.0, 1e-6);
}

// A 3 x 2 image with one marked pixel at stored (0, 0); where it shows after each
// orientation, and the displayed size.
TEST(GrayImage, ExifOrientationIsApplied) {
  struct Case {
    int orientation, width, height, x, y;
  };
  const Case cases[] = {{1, 3, 2, 0, 0}, {2, 3, 2, 2, 0}, {3, 3, 2, 2, 1}, {4, 3, 2, 0, 1},
                        {5, 2, 3, 0, 0}, {6, 2, 3, 1, 0}, {7, 2, 3, 1, 2}, {8, 2, 3, 0, 2}};
  TempDir dir;
  std::vector<float> px(6, 1.0f);
  px[0] = 0.0f;
  for (const Case& c : cases) {
    const auto path = dir / ("o" + std::to_string(c.orientation) + ".tif");
    write_test_image(path, 3, 2, 1, px, OIIO::TypeDesc::UINT8, c.orientation);
    const GrayImage image = load_gray_image(path);
    ASSERT_EQ(image.width, c.width) << c.orientation;
    ASSERT_EQ(image.height, c.height) << c.orientation;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        EXPECT_EQ(image.at(x, y), (x == c.x && y == c.y) ? 0.0f : 1.0f)
            << "orientation " << c.orientation << " at " << x << "," << y;
  }
}

TEST(GrayImage, ExifOrientationOfAJpeg) {
  TempDir dir;
  std::vector<float> px(64 * 32, 1.0f);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) px[y * 64 + x] = 0.0f;  // dark top-left block
  write_test_image(dir / "r.jpg", 64, 32, 1, px, OIIO::TypeDesc::UINT8, 6);
  const GrayImage image = load_gray_image(dir / "r.jpg");
  ASSERT_EQ(image.width, 32);
  ASSERT_EQ(image.height, 64);
  EXPECT_LT(image.at(24, 8), 0.1f);   // rotated 90 degrees clockwise: now top-right
  EXPECT_GT(image.at(8, 8), 0.9f);
}

TEST(GrayImage, LevelsGammaInvert) {
  TempDir dir;
  write_test_image(dir / "l.exr", 3, 1, 1, {0.1f, 0.3f, 0.6f}, OIIO::TypeDesc::FLOAT);
  ToneOptions tone;
  tone.black_point = 0.1;
  tone.white_point = 0.5;
  tone.gamma = 2.0;
  GrayImage image = load_gray_image(dir / "l.exr", tone);
  EXPECT_NEAR(image.values[0], 0.0, 1e-4);  // 0.1f is not exactly 0.1
  EXPECT_NEAR(image.values[1], std::sqrt(0.5), 1e-5);
  EXPECT_NEAR(image.values[2], 1.0, 1e-6);
  tone.invert = true;
  image = load_gray_image(dir / "l.exr", tone);
  EXPECT_NEAR(image.values[1], 1 - std::sqrt(0.5), 1e-5);
  tone.gamma = 0;
  EXPECT_THROW(load_gray_image(dir / "l.exr", tone), stipple::InvalidArgument);
}

void expect_image_error(const std::filesystem::path& path, const std::string& fragment,
                        const ImageLimits& limits = {}) {
  try {
    load_gray_image(path, {}, limits);
    FAIL() << "no error for " << path;
  } catch (const ImageError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path.string() + ": ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(GrayImage, BadFilesGiveOneLineErrors) {
  TempDir dir;
  expect_image_error(dir / "missing.png", "no such file");
  stipple::test::write_file(dir / "empty.png", "");
  expect_image_error(dir / "empty.png", "empty");
  stipple::test::write_file(dir / "text.png", "this is not an image at all\n");
  expect_image_error(dir / "text.png", "");
  std::filesystem::create_directory(dir / "folder.png");
  expect_image_error(dir / "folder.png", "folder");

  std::vector<float> px(200 * 200);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = float((i * 7919) % 256) / 255.0f;
  write_test_image(dir / "whole.png", 200, 200, 1, px);
  const std::string bytes = stipple::test::read_file(dir / "whole.png");
  stipple::test::write_file(dir / "cut.png", bytes.substr(0, bytes.size() / 2));
  expect_image_error(dir / "cut.png", "");

  ImageLimits small;
  small.max_pixels = 10'000;
  expect_image_error(dir / "whole.png", "exceeds the limit", small);
}

std::uint32_t crc32(const std::string& data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : data) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// A PNG whose header claims 100000 x 100000 pixels: refused from the header alone.
TEST(GrayImage, DecompressionBombIsRefusedFromTheHeader) {
  TempDir dir;
  write_test_image(dir / "small.png", 1, 1, 1, {0.5f});
  std::string bytes = stipple::test::read_file(dir / "small.png");
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes[at + i] = char((v >> (24 - 8 * i)) & 0xFF);
  };
  // Signature (8), length (4), "IHDR" at 12, width at 16, height at 20, CRC at 29.
  ASSERT_EQ(bytes.substr(12, 4), "IHDR");
  put32(16, 100'000);
  put32(20, 100'000);
  put32(29, crc32(bytes.substr(12, 17)));
  stipple::test::write_file(dir / "bomb.png", bytes);
  expect_image_error(dir / "bomb.png", "exceeds the limit");
}

}  // namespace
}  // namespace stipple::sizing
