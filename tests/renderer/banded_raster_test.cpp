// The raster writer draws a large page in bands of rows (writer_common.hpp): the dots must be
// those of the page drawn whole, byte for byte, for any band height, the strokes within a
// level, ordinary pages drawn whole, and the PNG's memory must not grow with the page.

#include <sys/resource.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "png.hpp"
#include "stipple/renderer/writers.hpp"
#include "test_support.hpp"
#include "writer_common.hpp"

namespace stipple::renderer {
namespace {

namespace fs = std::filesystem;
namespace OIIO = OIIO_NAMESPACE;
using test::read_file;
using test::TempDir;

// A tall picture (20 x 400 drawing units on a 20 x 400 mm page at 200 dpi: 157 x 3150 px,
// 50 bands of 64 rows) of dots of radius `radius` (a few much larger ones, across several
// bands) and long zigzag edges that cross bands up and down.
Drawing tall_drawing(double radius, std::size_t inks, std::uint64_t seed = 12345,
                     double stroke_width = 0.3) {
  Drawing d;
  d.width = 20;
  d.height = 400;
  std::uint64_t state = seed;
  const auto uniform = [&state] {  // SplitMix64 to [0, 1)
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1p-53;
  };
  for (int i = 0; i < 6000; ++i) {
    const double r = radius * (0.5 + uniform());
    d.dots.push_back({20 * uniform(), 400 * uniform(), r, std::uint16_t(i % inks)});
  }
  for (int i = 0; i < 8; ++i)  // 2.5 to 20 units: across up to seven bands
    d.dots.push_back({20 * uniform(), 400 * uniform(), 2.5 * (i + 1), std::uint16_t(i % inks)});
  for (int k = 0; k < 12; ++k) {
    Stroke s;
    for (int i = 0; i < 40; ++i) s.push_back({20 * uniform(), 400 * uniform()});
    d.strokes.push_back(s);
  }
  d.strokes.push_back({{-5, -5}, {25, 405}});  // from outside the page to outside it
  for (int k = 0; k < 6; ++k) {  // horizontal ones along band edges (64 rows: 8.128 units)
    const double y = 8.128 * (k + 1) + 0.05 * (k - 3);
    d.strokes.push_back({{1, y}, {10, y}, {19, y + 0.01 * k}});
  }
  d.stroke_width = stroke_width;
  if (inks > 1) {
    d.inks = {{"a", {0.1, 0.2, 0.7}}, {"b", {0.8, 0.1, 0.1}}, {"c", {0.2, 0.6, 0.2}}};
    d.inks.resize(inks);
  }
  d.metadata = {{"stipple:seed", "1"}};
  return d;
}

struct Variant {
  const char* name;
  double radius;  // drawing units: 0.5 (3.9 px, one sub-pixel) or 0.12 (0.9 px, 4 x 4)
  std::size_t inks;
  DotShape shape;
  bool transparent;
  Color paper;
  bool overprint = false;
};

constexpr Variant kVariants[] = {
    {"gray, large dots", 0.5, 1, DotShape::circle, false, {1, 1, 1}},
    {"gray, small dots on sub-pixels", 0.12, 1, DotShape::circle, false, {1, 1, 1}},
    {"colour, large dots", 0.5, 3, DotShape::circle, false, {1, 1, 0.9}},
    {"colour, small dots", 0.12, 2, DotShape::circle, false, {1, 1, 1}},
    {"transparent, squares", 0.4, 2, DotShape::square, true, {1, 1, 1}},
    {"one ink on transparent paper", 0.2, 1, DotShape::circle, true, {1, 1, 1}},
    {"overprinted, large dots", 1.0, 3, DotShape::circle, false, {1, 1, 0.9}, true},
    {"overprinted, small dots on transparent paper", 0.12, 3, DotShape::circle, true, {1, 1, 1},
     true},
};

Page tall_page(const Variant& v) {
  return Page{.width_mm = 20,
              .height_mm = 400,
              .dpi = 200,
              .ink = {0.3, 0.3, 0.3},
              .paper = v.paper,
              .transparent_paper = v.transparent};
}

// 8-bit samples of a PNG or TIFF.
std::vector<unsigned char> samples(const fs::path& file) {
  auto in = OIIO::ImageInput::open(file.string());
  EXPECT_TRUE(in) << file;
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<unsigned char> v(std::size_t(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, v.data()));
  return v;
}

// The dots of a band are those of the page drawn whole, byte for byte, in every raster mode
// (A8 coverage, RGB24, ARGB32; one sub-pixel or 4 x 4) and for any band height.
TEST(BandedRaster, DotsHaveTheBytesOfThePageDrawnWhole) {
  TempDir dir;
  for (const Variant& v : kVariants) {
    SCOPED_TRACE(v.name);
    Drawing d = tall_drawing(v.radius, v.inks);
    d.shape = v.shape;
    d.overprint = v.overprint;
    d.strokes.clear();
    const Page page = tall_page(v);
    ASSERT_EQ(raster_size(page).height, 3150);
    detail::write_raster(d, page, dir / "whole.png", 1 << 30);
    const std::string whole = read_file(dir / "whole.png");
    ASSERT_GT(whole.size(), 1000u);
    for (const int rows : {64, 100, 192, 256, 3072}) {
      detail::write_raster(d, page, dir / "banded.png", rows);
      EXPECT_TRUE(read_file(dir / "banded.png") == whole) << rows << " rows a band";
    }
  }
}

// Cairo's strokes across bands: a level at most, in a few pixels (writer_common.hpp).
TEST(BandedRaster, StrokesDifferByALevelAtMostInAFewPixels) {
  TempDir dir;
  std::size_t differ = 0, total = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const Variant& v : kVariants) {
      SCOPED_TRACE(v.name);
      Drawing d = tall_drawing(v.radius, v.inks, seed, 0.1 * double(seed));
      d.shape = v.shape;
      const Page page = tall_page(v);
      detail::write_raster(d, page, dir / "whole.png", 1 << 30);
      const std::vector<unsigned char> whole = samples(dir / "whole.png");
      for (const int rows : {64, 192}) {
        detail::write_raster(d, page, dir / "banded.png", rows);
        const std::vector<unsigned char> banded = samples(dir / "banded.png");
        ASSERT_EQ(banded.size(), whole.size());
        for (std::size_t i = 0; i < whole.size(); ++i) {
          EXPECT_LE(std::abs(int(banded[i]) - int(whole[i])), 1) << i;
          differ += banded[i] != whole[i];
        }
        total += whole.size();
      }
    }
  }
  EXPECT_LT(double(differ), 5e-5 * double(total)) << differ << " of " << total;
}

