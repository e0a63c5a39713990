// The default style's tone through the real CLI (issue 15's synthetic targets): flat patches
// print their darkness, white has no dot and black is nearly solid, and a disc keeps its
// surroundings (no white halo around a white disc on black, no dark rim around a black disc
// on white). Darkness is 1 - the PNG's gray (8-bit sRGB values), as `stipple tone` reads it.

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "image_writer.hpp"
#include "test_support.hpp"

namespace stipple::test {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

struct Raster {
  int width = 0, height = 0;
  std::vector<float> darkness;  // 1 - gray, row-major
};

Raster read_darkness(const fs::path& path) {
  OIIO::ImageBuf image(path.string());
  EXPECT_TRUE(image.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << path;
  Raster r{image.spec().width, image.spec().height, {}};
  std::vector<float> pixels(std::size_t(r.width) * r.height * image.nchannels());
  image.get_pixels(image.roi(), OIIO::TypeDesc::FLOAT, pixels.data());
  r.darkness.resize(std::size_t(r.width) * r.height);
  for (std::size_t i = 0; i < r.darkness.size(); ++i)
    r.darkness[i] = 1.0f - pixels[i * image.nchannels()];
  return r;
}

class Tone : public ::testing::Test {
 protected:
  TempDir dir;
  // Renders a gray photo (values are 8-bit sRGB gray) with the default style, no edges unless
  // asked; the page is the default 200 mm at 300 dpi.
  Raster render(const std::vector<float>& gray, int width, int height,
                const std::string& extra = "") {
    write_test_image(dir / "in.png", width, height, 1, gray);
    const auto r = run_stipple("render -q " + q(dir / "in.png") + " -o " + q(dir / "out.png") +
                               " --points " + q(dir / "out.csv") + " " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return read_darkness(dir / "out.png");
  }
};

TEST_F(Tone, FlatPatchesPrintTheirDarkness) {
  const int size = 96;
  for (const double d : {0.0, 0.10, 0.25, 0.50, 0.75, 0.90, 1.00}) {
    // The nearest 8-bit gray: the darkness the photo really has.
    const float gray = std::round(float(1.0 - d) * 255.0f) / 255.0f;
    const Raster r = render(std::vector<float>(size * size, gray), size, size, "--no-edges");
    double sum = 0;
    for (const float v : r.darkness) sum += v;
    const double ink = sum / double(r.darkness.size());
    EXPECT_NEAR(ink, 1.0 - gray, 0.03) << "darkness " << d;
    if (d == 1.0) {
      EXPECT_GE(ink, 0.90);
    }
    if (d == 0.0) {
      EXPECT_EQ(ink, 0.0) << "a white photo has no dot";
    }
  }
  // The points file keeps the samples, which carry the guarantees, white or not.
  EXPECT_GT(read_file(dir / "out.csv").size(), 1000u);
}

// The ink in the ring 1..4 photo pixels outside a disc of radius 10 px at the centre of a
// 64 x 64 photo, read from the render.
double ring_ink(const Raster& r, int photo_size) {
  const double scale = double(r.width) / photo_size;  // render px per photo px
  const double c = photo_size / 2.0;
  double sum = 0;
  std::size_t n = 0;
  for (int y = 0; y < r.height; ++y) {
    for (int x = 0; x < r.width; ++x) {
      const double d = std::hypot((x + 0.5) / scale - c, (y + 0.5) / scale - c);
      if (d >= 11 && d <= 14) {
        sum += r.darkness[std::size_t(y) * r.width + x];
        ++n;
      }
    }
  }
  return sum / double(n);
}

std::vector<float> disc(int size, float inside, float outside) {
  std::vector<float> gray(std::size_t(size) * size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      int hits = 0;  // 4 x 4 samples a pixel: an antialiased disc
      for (int k = 0; k < 16; ++k)
        hits +=
            std::hypot(x + (k % 4 + 0.5) / 4 - size / 2.0, y + (k / 4 + 0.5) / 4 - size / 2.0) < 10;
      gray[std::size_t(y) * size + x] = outside + (inside - outside) * hits / 16.0f;
    }
  }
  return gray;
}

TEST_F(Tone, NoHaloAroundAWhiteDiscOnBlack) {
  const int size = 64;
  EXPECT_GE(ring_ink(render(disc(size, 1.0f, 0.0f), size, size), size), 0.85);
  // The paper's own settings leave the halo this issue removes.
  EXPECT_LT(ring_ink(render(disc(size, 1.0f, 0.0f), size, size, "--style paper"), size), 0.85);
}

TEST_F(Tone, NoRimAroundABlackDiscOnWhite) {
  const int size = 64;
  EXPECT_LE(ring_ink(render(disc(size, 0.0f, 1.0f), size, size), size), 0.05);
}

}  // namespace
}  // namespace stipple::test
