// The tone metric (stipple/metrics/tone_metric.hpp): each step of its definition has a case
// whose answer is known exactly.

#include "stipple/metrics/tone_metric.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sizing/image_writer.hpp"
#include "test_support.hpp"

namespace stipple::test {
namespace {

using metrics::DarknessMap;
using metrics::load_darkness;
using metrics::tone_metric;
using metrics::ToneError;
using metrics::ToneFigures;

DarknessMap filled(int width, int height, float d) {
  return DarknessMap{width, height, std::vector<float>(std::size_t(width) * height, d)};
}

/// A photo with varied tone and edges: a smooth ramp, a dark disc and some hash noise.
DarknessMap varied_photo(int width, int height) {
  DarknessMap m = filled(width, height, 0);
  std::uint32_t state = 12345;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      state = state * 1664525u + 1013904223u;
      const double noise = double(state >> 8) / double(1u << 24) * 0.1;
      const double dx = x - width / 2.0, dy = y - height / 2.0;
      const bool disc = dx * dx + dy * dy < 0.1 * width * height;
      m.values[std::size_t(y) * width + x] =
          float(disc ? 0.85 + noise : 0.1 + 0.6 * x / double(width) + noise);
    }
  }
  return m;
}

ToneError error_of(auto&& call) {
  try {
    call();
  } catch (const ToneError& e) {
    return e;
  }
  ADD_FAILURE() << "no ToneError";
  return ToneError("", "");
}

TEST(ToneMetric, IdenticalImagesHaveNoError) {
  const DarknessMap photo = varied_photo(80, 60);
  const ToneFigures f = tone_metric(photo, photo);
  EXPECT_EQ(f.mae, 0.0);
  EXPECT_EQ(f.bias, 0.0);
  EXPECT_EQ(f.mae_near_edges, 0.0);
  EXPECT_EQ(f.mae_elsewhere, 0.0);
  EXPECT_EQ(f.width, 80);
  EXPECT_EQ(f.height, 60);
  EXPECT_EQ(f.near_pixels + f.far_pixels, 80u * 60u);
  EXPECT_GT(f.near_pixels, 0u);
  EXPECT_GT(f.far_pixels, 0u);
}

// The Gaussian's kernel is normalized, so a uniform shift survives the blur unchanged, with
// the sign saying which side is darker.
TEST(ToneMetric, UniformShiftIsTheBias) {
  const DarknessMap photo = varied_photo(70, 50);
  for (const float shift : {0.1f, -0.05f}) {
    DarknessMap render = photo;
    for (float& v : render.values) v += shift;
    const ToneFigures f = tone_metric(photo, render);
    EXPECT_NEAR(f.bias, shift, 1e-6) << shift;
    EXPECT_NEAR(f.mae, std::abs(shift), 1e-6) << shift;
    EXPECT_NEAR(f.mae_near_edges, std::abs(shift), 1e-6) << shift;
    EXPECT_NEAR(f.mae_elsewhere, std::abs(shift), 1e-6) << shift;
  }
}

// The border repeats the edge pixel ("dcba|abcd"), under which the normalized blur keeps the
// total darkness: a black first column of 40 is 1/40 of the mean, as before the blur. (With
// "dcb|abcd", cv::BORDER_REFLECT_101, the column would count about 0.6 of its ink.)
TEST(ToneMetric, BlurMirrorsTheBorderWithTheEdgePixel) {
  DarknessMap photo = filled(40, 30, 0);
  for (int y = 0; y < 30; ++y) photo.values[y * 40] = 1.0f;
  const ToneFigures f = tone_metric(photo, filled(40, 30, 0));
  EXPECT_NEAR(f.bias, -1.0 / 40, 1e-7);
  EXPECT_NEAR(f.mae, 1.0 / 40, 1e-7);
}