// A page within whole_raster_bytes is drawn whole, as before bands existed.
TEST(BandedRaster, OrdinaryPagesAreDrawnWhole) {
  const Drawing d = tall_drawing(0.5, 2);
  const Page page = tall_page(kVariants[2]);
  TempDir dir;
  detail::write_raster(d, page, dir / "whole.png", 1 << 30);
  write_drawing(d, page, dir / "default.png", OutputFormat::raster);
  EXPECT_TRUE(read_file(dir / "default.png") == read_file(dir / "whole.png"));
}

// The raster formats that OpenImageIO writes get the same pixels from the bands.
TEST(BandedRaster, TiffHasThePixelsOfThePageDrawnWhole) {
  Drawing d = tall_drawing(0.12, 2);
  d.strokes.clear();
  const Page page{.width_mm = 20, .height_mm = 400, .dpi = 200};
  TempDir dir;
  detail::write_raster(d, page, dir / "whole.tif", 1 << 30);
  detail::write_raster(d, page, dir / "banded.tif", 64);
  // Pixels, not bytes: the TIFF writer records the time of writing.
  const std::vector<unsigned char> whole = samples(dir / "whole.tif");
  EXPECT_GT(whole.size(), 100'000u);
  EXPECT_TRUE(samples(dir / "banded.tif") == whole);
}

// The IDAT chunks of a PNG, joined: its zlib stream.
std::string idat_stream(const std::string& png) {
  std::string stream;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::size_t length =
        std::size_t(std::uint8_t(png[at])) << 24 | std::size_t(std::uint8_t(png[at + 1])) << 16 |
        std::size_t(std::uint8_t(png[at + 2])) << 8 | std::size_t(std::uint8_t(png[at + 3]));
    if (png.compare(at + 4, 4, "IDAT") == 0) stream += png.substr(at + 8, length);
    at += 12 + length;
  }
  return stream;
}

