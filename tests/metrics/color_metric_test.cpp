// The colour error (stipple/metrics/color_metric.hpp): DE2000 against Sharma's published test
// data, the CIELAB conversion against known values, and each step of the metric's definition
// on a case whose answer is known.

#include "stipple/metrics/color_metric.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sizing/image_writer.hpp"
#include "test_support.hpp"

namespace stipple::test {
namespace {

using metrics::color_error;
using metrics::ColorFigures;
using metrics::delta_e_2000;
using metrics::Lab;
using metrics::load_rgb;
using metrics::RgbMap;
using metrics::srgb_to_lab;
using metrics::ToneError;

struct Rgb {
  float r, g, b;
};

RgbMap filled(int width, int height, Rgb c) {
  RgbMap m{width, height, {}};
  for (int i = 0; i < width * height; ++i) m.values.insert(m.values.end(), {c.r, c.g, c.b});
  return m;
}

void set(RgbMap& m, int x, int y, Rgb c) {
  const std::size_t i = 3 * (std::size_t(y) * std::size_t(m.width) + std::size_t(x));
  m.values[i] = c.r;
  m.values[i + 1] = c.g;
  m.values[i + 2] = c.b;
}

/// A photo with varied colour: hue across, lightness down, and some hash noise.
RgbMap varied_photo(int width, int height) {
  RgbMap m = filled(width, height, {0, 0, 0});
  std::uint32_t state = 12345;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      state = state * 1664525u + 1013904223u;
      const float noise = float(state >> 8) / float(1u << 24) * 0.1f;
      const float u = float(x) / float(width), v = float(y) / float(height);
      set(m, x, y, {0.1f + 0.8f * u + noise, 0.2f + 0.6f * v, 0.9f - 0.7f * u * v + noise});
    }
  }
  return m;
}

double delta_e_of(Rgb first, Rgb second) {
  return delta_e_2000(srgb_to_lab(first.r, first.g, first.b),
                      srgb_to_lab(second.r, second.g, second.b));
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

// Table 1 of Sharma, Wu & Dalal (2005): L1 a1 b1, L2 a2 b2, and DE2000 to 4 decimals. The pairs
// probe the hue-angle wrap-around of the mean hue and of the hue difference, neutral colours
// and the blue-region rotation term.
struct SharmaPair {
  Lab first, second;
  double delta_e;
};
const SharmaPair kSharma[] = {
    {{50.0000, 2.6772, -79.7751}, {50.0000, 0.0000, -82.7485}, 2.0425},
    {{50.0000, 3.1571, -77.2803}, {50.0000, 0.0000, -82.7485}, 2.8615},
    {{50.0000, 2.8361, -74.0200}, {50.0000, 0.0000, -82.7485}, 3.4412},
    {{50.0000, -1.3802, -84.2814}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, -1.1848, -84.8006}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, -0.9009, -85.5211}, {50.0000, 0.0000, -82.7485}, 1.0000},
    {{50.0000, 0.0000, 0.0000}, {50.0000, -1.0000, 2.0000}, 2.3669},
    {{50.0000, -1.0000, 2.0000}, {50.0000, 0.0000, 0.0000}, 2.3669},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0009}, 7.1792},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0010}, 7.1792},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0011}, 7.2195},
    {{50.0000, 2.4900, -0.0010}, {50.0000, -2.4900, 0.0012}, 7.2195},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0009, -2.4900}, 4.8045},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0010, -2.4900}, 4.8045},
    {{50.0000, -0.0010, 2.4900}, {50.0000, 0.0011, -2.4900}, 4.7461},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 0.0000, -2.5000}, 4.3065},
    {{50.0000, 2.5000, 0.0000}, {73.0000, 25.0000, -18.0000}, 27.1492},
    {{50.0000, 2.5000, 0.0000}, {61.0000, -5.0000, 29.0000}, 22.8977},
    {{50.0000, 2.5000, 0.0000}, {56.0000, -27.0000, -3.0000}, 31.9030},
    {{50.0000, 2.5000, 0.0000}, {58.0000, 24.0000, 15.0000}, 19.4535},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.1736, 0.5854}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.2972, 0.0000}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 1.8634, 0.5757}, 1.0000},
    {{50.0000, 2.5000, 0.0000}, {50.0000, 3.2592, 0.3350}, 1.0000},
    {{60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}, 1.2644},
    {{63.0109, -31.0961, -5.8663}, {62.8187, -29.7946, -4.0864}, 1.2630},
    {{61.2901, 3.7196, -5.3901}, {61.4292, 2.2480, -4.9620}, 1.8731},
    {{35.0831, -44.1164, 3.7933}, {35.0232, -40.0716, 1.5901}, 1.8645},
    {{22.7233, 20.0904, -46.6940}, {23.0331, 14.9730, -42.5619}, 2.0373},
    {{36.4612, 47.8580, 18.3852}, {36.2715, 50.5065, 21.2231}, 1.4146},
    {{90.8027, -2.0831, 1.4410}, {91.1528, -1.6435, 0.0447}, 1.4441},
    {{90.9257, -0.5406, -0.9208}, {88.6381, -0.8985, -0.7239}, 1.5381},
    {{6.7747, -0.2908, -2.4247}, {5.8714, -0.0985, -2.2286}, 0.6377},
    {{2.0776, 0.0795, -1.1350}, {0.9033, -0.0636, -0.5514}, 0.9082},
};

