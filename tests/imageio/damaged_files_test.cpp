// A truncated or corrupt PNG, JPEG, TIFF or WebP file fails with a one-line reason, through
// the in-process readers, and prints nothing.

#include <gtest/gtest.h>
#include <png.h>

#include <functional>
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
using test_decode::file_bytes;
using test_decode::write_bytes;

/// The reason a file fails with: from opening, or from reading every row; empty when the
/// whole image decodes.
std::string failure_of(const fs::path& file) {
  std::string problem;
  auto in = open_checked_image(file, {}, problem);
  if (!in) return problem.empty() ? "(no reason given)" : problem;
  const ImageHeader& h = in->header();
  std::vector<float> values(std::size_t(h.width) * h.height * h.channels);
  const bool ok = h.tiled ? in->read_all(values.data()) : in->read_rows(0, h.height, values.data());
  if (ok) return "";
  const std::string reason = in->error();
  return reason.empty() ? "(no reason given)" : reason;
}

void write_png_file(const fs::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_TRUE(f);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_FALSE(setjmp(png_jmpbuf(png)));
  png_init_io(png, f);
  png_set_IHDR(png, info, 64, 64, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const auto samples = test_samples(64, 64, 3, 255);
  std::vector<png_byte> row(64 * 3);
  for (int y = 0; y < 64; ++y) {
    for (std::size_t k = 0; k < row.size(); ++k) row[k] = png_byte(samples[y * row.size() + k]);
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

struct Format {
  const char* extension;
  std::function<void(const fs::path&)> write;
  /// Offsets into the file's data (past the headers) to overwrite with `garbage`, in a way
  /// the format's checks detect: a CRC (PNG), a marker where entropy-coded data must be
  /// (JPEG), an impossible LZW code (TIFF), a broken lossless bit stream (WebP).
  std::string garbage;
};

std::vector<Format> formats() {
  return {
      {"png", write_png_file, "\x12\x34\x56\x78"},
      {"jpg",
       [](const fs::path& p) {
         JpegSpec spec;
         spec.width = spec.height = 64;
         ASSERT_TRUE(write_jpeg(p, spec));
       },
       std::string("\xff\xd9\xff\xd9", 4)},
      {"tif",
       [](const fs::path& p) {
         TiffSpec spec;
         spec.width = spec.height = 64;
         spec.compression = COMPRESSION_LZW;
         spec.rows_per_strip = 64;
         ASSERT_TRUE(write_tiff(p, spec));
       },
       std::string(64, '\xff')},
      {"webp",
       [](const fs::path& p) {
         WebpSpec spec;
         spec.width = spec.height = 64;
         spec.lossless = true;
         ASSERT_TRUE(write_webp(p, spec));
       },
       std::string(64, '\xff')},
  };
}

void expect_one_line_failure(const fs::path& file, const std::string& what) {
  const std::string reason = failure_of(file);
  EXPECT_FALSE(reason.empty()) << what << " decoded without an error";
  EXPECT_EQ(reason.find('\n'), std::string::npos) << what << ": " << reason;
  EXPECT_EQ(reason.find("no reason"), std::string::npos) << what;
}

TEST(DamagedFiles, TruncatedFilesFailWithAReason) {
  TempDir dir;
  testing::internal::CaptureStderr();
  for (const Format& f : formats()) {
    const fs::path whole = dir / (std::string("whole.") + f.extension);
    f.write(whole);
    EXPECT_EQ(failure_of(whole), "") << f.extension;
    const std::string bytes = file_bytes(whole);
    for (std::size_t keep : {std::size_t(12), std::size_t(20), std::size_t(40), bytes.size() / 3,
                             bytes.size() / 2, bytes.size() * 9 / 10}) {
      const fs::path cut = dir / (std::string("cut.") + f.extension);
      write_bytes(cut, bytes.substr(0, keep));
      expect_one_line_failure(cut, std::string(f.extension) + " cut to " + std::to_string(keep));
    }
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  // Every cut keeps the signature: the in-process reader, not OpenImageIO, reports it.
  EXPECT_FALSE(openimageio_loaded()) << "a damaged file was handed to OpenImageIO";
}

TEST(DamagedFiles, CorruptDataFailsWithAReason) {
  TempDir dir;
  testing::internal::CaptureStderr();
  for (const Format& f : formats()) {
    const fs::path whole = dir / (std::string("whole.") + f.extension);
    f.write(whole);
    std::string bytes = file_bytes(whole);
    // Past the headers (the first few hundred bytes), before the trailer.
    const std::size_t at = std::max<std::size_t>(bytes.size() / 2, 400);
    ASSERT_LT(at + f.garbage.size(), bytes.size()) << f.extension;
    bytes.replace(at, f.garbage.size(), f.garbage);
    const fs::path bad = dir / (std::string("bad.") + f.extension);
    write_bytes(bad, bytes);
    expect_one_line_failure(bad, std::string("corrupt ") + f.extension);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(DamagedFiles, NotAnImageOfTheFormatItClaims) {
  TempDir dir;
  testing::internal::CaptureStderr();
  // The signature of each format followed by nonsense.
  for (const std::string& start :
       {std::string("\x89PNG\r\n\x1a\n", 8), std::string("\xff\xd8\xff\xe0", 4),
        std::string("II*\0", 4), std::string("MM\0*", 4), std::string("RIFF\0\0\0\0WEBP", 12)}) {
    const fs::path file = dir / "fake.img";
    write_bytes(file, start + std::string(100, 'x'));
    expect_one_line_failure(file, "fake " + start.substr(0, 4));
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace stipple::imageio