// A flat photo has no gradient, so no edge seeds: every pixel is "elsewhere".
TEST(ToneMetric, WhiteAgainstBlackIsTheWholeRange) {
  const ToneFigures darker = tone_metric(filled(40, 30, 0.0f), filled(40, 30, 1.0f));
  EXPECT_EQ(darker.mae, 1.0);
  EXPECT_EQ(darker.bias, 1.0);
  EXPECT_EQ(darker.near_pixels, 0u);
  EXPECT_EQ(darker.far_pixels, 1200u);
  EXPECT_TRUE(std::isnan(darker.mae_near_edges));
  EXPECT_EQ(darker.mae_elsewhere, 1.0);
  const ToneFigures lighter = tone_metric(filled(40, 30, 1.0f), filled(40, 30, 0.0f));
  EXPECT_EQ(lighter.mae, 1.0);
  EXPECT_EQ(lighter.bias, -1.0);
}

// 30 x 10: white for x < 10, black for 10 <= x < 20, then 0.9 dark. The strong step's Sobel
// columns (9 and 10, 20 of 300 magnitudes) hold the 95th percentile, so the weak step at
// 19 | 20 seeds nothing, and "near" is the band x in [3, 16]: 14 columns.
DarknessMap two_steps() {
  DarknessMap m = filled(30, 10, 0);
  for (int y = 0; y < 10; ++y)
    for (int x = 10; x < 30; ++x) m.values[y * 30 + x] = x < 20 ? 1.0f : 0.9f;
  return m;
}

TEST(ToneMetric, NearEdgesIsTheBandAroundTheStrongestGradients) {
  const DarknessMap photo = two_steps();
  const ToneFigures same = tone_metric(photo, photo);
  EXPECT_EQ(same.near_pixels, 140u);
  EXPECT_EQ(same.far_pixels, 160u);

  // An error at x >= 25 reaches x >= 17 through the blur (radius 8): only "elsewhere".
  DarknessMap far_error = photo;
  for (int y = 0; y < 10; ++y)
    for (int x = 25; x < 30; ++x) far_error.values[y * 30 + x] -= 0.5f;
  const ToneFigures far = tone_metric(photo, far_error);
  EXPECT_EQ(far.mae_near_edges, 0.0);
  EXPECT_GT(far.mae_elsewhere, 0.05);
  EXPECT_LT(far.bias, 0.0);
  EXPECT_NEAR(far.mae * 300, far.mae_elsewhere * 160, 1e-9);

  // A white halo on the dark side of the step: worst near the edge.
  DarknessMap halo = photo;
  for (int y = 0; y < 10; ++y)
    for (int x = 10; x < 13; ++x) halo.values[y * 30 + x] = 0.0f;
  const ToneFigures h = tone_metric(photo, halo);
  EXPECT_GT(h.mae_near_edges, 3 * h.mae_elsewhere);
  EXPECT_NEAR(h.mae * 300, h.mae_near_edges * 140 + h.mae_elsewhere * 160, 1e-9);
}

// One black pixel on white: its 8 neighbours have a gradient (the pixel itself has none), and
// they are under 5% of the photo, so all 8 seed. Near = within city-block 6 of the 3 x 3
// square: max(|dx| - 1, 0) + max(|dy| - 1, 0) <= 6 around the pixel.
TEST(ToneMetric, NearEdgesIsCityBlockDistanceSix) {
  DarknessMap photo = filled(41, 41, 0);
  photo.values[20 * 41 + 20] = 1.0f;
  std::size_t expected = 0;
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x)
      expected += std::max(std::abs(x - 20) - 1, 0) + std::max(std::abs(y - 20) - 1, 0) <= 6;
  const ToneFigures f = tone_metric(photo, photo);
  EXPECT_EQ(f.near_pixels, expected);
  EXPECT_EQ(f.far_pixels, 41u * 41u - expected);
}