TEST(DeltaE2000, SharmasTestDataToFourDecimals) {
  int pair = 1;
  for (const SharmaPair& p : kSharma) {
    EXPECT_NEAR(delta_e_2000(p.first, p.second), p.delta_e, 5e-5) << "pair " << pair;
    // The formula is symmetric (the published pairs 7 and 8 are one pair swapped).
    EXPECT_NEAR(delta_e_2000(p.second, p.first), p.delta_e, 5e-5) << "pair " << pair << " swapped";
    ++pair;
  }
  EXPECT_EQ(pair, 35);
}

TEST(DeltaE2000, EqualColoursDifferByZero) {
  for (const SharmaPair& p : kSharma) EXPECT_EQ(delta_e_2000(p.first, p.first), 0.0);
  EXPECT_EQ(delta_e_2000(Lab{0, 0, 0}, Lab{0, 0, 0}), 0.0);
}

// Lightness alone: DE2000 is |dL| / SL, where SL = 1 + 0.015 (Lm - 50)^2 / sqrt(20 + (Lm - 50)^2)
// at the mean lightness Lm: 1 at Lm = 50.
TEST(DeltaE2000, GrayLightnessDifference) {
  EXPECT_NEAR(delta_e_2000(Lab{40, 0, 0}, Lab{60, 0, 0}), 20.0, 1e-12);
  EXPECT_NEAR(delta_e_2000(Lab{60, 0, 0}, Lab{80, 0, 0}), 20 / (1 + 6 / std::sqrt(420.0)), 1e-12);
}

