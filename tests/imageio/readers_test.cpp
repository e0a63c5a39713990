// The in-process JPEG, TIFF and WebP readers must give what OpenImageIO gives, header and
// value for value, and must not load OpenImageIO.

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <string>
#include <vector>

#include "decode_support.hpp"
#include "encoders.hpp"
#include "stipple/imageio/image_io.hpp"
#include "test_support.hpp"

namespace stipple::imageio {
namespace {

namespace fs = std::filesystem;
using namespace test_encode;
using test::TempDir;
using test_decode::expect_same_decoding;

/// Opens every file (in-process unless listed in `left_to_oiio`, which is checked while
/// OpenImageIO is still unloaded), then compares each with OpenImageIO. Each test runs in its
/// own process (gtest_discover_tests), so the plugin starts unloaded.
void expect_in_process_and_same(const std::vector<fs::path>& files, const std::string& format,
                                const std::vector<fs::path>& left_to_oiio = {}) {
  for (const fs::path& file : files) {
    if (std::find(left_to_oiio.begin(), left_to_oiio.end(), file) != left_to_oiio.end()) continue;
    std::string error;
    auto reader = open_image(file, error);
    ASSERT_TRUE(reader) << file << ": " << error;
    EXPECT_EQ(reader->header().format, format) << file;
    EXPECT_FALSE(openimageio_loaded()) << file << " was not read in-process";
  }
  for (const fs::path& file : files) expect_same_decoding(file, format);
}

JpegSpec jpeg(int width, int height, J_COLOR_SPACE input, J_COLOR_SPACE stored, bool progressive,
              int quality, int h_sampling, int v_sampling) {
  JpegSpec spec;
  spec.width = width, spec.height = height, spec.input = input, spec.stored = stored;
  spec.progressive = progressive, spec.quality = quality;
  spec.h_sampling = h_sampling, spec.v_sampling = v_sampling;
  return spec;
}

TiffSpec tiff(int width, int height, int channels, int bits, int photometric = PHOTOMETRIC_RGB,
              std::vector<std::uint16_t> extra_samples = {}, int compression = COMPRESSION_NONE,
              int planar = PLANARCONFIG_CONTIG, int tile = 0, int rows_per_strip = 4) {
  TiffSpec spec;
  spec.width = width, spec.height = height, spec.channels = channels, spec.bits = bits;
  spec.photometric = photometric, spec.extra_samples = std::move(extra_samples);
  spec.compression = compression, spec.planar = planar, spec.tile = tile;
  spec.rows_per_strip = rows_per_strip;
  return spec;
}

WebpSpec webp(int width, int height, bool alpha, bool lossless = false, std::string exif = "",
              bool every_pair = false) {
  WebpSpec spec;
  spec.width = width, spec.height = height, spec.alpha = alpha, spec.lossless = lossless;
  spec.exif = std::move(exif), spec.every_pair = every_pair;
  return spec;
}

TEST(JpegReader, GivesOpenImageIOsValuesForTheBundledPhotos) {
  expect_in_process_and_same(
      {test::shared_image("hubble_deep_field.jpg"), test::shared_image("rocket.jpg")}, "jpeg");
}

TEST(JpegReader, GivesOpenImageIOsValuesForEveryColorSpaceAndCoding) {
  TempDir dir;
  struct Case {
    const char* name;
    JpegSpec spec;
  };
  std::vector<Case> cases = {
      {"ycbcr420", {}},
      {"ycbcr444", jpeg(37, 23, JCS_RGB, JCS_YCbCr, false, 90, 1, 1)},
      {"ycbcr422", jpeg(40, 17, JCS_RGB, JCS_YCbCr, false, 70, 2, 1)},
      {"rgb", jpeg(19, 31, JCS_RGB, JCS_RGB, false, 85, 1, 1)},
      {"gray", jpeg(33, 21, JCS_GRAYSCALE, JCS_GRAYSCALE, false, 85, 1, 1)},
      {"cmyk", jpeg(35, 19, JCS_CMYK, JCS_CMYK, false, 90, 1, 1)},
      {"ycck", jpeg(35, 19, JCS_CMYK, JCS_YCCK, false, 90, 2, 2)},
      {"progressive", jpeg(61, 45, JCS_RGB, JCS_YCbCr, true, 80, 2, 2)},
      {"progressive_gray", jpeg(61, 45, JCS_GRAYSCALE, JCS_GRAYSCALE, true, 80, 1, 1)},
      {"one_pixel", jpeg(1, 1, JCS_RGB, JCS_YCbCr, false, 85, 2, 2)},
      {"odd_size", jpeg(257, 3, JCS_RGB, JCS_YCbCr, false, 95, 2, 2)},
  };
  for (int o = 1; o <= 8; ++o) {
    JpegSpec spec;
    spec.exif = exif_block(o, o % 2 == 0);
    cases.push_back({"exif_orientation", spec});
  }
  JpegSpec xmp_attribute;
  xmp_attribute.xmp = xmp_packet(6, false);
  cases.push_back({"xmp_attribute", xmp_attribute});
  JpegSpec xmp_element;
  xmp_element.xmp = xmp_packet(8, true);
  cases.push_back({"xmp_element", xmp_element});
  JpegSpec exif_then_xmp;  // the XMP packet, read last, wins
  exif_then_xmp.exif = exif_block(3);
  exif_then_xmp.xmp = xmp_packet(6, true);
  cases.push_back({"exif_then_xmp", exif_then_xmp});
  JpegSpec exif_then_xmp_attribute;  // an attribute, which OpenImageIO does not read, does not
  exif_then_xmp_attribute.exif = exif_block(3);
  exif_then_xmp_attribute.xmp = xmp_packet(6, false);
  cases.push_back({"exif_then_xmp_attribute", exif_then_xmp_attribute});
  JpegSpec bad_exif;  // an IFD offset past the block
  bad_exif.exif = exif_block(6);
  bad_exif.exif[10] = char(200);
  cases.push_back({"bad_exif", bad_exif});
  std::vector<fs::path> files;
  for (const Case& c : cases) {
    files.push_back(dir.path() / (std::to_string(files.size()) + "_" + c.name + ".jpg"));
    ASSERT_TRUE(write_jpeg(files.back(), c.spec)) << c.name;
  }
  expect_in_process_and_same(files, "jpeg");
}

TEST(JpegReader, OrientationComesFromExifAndXmp) {
  TempDir dir;
  const fs::path file = dir / "o.jpg";
  JpegSpec spec;
  spec.exif = exif_block(6, true);
  ASSERT_TRUE(write_jpeg(file, spec));
  std::string error;
  auto in = open_image(file, error);
  ASSERT_TRUE(in) << error;
  EXPECT_EQ(in->header().orientation, 6);
  spec.xmp = xmp_packet(8, true);
  ASSERT_TRUE(write_jpeg(file, spec));
  in = open_image(file, error);
  ASSERT_TRUE(in) << error;
  EXPECT_EQ(in->header().orientation, 8);
}

/// An RGB PNG with an eXIf chunk (a bare TIFF header and IFD) before the image data, or
/// interlaced.
void write_png_with_exif(const fs::path& path, const std::string& exif, bool interlaced) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_TRUE(f);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_FALSE(setjmp(png_jmpbuf(png)));
  png_init_io(png, f);
  const int w = 13, h = 9;
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  std::string exif_copy = exif;
  if (!exif.empty()) {
    png_set_eXIf_1(png, info, png_uint_32(exif_copy.size()),
                   reinterpret_cast<png_bytep>(exif_copy.data()));
  }
  png_write_info(png, info);
  const auto samples = test_samples(w, h, 3, 255);
  std::vector<std::vector<png_byte>> rows(h, std::vector<png_byte>(w * 3));
  std::vector<png_bytep> pointers;
  for (int y = 0; y < h; ++y) {
    for (int k = 0; k < w * 3; ++k) rows[y][k] = png_byte(samples[std::size_t(y) * w * 3 + k]);
    pointers.push_back(rows[y].data());
  }
  png_write_image(png, pointers.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

TEST(PngReader, ReadsExifOrientationAndInterlacedFilesAsOpenImageIO) {
  TempDir dir;
  std::vector<fs::path> files;
  for (int o = 1; o <= 8; ++o) {
    files.push_back(dir / ("exif" + std::to_string(o) + ".png"));
    write_png_with_exif(files.back(), exif_block(o, o % 2 == 1, false), o == 4);
  }
  files.push_back(dir / "interlaced.png");
  write_png_with_exif(files.back(), "", true);
  expect_in_process_and_same(files, "png");
}

TEST(TiffReader, GivesOpenImageIOsValuesForEveryLayout) {
  TempDir dir;
  using E = std::vector<std::uint16_t>;
  struct Case {
    const char* name;
    TiffSpec spec;
  };
  std::vector<Case> cases = {
      {"rgb8", {}},
      {"rgb16", tiff(21, 13, 3, 16)},
      {"gray8", tiff(21, 13, 1, 8, PHOTOMETRIC_MINISBLACK)},
      {"gray16", tiff(21, 13, 1, 16, PHOTOMETRIC_MINISBLACK)},
      {"gray_alpha_unassociated",
       tiff(9, 7, 2, 8, PHOTOMETRIC_MINISBLACK, E{EXTRASAMPLE_UNASSALPHA})},
      {"gray_alpha_associated",
       tiff(9, 7, 2, 16, PHOTOMETRIC_MINISBLACK, E{EXTRASAMPLE_ASSOCALPHA})},
      {"gray_extra_unspecified",
       tiff(9, 7, 2, 8, PHOTOMETRIC_MINISBLACK, E{EXTRASAMPLE_UNSPECIFIED})},
      {"gray_two_no_tag", tiff(9, 7, 2, 8, PHOTOMETRIC_MINISBLACK)},
      {"rgba_unassociated", tiff(11, 6, 4, 8, PHOTOMETRIC_RGB, E{EXTRASAMPLE_UNASSALPHA})},
      {"rgba_associated", tiff(11, 6, 4, 16, PHOTOMETRIC_RGB, E{EXTRASAMPLE_ASSOCALPHA})},
      {"rgba_unspecified", tiff(11, 6, 4, 8, PHOTOMETRIC_RGB, E{EXTRASAMPLE_UNSPECIFIED})},
      {"rgb_extra_then_alpha",
       tiff(11, 6, 5, 8, PHOTOMETRIC_RGB, E{EXTRASAMPLE_UNSPECIFIED, EXTRASAMPLE_UNASSALPHA})},
      {"rgb_five_unspecified",
       tiff(11, 6, 5, 8, PHOTOMETRIC_RGB, E{EXTRASAMPLE_UNSPECIFIED, EXTRASAMPLE_UNSPECIFIED})},
      {"lzw", tiff(33, 29, 3, 8, PHOTOMETRIC_RGB, E{}, COMPRESSION_LZW)},
      {"deflate16", tiff(33, 29, 3, 16, PHOTOMETRIC_RGB, E{}, COMPRESSION_ADOBE_DEFLATE)},
      {"packbits_gray", tiff(33, 29, 1, 8, PHOTOMETRIC_MINISBLACK, E{}, COMPRESSION_PACKBITS)},
      {"tiled",
       tiff(40, 35, 3, 8, PHOTOMETRIC_RGB, E{}, COMPRESSION_NONE, PLANARCONFIG_CONTIG, 16)},
      {"tiled_lzw16", tiff(40, 35, 4, 16, PHOTOMETRIC_RGB, E{EXTRASAMPLE_UNASSALPHA},
                           COMPRESSION_LZW, PLANARCONFIG_CONTIG, 16)},
      {"one_strip",
       tiff(21, 13, 3, 8, PHOTOMETRIC_RGB, E{}, COMPRESSION_LZW, PLANARCONFIG_CONTIG, 0, 13)},
      // Left to OpenImageIO: still the same values, whoever reads them.
      {"separate_planes",
       tiff(21, 13, 3, 8, PHOTOMETRIC_RGB, E{}, COMPRESSION_NONE, PLANARCONFIG_SEPARATE)},
      {"min_is_white", tiff(21, 13, 1, 8, PHOTOMETRIC_MINISWHITE)},
  };
  TiffSpec big_endian;
  big_endian.bits = 16;
  big_endian.big_endian = true;
  cases.push_back({"big_endian16", big_endian});
  for (int o = 1; o <= 8; ++o) {
    TiffSpec spec;
    spec.orientation = o;
    cases.push_back({"orientation", spec});
  }
  TiffSpec xmp;
  xmp.orientation = 3;
  xmp.xmp = xmp_packet(6, true);
  cases.push_back({"xmp_orientation", xmp});
  TiffSpec xmp_attribute;
  xmp_attribute.orientation = 3;
  xmp_attribute.xmp = xmp_packet(6, false);
  cases.push_back({"xmp_attribute", xmp_attribute});
  std::vector<fs::path> files, left_to_oiio;
  for (const Case& c : cases) {
    files.push_back(dir.path() / (std::to_string(files.size()) + "_" + c.name + ".tif"));
    ASSERT_TRUE(write_tiff(files.back(), c.spec)) << c.name;
    const std::string name = c.name;
    if (name == "separate_planes" || name == "min_is_white") left_to_oiio.push_back(files.back());
  }
  expect_in_process_and_same(files, "tiff", left_to_oiio);
}

TEST(WebpReader, GivesOpenImageIOsValuesForEveryKind) {
  TempDir dir;
  struct Case {
    const char* name;
    WebpSpec spec;
  };
  std::vector<Case> cases = {
      {"lossy_rgb", {}},
      {"lossy_rgba", webp(29, 17, true)},
      {"lossless_rgb", webp(29, 17, false, true)},
      {"lossless_rgba", webp(29, 17, true, true)},
      // OpenImageIO premultiplies in 8 bits: every colour with every alpha.
      {"every_pair", webp(0, 0, true, true, "", true)},
      {"exif_prefixed", webp(29, 17, false, false, exif_block(6))},
      {"exif_bare", webp(29, 17, true, false, exif_block(8, false, false))},
      {"exif_big_endian", webp(29, 17, false, true, exif_block(5, true))},
  };
  std::vector<fs::path> files;
  for (const Case& c : cases) {
    files.push_back(dir.path() / (std::to_string(files.size()) + "_" + c.name + ".webp"));
    ASSERT_TRUE(write_webp(files.back(), c.spec)) << c.name;
  }
  expect_in_process_and_same(files, "webp");
}

}  // namespace
}  // namespace stipple::imageio