// The render's darkness is averaged over the area each photo pixel covers.
TEST(ToneMetric, RenderIsResizedByAreaAveraging) {
  // A 2x render of a pixel checkerboard: each 2 x 2 block holds two black pixels.
  DarknessMap checker = filled(64, 48, 0);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) checker.values[y * 64 + x] = float((x + y) % 2);
  const ToneFigures half = tone_metric(filled(32, 24, 0.5f), checker);
  EXPECT_NEAR(half.mae, 0.0, 1e-6);
  EXPECT_NEAR(half.bias, 0.0, 1e-6);
  EXPECT_EQ(half.width, 32);
  EXPECT_EQ(half.height, 24);

  // A 3x render with a black line every third column: 1/3 by area (a bilinear resize would
  // sample only the white middle columns, nearest neighbour one column of three).
  DarknessMap lines = filled(90, 60, 0);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 90; x += 3) lines.values[y * 90 + x] = 1.0f;
  const ToneFigures third = tone_metric(filled(30, 20, 1.0f / 3.0f), lines);
  EXPECT_NEAR(third.mae, 0.0, 1e-6);

  // The 2x2 blocks of a 2x render of a pixel checkerboard go back to the checkerboard.
  DarknessMap photo = filled(32, 24, 0), blocks = filled(64, 48, 0);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) photo.values[y * 32 + x] = float((x + y) % 2);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) blocks.values[y * 64 + x] = float((x / 2 + y / 2) % 2);
  EXPECT_NEAR(tone_metric(photo, blocks).mae, 0.0, 1e-6);
}

TEST(ToneMetric, RenderOfAnotherAspectIsResizedToThePhoto) {
  const DarknessMap photo = varied_photo(50, 30);
  const ToneFigures f = tone_metric(photo, filled(101, 61, 0.25f));
  EXPECT_EQ(f.width, 50);
  EXPECT_EQ(f.height, 30);
  EXPECT_EQ(f.near_pixels + f.far_pixels, 1500u);
  EXPECT_GT(f.mae, 0.0);
}

TEST(ToneMetric, LumaOfSrgbValues) {
  TempDir dir;
  // Red, green, blue, and the 8-bit gray 51 (0.2).
  const std::vector<float> px = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2f, 0.2f, 0.2f};
  write_test_image(dir / "rgb.png", 4, 1, 3, px);
  const DarknessMap m = load_darkness(dir / "rgb.png");
  ASSERT_EQ(m.width, 4);
  ASSERT_EQ(m.height, 1);
  EXPECT_NEAR(m.values[0], 1 - 0.299, 1e-6);
  EXPECT_NEAR(m.values[1], 1 - 0.587, 1e-6);
  EXPECT_NEAR(m.values[2], 1 - 0.114, 1e-6);
  EXPECT_NEAR(m.values[3], 0.8, 1e-6);

  write_test_image(dir / "gray.png", 2, 1, 1, {0.0f, 0.4f});
  const DarknessMap g = load_darkness(dir / "gray.png");
  EXPECT_NEAR(g.values[0], 1.0, 1e-6);
  EXPECT_NEAR(g.values[1], 0.6, 1e-6);
}

TEST(ToneMetric, AlphaIsCompositedOverWhite) {
  TempDir dir;
  // Black transparent, black opaque, black at alpha 0.6 (153/255), red opaque at 0.2.
  const std::vector<float> px = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0.6f, 1, 0, 0, 0.2f};
  write_test_image(dir / "rgba.png", 4, 1, 4, px);
  const DarknessMap m = load_darkness(dir / "rgba.png");
  EXPECT_NEAR(m.values[0], 0.0, 1e-6);
  EXPECT_NEAR(m.values[1], 1.0, 1e-6);
  EXPECT_NEAR(m.values[2], 0.6, 1e-6);
  EXPECT_NEAR(m.values[3], 0.2 * (1 - 0.299), 1e-6);

  write_test_image(dir / "ga.png", 2, 1, 2, {0.0f, 0.4f, 0.4f, 1.0f});  // gray + alpha
  const DarknessMap ga = load_darkness(dir / "ga.png");
  EXPECT_NEAR(ga.values[0], 0.4, 1e-6);
  EXPECT_NEAR(ga.values[1], 0.6, 1e-6);

  // A fully transparent render over white measures as white.
  write_test_image(dir / "white.png", 20, 10, 1, std::vector<float>(200, 1.0f));
  std::vector<float> clear(20 * 10 * 4, 0.0f);
  write_test_image(dir / "clear.png", 20, 10, 4, clear);
  EXPECT_EQ(tone_metric(dir / "white.png", dir / "clear.png").mae, 0.0);
}