TEST(SrgbToLab, PrimariesAndWhite) {
  const Lab white = srgb_to_lab(1, 1, 1);
  EXPECT_NEAR(white.L, 100, 1e-4);
  EXPECT_NEAR(white.a, 0, 1e-4);
  EXPECT_NEAR(white.b, 0, 1e-4);
  const Lab black = srgb_to_lab(0, 0, 0);
  EXPECT_EQ(black.L, 0);
  EXPECT_EQ(black.a, 0);
  EXPECT_EQ(black.b, 0);
  // Values of Lindbloom's calculator (sRGB, D65, no adaptation).
  const Lab red = srgb_to_lab(1, 0, 0);
  EXPECT_NEAR(red.L, 53.2408, 1e-3);
  EXPECT_NEAR(red.a, 80.0925, 1e-3);
  EXPECT_NEAR(red.b, 67.2032, 1e-3);
  const Lab green = srgb_to_lab(0, 1, 0);
  EXPECT_NEAR(green.L, 87.7347, 1e-3);
  EXPECT_NEAR(green.a, -86.1827, 1e-3);
  EXPECT_NEAR(green.b, 83.1793, 1e-3);
  const Lab blue = srgb_to_lab(0, 0, 1);
  EXPECT_NEAR(blue.L, 32.2970, 1e-3);
  EXPECT_NEAR(blue.a, 79.1875, 1e-3);
  EXPECT_NEAR(blue.b, -107.8602, 1e-3);
  // Gray is neutral at every level; 8-bit 119 is about L* = 50 (Y = 0.1842).
  for (const double v : {0.01, 0.04045, 0.2, 119.0 / 255, 0.9}) {
    const Lab g = srgb_to_lab(v, v, v);
    EXPECT_NEAR(g.a, 0, 1e-4) << v;
    EXPECT_NEAR(g.b, 0, 1e-4) << v;
  }
  EXPECT_NEAR(srgb_to_lab(119.0 / 255, 119.0 / 255, 119.0 / 255).L, 50.03, 0.01);
  // The linear segment of sRGB decoding, then of CIELAB's f: L* = 903.3 Y for tiny Y.
  EXPECT_NEAR(srgb_to_lab(0.01, 0.01, 0.01).L, 24389.0 / 27 * 0.01 / 12.92, 1e-3);
}

TEST(ColorMetric, IdenticalImagesHaveNoError) {
  const RgbMap photo = varied_photo(80, 60);
  const ColorFigures f = color_error(photo, photo);
  EXPECT_EQ(f.mean_delta_e, 0.0);
  EXPECT_EQ(f.p95_delta_e, 0.0);
  EXPECT_EQ(f.mean_abs_delta_l, 0.0);
  EXPECT_EQ(f.lightness_bias, 0.0);
  EXPECT_EQ(f.width, 80);
  EXPECT_EQ(f.height, 60);
}

// A flat patch survives the normalized blur: every pixel's DE2000 is that of the two colours.
TEST(ColorMetric, FlatPatchesDifferByTheirColours) {
  const Rgb pairs[][2] = {{{0.8f, 0.2f, 0.1f}, {0.7f, 0.3f, 0.2f}},
                          {{0.1f, 0.3f, 0.9f}, {0.2f, 0.2f, 0.8f}},
                          {{1, 1, 1}, {0, 0, 0}},
                          {{0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.6f}}};
  for (const auto& [photo, render] : pairs) {
    const double expected = delta_e_of(photo, render);
    const ColorFigures f = color_error(filled(40, 30, photo), filled(40, 30, render));
    EXPECT_NEAR(f.mean_delta_e, expected, 1e-3) << photo.r << " " << render.r;
    EXPECT_NEAR(f.p95_delta_e, expected, 1e-3);
    const double dl =
        srgb_to_lab(render.r, render.g, render.b).L - srgb_to_lab(photo.r, photo.g, photo.b).L;
    EXPECT_NEAR(f.lightness_bias, dl, 1e-3);
    EXPECT_NEAR(f.mean_abs_delta_l, std::abs(dl), 1e-3);
  }
  // White against black: the whole lightness range, the render too dark.
  const ColorFigures dark = color_error(filled(20, 10, {1, 1, 1}), filled(20, 10, {0, 0, 0}));
  EXPECT_NEAR(dark.lightness_bias, -100, 1e-3);
  EXPECT_NEAR(dark.mean_delta_e, 100, 1e-3);  // SL = 1 at the mean lightness 50
}