// The PNG's bands are drawn and deflated side by side (png.hpp): the same bytes at any number
// of threads, whether the page is drawn whole or in bands, and one zlib stream that inflates,
// its Adler-32 checked, to exactly the page's rows, each unfiltered.
TEST(BandedRaster, PngHasTheSameBytesAtAnyThreadCount) {
  TempDir dir;
  for (const Variant& v : {kVariants[0], kVariants[3], kVariants[4]}) {
    SCOPED_TRACE(v.name);
    Drawing d = tall_drawing(v.radius, v.inks);
    d.shape = v.shape;
    const Page page = tall_page(v);
    const RasterSize size = raster_size(page);
    ASSERT_GT(size.height, 10 * png::band_rows);
    for (const int rows : {1 << 30, 64}) {
      std::string first;
      for (const int threads : {1, 2, 4}) {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                        std::size_t(threads));
        detail::write_raster(d, page, dir / "page.png", rows);
        const std::string bytes = read_file(dir / "page.png");
        if (first.empty()) {
          first = bytes;
        } else {
          EXPECT_TRUE(bytes == first) << threads << " threads, " << rows << " rows a band";
        }
      }
      const std::string stream = idat_stream(first);
      const int channels = v.inks == 1 && !v.transparent ? 1 : v.transparent ? 4 : 3;
      const std::size_t row_bytes = 1 + std::size_t(size.width) * std::size_t(channels);
      std::vector<unsigned char> raw(row_bytes * std::size_t(size.height) + 1);
      uLongf length = uLongf(raw.size());
      ASSERT_EQ(uncompress(raw.data(), &length, reinterpret_cast<const Bytef*>(stream.data()),
                           uLong(stream.size())),
                Z_OK);
      ASSERT_EQ(length, row_bytes * std::size_t(size.height));
      for (int y = 0; y < size.height; ++y) ASSERT_EQ(raw[row_bytes * std::size_t(y)], 0) << y;
    }
  }
}

long peak_resident_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// A colour page of 4000 x 32000 px: drawn whole, Cairo's RGB24 pixels alone are 512 MB. The
// PNG writer holds a band: the process's peak resident set grows by far less than the page.
TEST(BandedRaster, PngOfATallPageKeepsItsMemoryBounded) {
  Drawing d;
  d.width = 100;
  d.height = 800;
  for (int j = 0; j < 800; j += 4)
    for (int i = 0; i < 100; i += 4)
      d.dots.push_back({i + 2.0, j + 2.0, 1.5, std::uint16_t((i + j) % 8 == 0)});
  d.inks = {{"blue", {0.1, 0.2, 0.7}}, {"red", {0.8, 0.1, 0.1}}};
  d.strokes.push_back({{0, 0}, {100, 800}});
  const Page page{.width_mm = 101.6, .height_mm = 812.8, .dpi = 1000};
  ASSERT_EQ(raster_size(page).width, 4000);
  ASSERT_EQ(raster_size(page).height, 32000);
  TempDir dir;
  const long before = peak_resident_kb();
  write_drawing(d, page, dir / "tall.png", OutputFormat::raster);
  const long grown_mb = (peak_resident_kb() - before) / 1024;
  EXPECT_LT(grown_mb, 100) << "the page's pixels are 512 MB";
  EXPECT_GT(fs::file_size(dir / "tall.png"), 10000u);
}

// PNG is streamed, so only Cairo's side limit bounds it; the other formats hold the raster.
TEST(BandedRaster, OnlyPngGoesPastTheWholeRasterLimit) {
  EXPECT_EQ(max_raster_pixels_for("a.png"), std::uint64_t(max_raster_side) * max_raster_side);
  EXPECT_EQ(max_raster_pixels_for("a.PNG"), std::uint64_t(max_raster_side) * max_raster_side);
  EXPECT_EQ(max_raster_pixels_for("a.tif"), max_raster_pixels);
  // A0 at 600 dpi: 19866 x 28087 px.
  const Page a0{.width_mm = 841, .height_mm = 1189, .dpi = 600};
  const RasterSize size = raster_size(a0);
  EXPECT_EQ(size.width, 19866);
  EXPECT_EQ(size.height, 28087);
  EXPECT_LE(std::uint64_t(size.width) * size.height, max_raster_pixels_for("poster.png"));
  EXPECT_GT(std::uint64_t(size.width) * size.height, max_raster_pixels_for("poster.tif"));
}

}  // namespace
}  // namespace stipple::renderer