// A 3 x 2 image with one marked pixel at stored (0, 0); where it shows after each
// orientation, and the displayed size.
TEST(ToneMetric, ExifOrientationIsApplied) {
  struct Case {
    int orientation, width, height, x, y;
  };
  const Case cases[] = {{1, 3, 2, 0, 0}, {2, 3, 2, 2, 0}, {3, 3, 2, 2, 1}, {4, 3, 2, 0, 1},
                        {5, 2, 3, 0, 0}, {6, 2, 3, 1, 0}, {7, 2, 3, 1, 2}, {8, 2, 3, 0, 2}};
  TempDir dir;
  std::vector<float> px(6, 1.0f);
  px[0] = 0.0f;
  for (const Case& c : cases) {
    const auto path = dir / (std::to_string(c.orientation) + ".tif");
    write_test_image(path, 3, 2, 1, px, OIIO::TypeDesc::UINT8, c.orientation);
    const DarknessMap m = load_darkness(path);
    ASSERT_EQ(m.width, c.width) << c.orientation;
    ASSERT_EQ(m.height, c.height) << c.orientation;
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x)
        EXPECT_EQ(m.at(x, y), (x == c.x && y == c.y) ? 1.0f : 0.0f)
            << "orientation " << c.orientation << " at " << x << "," << y;
  }
}

TEST(ToneMetric, FilesThatAreNotImagesNameTheFile) {
  TempDir dir;
  const auto missing = dir / "missing.png";
  EXPECT_EQ(std::string(error_of([&] { load_darkness(missing); }).what()),
            missing.string() + ": no such file");
  write_file(dir / "empty.png", "");
  EXPECT_EQ(std::string(error_of([&] { load_darkness(dir / "empty.png"); }).what()),
            (dir / "empty.png").string() + ": empty file");
  write_file(dir / "text.png", "not a picture at all\n");
  const std::string text = error_of([&] { load_darkness(dir / "text.png"); }).what();
  EXPECT_EQ(text.rfind((dir / "text.png").string() + ": ", 0), 0u) << text;
  EXPECT_EQ(std::string(error_of([&] { load_darkness(dir.path()); }).what()),
            dir.path().string() + ": is a folder, not an image");

  // Through the two-file call, each file is named: the photo first, then the render.
  write_test_image(dir / "ok.png", 4, 4, 1, std::vector<float>(16, 0.5f));
  EXPECT_EQ(std::string(error_of([&] { tone_metric(dir / "ok.png", missing); }).what()),
            missing.string() + ": no such file");
  EXPECT_EQ(std::string(error_of([&] { tone_metric(missing, dir / "ok.png"); }).what()),
            missing.string() + ": no such file");
}

TEST(ToneMetric, EmptyOrMismatchedMapsAreErrors) {
  const DarknessMap ok = filled(4, 4, 0.5f);
  EXPECT_EQ(std::string(error_of([&] { tone_metric(DarknessMap{}, ok); }).what()),
            "photo: empty image");
  EXPECT_EQ(std::string(error_of([&] { tone_metric(ok, DarknessMap{}); }).what()),
            "render: empty image");
  DarknessMap short_map = ok;
  short_map.values.pop_back();
  EXPECT_EQ(std::string(error_of([&] { tone_metric(ok, short_map); }).what()),
            "render: 15 values for 4 x 4 pixels");
}

}  // namespace
}  // namespace stipple::test