// A photo that is gray for x < 60 and red beyond against a gray render: the blur (radius 8)
// leaves the 30 columns x >= 68 fully red and x < 52 fully gray, so more than 5% of the
// pixels differ by exactly the two colours' DE2000 (the p95) and the mean is about 40% of it.
TEST(ColorMetric, PercentileAndMeanOfAnUnevenError) {
  const Rgb grey{0.5f, 0.5f, 0.5f}, red{0.9f, 0.2f, 0.2f};
  RgbMap photo = filled(100, 20, grey);
  for (int y = 0; y < 20; ++y)
    for (int x = 60; x < 100; ++x) set(photo, x, y, red);
  const ColorFigures f = color_error(photo, filled(100, 20, grey));
  const double big = delta_e_of(red, grey);
  EXPECT_NEAR(f.p95_delta_e, big, 1e-3);
  EXPECT_GT(f.mean_delta_e, 0.3 * big);
  EXPECT_LT(f.mean_delta_e, 0.5 * big);
}

// Each channel of the render is averaged over the area each photo pixel covers, in sRGB values.
TEST(ColorMetric, RenderIsResizedByAreaAveragingOfSrgbValues) {
  // A 2x render of a checkerboard of red and blue: each 2 x 2 block holds two of each, so
  // every photo pixel is their sRGB mean (0.5, 0, 0.5).
  RgbMap checker = filled(64, 48, {0, 0, 0});
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) set(checker, x, y, (x + y) % 2 ? Rgb{1, 0, 0} : Rgb{0, 0, 1});
  const ColorFigures mean = color_error(filled(32, 24, {0.5f, 0, 0.5f}), checker);
  EXPECT_NEAR(mean.mean_delta_e, 0.0, 1e-3);
  EXPECT_EQ(mean.width, 32);
  EXPECT_EQ(mean.height, 24);
  // Averaging linear light instead would give 0.735 per channel, a different colour.
  EXPECT_GT(color_error(filled(32, 24, {0.735f, 0, 0.735f}), checker).mean_delta_e, 5.0);

  // A 3x render with a black line every third column: 2/3 white by area.
  RgbMap lines = filled(90, 60, {1, 1, 1});
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 90; x += 3) set(lines, x, y, {0, 0, 0});
  const float third = 2.0f / 3.0f;
  EXPECT_NEAR(color_error(filled(30, 20, {third, third, third}), lines).mean_delta_e, 0.0, 1e-3);

  // A render of another aspect is resized to the photo's grid.
  const ColorFigures other = color_error(varied_photo(50, 30), filled(101, 61, {0.3f, 0.6f, 0.2f}));
  EXPECT_EQ(other.width, 50);
  EXPECT_EQ(other.height, 30);
  EXPECT_GT(other.mean_delta_e, 1.0);
}

// A render lighter everywhere has a positive lightness bias equal to its mean |dL*|.
TEST(ColorMetric, LightnessBiasIsPositiveWhenTheRenderIsLighter) {
  const RgbMap photo = varied_photo(60, 40);
  RgbMap lighter = photo, darker = photo;
  for (float& v : lighter.values) v = std::min(1.0f, v + 0.05f);
  for (float& v : darker.values) v = std::max(0.0f, v - 0.05f);
  const ColorFigures l = color_error(photo, lighter), d = color_error(photo, darker);
  EXPECT_GT(l.lightness_bias, 1.0);
  EXPECT_LT(d.lightness_bias, -1.0);
  EXPECT_NEAR(l.mean_abs_delta_l, l.lightness_bias, 1e-9);  // lighter everywhere
  EXPECT_NEAR(d.mean_abs_delta_l, -d.lightness_bias, 1e-9);
  EXPECT_GT(l.mean_delta_e, 0.5);
}

// The blur acts on L*, a*, b*, not on sRGB values: black and white stripes blur to L* = 50
// (sRGB 119/255), not to the L* = 53.4 of sRGB 0.5. The stripes are 2 px wide and start at
// x = 1 (0110 0110 ...), so the mirrored border continues them; what little the blur leaves
// of their period of 4 px (about 0.7% of the amplitude) is the remaining error.
TEST(ColorMetric, BlurActsOnLab) {
  RgbMap stripes = filled(64, 32, {0, 0, 0});
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      if (x % 4 == 1 || x % 4 == 2) set(stripes, x, y, {1, 1, 1});
  const float mid = 119.0f / 255.0f;
  const ColorFigures lab_mean = color_error(filled(64, 32, {mid, mid, mid}), stripes);
  EXPECT_LT(lab_mean.mean_delta_e, 0.6);
  EXPECT_NEAR(lab_mean.lightness_bias, -0.03, 0.02);  // L* 50 against 50.03
  const ColorFigures srgb_mean = color_error(filled(64, 32, {0.5f, 0.5f, 0.5f}), stripes);
  EXPECT_GT(srgb_mean.mean_delta_e, 2.5);
  EXPECT_NEAR(srgb_mean.lightness_bias, -3.39, 0.02);
}

