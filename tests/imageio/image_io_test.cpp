// The in-process PNG reader must give what OpenImageIO gives, value for value, and
// OpenImageIO must load only when a file needs it.

#include "stipple/imageio/image_io.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "decode_support.hpp"
#include "test_support.hpp"

namespace stipple::imageio {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

using test_decode::expect_same_decoding;

/// A PNG written with libpng itself: any color type and depth, optionally with a palette,
/// transparency, a gAMA chunk or interlacing.
struct PngSpec {
  int width = 7, height = 5;
  int color_type = PNG_COLOR_TYPE_RGB;
  int bit_depth = 8;
  bool trns = false;
  double gamma = 0;  // file gamma for a gAMA chunk, 0 for none
  bool interlaced = false;
};

void write_png(const fs::path& path, const PngSpec& spec) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_TRUE(f);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_FALSE(setjmp(png_jmpbuf(png)));
  png_init_io(png, f);
  png_set_IHDR(png, info, spec.width, spec.height, spec.bit_depth, spec.color_type,
               spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_color palette[16];
  for (int k = 0; k < 16; ++k)
    palette[k] = {png_byte(k * 17), png_byte(255 - k * 9), png_byte(k * 5)};
  if (spec.color_type == PNG_COLOR_TYPE_PALETTE) png_set_PLTE(png, info, palette, 16);
  png_byte alphas[16];
  for (int k = 0; k < 16; ++k) alphas[k] = png_byte(255 - k * 13);
  png_color_16 key{};
  key.gray = 1;
  key.red = 3, key.green = 5, key.blue = 7;
  if (spec.trns) {
    if (spec.color_type == PNG_COLOR_TYPE_PALETTE) {
      png_set_tRNS(png, info, alphas, 16, nullptr);
    } else {
      png_set_tRNS(png, info, nullptr, 0, &key);
    }
  }
  if (spec.gamma > 0) png_set_gAMA(png, info, spec.gamma);
  png_write_info(png, info);
  if (spec.bit_depth == 16) png_set_swap(png);
  const int channels = png_get_channels(png, info);
  const int bytes = spec.bit_depth == 16 ? 2 : 1;
  std::vector<png_byte> row(std::size_t(spec.width) * channels * bytes + 8);
  std::vector<std::vector<png_byte>> rows;
  unsigned seed = 12345;
  for (int y = 0; y < spec.height; ++y) {
    std::fill(row.begin(), row.end(), 0);
    for (int k = 0; k < spec.width * channels; ++k) {
      seed = seed * 1103515245u + 12345u;
      unsigned v = seed >> 8;
      if (spec.color_type == PNG_COLOR_TYPE_PALETTE) v &= 15;  // 16 palette entries
      if (spec.bit_depth >= 8) {
        if (bytes == 2) {
          row[2 * k] = png_byte(v), row[2 * k + 1] = png_byte(v >> 8);
        } else {
          row[k] = png_byte(v);
        }
      } else {  // packed samples, most significant first
        const int per_byte = 8 / spec.bit_depth;
        const unsigned max = (1u << spec.bit_depth) - 1;
        row[k / per_byte] |= png_byte((v & max) << (8 - spec.bit_depth * (1 + k % per_byte)));
      }
    }
    rows.push_back(row);
  }
  std::vector<png_bytep> pointers;
  for (auto& r : rows) pointers.push_back(r.data());
  png_write_image(png, pointers.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

TEST(PngReader, GivesOpenImageIOsValuesForTheBundledPhotos) {
  int checked = 0;
  for (const char* name : {"camera.png", "astronaut.png", "chelsea.png", "coffee.png", "coins.png",
                           "horse.png", "text.png"}) {
    expect_same_decoding(test::shared_image(name));
    ++checked;
  }
  EXPECT_EQ(checked, 7);
}

TEST(PngReader, GivesOpenImageIOsValuesForEveryColorTypeAndDepth) {
  TempDir dir;
  struct Case {
    const char* name;
    PngSpec spec;
  };
  const std::vector<Case> cases = {
      {"rgb8", {7, 5, PNG_COLOR_TYPE_RGB, 8}},
      {"rgba8", {9, 4, PNG_COLOR_TYPE_RGBA, 8}},
      {"gray8", {5, 9, PNG_COLOR_TYPE_GRAY, 8}},
      {"gray_alpha8", {6, 3, PNG_COLOR_TYPE_GRAY_ALPHA, 8}},
      {"rgb16", {7, 5, PNG_COLOR_TYPE_RGB, 16}},
      {"rgba16", {3, 8, PNG_COLOR_TYPE_RGBA, 16}},
      {"gray16", {11, 2, PNG_COLOR_TYPE_GRAY, 16}},
      {"gray_alpha16", {4, 4, PNG_COLOR_TYPE_GRAY_ALPHA, 16}},
      {"gray1", {13, 3, PNG_COLOR_TYPE_GRAY, 1}},
      {"gray2", {10, 3, PNG_COLOR_TYPE_GRAY, 2}},
      {"gray4", {9, 3, PNG_COLOR_TYPE_GRAY, 4}},
      {"palette4", {9, 6, PNG_COLOR_TYPE_PALETTE, 4}},
      {"palette8_trns", {8, 6, PNG_COLOR_TYPE_PALETTE, 8, true}},
      {"gray_trns", {8, 6, PNG_COLOR_TYPE_GRAY, 8, true}},
      {"rgb_trns", {8, 6, PNG_COLOR_TYPE_RGB, 8, true}},
      {"linear_gamma", {8, 6, PNG_COLOR_TYPE_RGB, 8, false, 1.0}},
      {"gamma_2_2", {8, 6, PNG_COLOR_TYPE_RGB, 8, false, 1 / 2.2}},
      {"interlaced", {17, 11, PNG_COLOR_TYPE_RGB, 8, false, 0, true}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path file = dir.path() / (std::string(c.name) + ".png");
    write_png(file, c.spec);
    expect_same_decoding(file);
  }
}

TEST(PngReader, LinearGammaIsDeclared) {
  TempDir dir;
  const fs::path file = dir.path() / "linear.png";
  write_png(file, {4, 4, PNG_COLOR_TYPE_GRAY, 8, false, 1.0});
  std::string error;
  auto in = open_image(file, error);
  ASSERT_TRUE(in) << error;
  EXPECT_TRUE(in->header().linear);
}

TEST(PngReader, TruncatedFileFailsWithAReason) {
  TempDir dir;
  const fs::path whole = dir.path() / "whole.png", cut = dir.path() / "cut.png";
  write_png(whole, {64, 64, PNG_COLOR_TYPE_RGB, 8});
  std::ifstream in(whole, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
  std::string error;
  auto reader = open_image(cut, error);
  ASSERT_TRUE(reader) << error;  // the header is intact
  std::vector<float> rows(std::size_t(64) * 64 * 3);
  EXPECT_FALSE(reader->read_rows(0, 64, rows.data()));
  EXPECT_FALSE(reader->error().empty());

  std::ofstream(cut, std::ios::binary).write(bytes.data(), 20);  // inside the header
  EXPECT_FALSE(open_image(cut, error));
  EXPECT_FALSE(error.empty());
}

// libpng inside OpenImageIO prints "libpng error: ..." for a damaged file; the reason must
// come only through error(), and stderr must work again afterwards.
TEST(ImageIo, DamagedFilesPrintNothing) {
  TempDir dir;
  const fs::path whole = dir.path() / "whole.png", cut = dir.path() / "cut.png";
  write_png(whole, {64, 64, PNG_COLOR_TYPE_RGB, 8});
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
  std::vector<float> rows(std::size_t(64) * 64 * 3);
  std::string error, reasons;
  bool opened = true, failed = true;
  testing::internal::CaptureStderr();
  for (auto open : {&open_image, &open_image_with_openimageio}) {
    auto reader = open(cut, error);
    opened = opened && reader;
    if (!reader) continue;
    failed = failed && !reader->read_rows(0, 64, rows.data());
    reasons += reader->error() + "\n";
  }
  std::fputs("stderr still works\n", stderr);
  std::fflush(stderr);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "stderr still works\n");
  EXPECT_TRUE(opened) << error;  // the header is intact
  EXPECT_TRUE(failed);
  EXPECT_NE(reasons.find("end of file"), std::string::npos) << reasons;
}

// Each test runs in its own process (gtest_discover_tests), so the plugin starts unloaded.
TEST(ImageIo, OpenImageIOLoadsOnlyForFormatsThatNeedIt) {
  TempDir dir;
  const fs::path png = dir.path() / "a.png", jpeg = dir.path() / "a.jpg",
                 bmp = dir.path() / "a.bmp";
  write_png(png, {16, 16, PNG_COLOR_TYPE_RGB, 8});
  for (const fs::path& file : {jpeg, bmp}) {
    auto out = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(16, 16, 3, OIIO::TypeDesc::UINT8);
    std::vector<unsigned char> pixels(16 * 16 * 3, 128);
    ASSERT_TRUE(out->open(file.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
    out->close();
  }
  std::string error;
  EXPECT_FALSE(openimageio_loaded());
  for (const fs::path& file : {png, jpeg}) {
    auto in = open_image(file, error);
    ASSERT_TRUE(in) << error;
    EXPECT_FALSE(openimageio_loaded()) << file;
  }
  auto b = open_image(bmp, error);
  ASSERT_TRUE(b) << error;
  EXPECT_EQ(b->header().format, "bmp");
  EXPECT_TRUE(openimageio_loaded());
}

TEST(ImageIo, WritesOtherFormatsThroughThePlugin) {
  TempDir dir;
  const fs::path tiff = dir.path() / "out.tif";
  std::vector<std::uint8_t> pixels(8 * 4 * 2);
  for (std::size_t k = 0; k < pixels.size(); ++k) pixels[k] = std::uint8_t(k * 7);
  RasterFile raster;
  raster.width = 8, raster.height = 4, raster.channels = 2, raster.alpha_last = true;
  raster.pixels = pixels.data();
  raster.dpi = 300;
  raster.attributes = {{"ImageDescription", "hello"}};
  std::string error;
  ASSERT_TRUE(write_image(tiff, raster, error)) << error;
  auto in = OIIO::ImageInput::open(tiff.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 8);
  EXPECT_EQ(in->spec().nchannels, 2);
  EXPECT_EQ(in->spec().get_string_attribute("ImageDescription"), "hello");
  EXPECT_FLOAT_EQ(in->spec().get_float_attribute("XResolution"), 300.0f);
  std::vector<std::uint8_t> back(pixels.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 2, OIIO::TypeDesc::UINT8, back.data()));
  EXPECT_EQ(back, pixels);
  EXPECT_FALSE(write_image(dir.path() / "out.unknown", raster, error));
  EXPECT_NE(error.find("no writer"), std::string::npos) << error;
}

}  // namespace
}  // namespace stipple::imageio