TEST(ColorMetric, InMemoryValuesAreCleaned) {
  RgbMap wild = filled(20, 10, {2.0f, -1.0f, NAN});
  EXPECT_NEAR(color_error(filled(20, 10, {1, 0, 0}), wild).mean_delta_e, 0.0, 1e-3);
}

TEST(ColorMetric, FilesGiveSrgbValuesAndGrayIsNeutral) {
  TempDir dir;
  const std::vector<float> px = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2f, 0.4f, 0.6f};
  write_test_image(dir / "rgb.png", 4, 1, 3, px);
  const RgbMap m = load_rgb(dir / "rgb.png");
  ASSERT_EQ(m.width, 4);
  ASSERT_EQ(m.height, 1);
  ASSERT_EQ(m.values.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_NEAR(m.values[i], px[i], 1e-6) << i;

  write_test_image(dir / "gray.png", 2, 1, 1, {0.0f, 0.4f});
  const RgbMap g = load_rgb(dir / "gray.png");
  const std::vector<float> expected = {0, 0, 0, 0.4f, 0.4f, 0.4f};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(g.values[i], expected[i], 1e-6) << i;

  // 16-bit too, and the same colours in a file and in memory measure the same.
  write_test_image(dir / "rgb16.png", 4, 1, 3, px, OIIO::TypeDesc::UINT16);
  // (0.2 is 51/255 and 13107/65535: equal but for float rounding.)
  EXPECT_NEAR(color_error(dir / "rgb.png", dir / "rgb16.png").mean_delta_e, 0.0, 1e-5);
  EXPECT_EQ(color_error(dir / "rgb.png", dir / "rgb16.png").mean_delta_e,
            color_error(load_rgb(dir / "rgb.png"), load_rgb(dir / "rgb16.png")).mean_delta_e);
}

TEST(ColorMetric, AlphaIsCompositedOverWhitePerChannel) {
  TempDir dir;
  // Red transparent, red opaque, blue and cyan at alpha 0.6 (153/255). (OIIO takes the
  // floats it writes to PNG as premultiplied: 0.6 at alpha 0.6 is stored as 255.)
  const std::vector<float> px = {1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0.6f, 0, 0.6f, 0.6f, 0.6f};
  write_test_image(dir / "rgba.png", 4, 1, 4, px);
  const RgbMap m = load_rgb(dir / "rgba.png");
  const std::vector<float> expected = {1, 1, 1, 1, 0, 0, 0.4f, 0.4f, 1, 0.4f, 1, 1};
  for (std::size_t i = 0; i < 12; ++i) EXPECT_NEAR(m.values[i], expected[i], 1e-6) << i;

  write_test_image(dir / "ga.png", 2, 1, 2, {0.0f, 0.4f, 0.4f, 1.0f});  // gray + alpha
  const RgbMap ga = load_rgb(dir / "ga.png");
  const std::vector<float> gray = {0.6f, 0.6f, 0.6f, 0.4f, 0.4f, 0.4f};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(ga.values[i], gray[i], 1e-6) << i;

  // A fully transparent render over white measures as white.
  write_test_image(dir / "white.png", 20, 10, 1, std::vector<float>(200, 1.0f));
  write_test_image(dir / "clear.png", 20, 10, 4, std::vector<float>(20 * 10 * 4, 0.0f));
  EXPECT_EQ(color_error(dir / "white.png", dir / "clear.png").mean_delta_e, 0.0);
}

// A 3 x 2 image with one red pixel at stored (0, 0) on white; where it shows after each
// orientation.
TEST(ColorMetric, ExifOrientationIsApplied) {
  struct Case {
    int orientation, width, height, x, y;
  };
  const Case cases[] = {{1, 3, 2, 0, 0}, {3, 3, 2, 2, 1}, {6, 2, 3, 1, 0}, {8, 2, 3, 0, 2}};
  TempDir dir;
  std::vector<float> px(18, 1.0f);
  px[1] = px[2] = 0.0f;
  for (const Case& c : cases) {
    const auto path = dir / (std::to_string(c.orientation) + ".tif");
    write_test_image(path, 3, 2, 3, px, OIIO::TypeDesc::UINT8, c.orientation);
    const RgbMap m = load_rgb(path);
    ASSERT_EQ(m.width, c.width) << c.orientation;
    ASSERT_EQ(m.height, c.height) << c.orientation;
    for (int y = 0; y < m.height; ++y) {
      for (int x = 0; x < m.width; ++x) {
        const float* p = m.values.data() + 3 * (std::size_t(y) * m.width + x);
        const bool red = x == c.x && y == c.y;
        EXPECT_EQ(p[0], 1.0f);
        EXPECT_EQ(p[1], red ? 0.0f : 1.0f) << "orientation " << c.orientation << " at " << x;
        EXPECT_EQ(p[2], red ? 0.0f : 1.0f) << "orientation " << c.orientation << " at " << x;
      }
    }
  }
}

TEST(ColorMetric, FilesThatAreNotImagesNameTheFile) {
  TempDir dir;
  const auto missing = dir / "missing.png";
  EXPECT_EQ(std::string(error_of([&] { load_rgb(missing); }).what()),
            missing.string() + ": no such file");
  write_file(dir / "empty.png", "");
  EXPECT_EQ(std::string(error_of([&] { load_rgb(dir / "empty.png"); }).what()),
            (dir / "empty.png").string() + ": empty file");
  write_file(dir / "text.png", "not a picture at all\n");
  const std::string text = error_of([&] { load_rgb(dir / "text.png"); }).what();
  EXPECT_EQ(text.rfind((dir / "text.png").string() + ": ", 0), 0u) << text;
  EXPECT_EQ(text.find('\n'), std::string::npos) << text;
  EXPECT_EQ(std::string(error_of([&] { load_rgb(dir.path()); }).what()),
            dir.path().string() + ": is a folder, not an image");

  write_test_image(dir / "ok.png", 4, 4, 3, std::vector<float>(48, 0.5f));
  EXPECT_EQ(std::string(error_of([&] { color_error(dir / "ok.png", missing); }).what()),
            missing.string() + ": no such file");
  EXPECT_EQ(std::string(error_of([&] { color_error(missing, dir / "ok.png"); }).what()),
            missing.string() + ": no such file");
}

TEST(ColorMetric, EmptyOrMismatchedMapsAreErrors) {
  const RgbMap ok = filled(4, 4, {0.5f, 0.5f, 0.5f});
  EXPECT_EQ(std::string(error_of([&] { color_error(RgbMap{}, ok); }).what()), "photo: empty image");
  EXPECT_EQ(std::string(error_of([&] { color_error(ok, RgbMap{}); }).what()),
            "render: empty image");
  RgbMap short_map = ok;
  short_map.values.pop_back();
  EXPECT_EQ(std::string(error_of([&] { color_error(ok, short_map); }).what()),
            "render: 47 values for 4 x 4 RGB pixels");
  RgbMap gray_sized{4, 4, std::vector<float>(16, 0.5f)};
  EXPECT_EQ(std::string(error_of([&] { color_error(gray_sized, ok); }).what()),
            "photo: 16 values for 4 x 4 RGB pixels");
}

}  // namespace
}  // namespace stipple::test
