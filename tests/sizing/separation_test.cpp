#include "stipple/sizing/separation.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <random>

#include "image_writer.hpp"
#include "stipple/sampling/types.hpp"
#include "test_support.hpp"

namespace stipple::sizing {
namespace {

using stipple::test::TempDir;
using stipple::test::write_test_image;
using Color = std::array<double, 3>;

constexpr Color kWhite = {1, 1, 1};

std::vector<SeparationInk> ideal_cmyk() {
  return {{"cyan", {0, 1, 1}}, {"magenta", {1, 0, 1}}, {"yellow", {1, 1, 0}}, {"black", {0, 0, 0}}};
}

std::vector<SeparationInk> six_pens() {
  return {{"black", {0.1, 0.1, 0.12}},   {"red", {0.85, 0.15, 0.15}}, {"blue", {0.1, 0.25, 0.75}},
          {"yellow", {0.98, 0.85, 0.1}}, {"green", {0.1, 0.6, 0.25}}, {"pink", {0.95, 0.5, 0.7}}};
}

SeparationOptions cmyk(double gcr = 1.0) {
  SeparationOptions o;
  o.model = SeparationModel::cmyk;
  o.gcr = gcr;
  return o;
}
SeparationOptions palette() {
  SeparationOptions o;
  o.model = SeparationModel::palette;
  return o;
}

double distance(const Color& a, const Color& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

double max_channel_error(const Color& a, const Color& b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// A random point of the simplex {c >= 0, sum c <= 1} (uniform, by sorted uniforms).
std::vector<double> random_coverages(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> cuts(n + 1);
  for (double& v : cuts) v = u(rng);
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> c(n);
  for (std::size_t k = 0; k < n; ++k) c[k] = cuts[k + 1] - cuts[k];
  return c;
}

RgbImage image_of(const std::vector<Color>& colors) {
  RgbImage image;
  image.width = int(colors.size());
  image.height = 1;
  for (const Color& c : colors)
    for (double v : c) image.values.push_back(float(v));
  return image;
}

std::vector<double> pixel(const std::vector<std::vector<float>>& maps, std::size_t i) {
  std::vector<double> c;
  for (const auto& map : maps) c.push_back(map[i]);
  return c;
}

// --- load_rgb_image ------------------------------------------------------------------------

TEST(LoadRgbImage, EightBitRgbIsKeptEncoded) {
  TempDir dir;
  const std::vector<float> px = {1, 0, 0, 0, 128 / 255.f, 1, 64 / 255.f, 64 / 255.f, 200 / 255.f};
  write_test_image(dir / "c.png", 3, 1, 3, px);
  const RgbImage image = load_rgb_image(dir / "c.png");
  ASSERT_EQ(image.width, 3);
  ASSERT_EQ(image.height, 1);
  ASSERT_EQ(image.values.size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(image.values[i], px[i], 1e-6);
}

TEST(LoadRgbImage, GrayFilesGiveEqualChannels) {
  TempDir dir;
  write_test_image(dir / "g.png", 2, 1, 1, {0.25f, 0.75f});
  const RgbImage image = load_rgb_image(dir / "g.png");
  for (int x = 0; x < 2; ++x) {
    EXPECT_EQ(image.at(x, 0)[0], image.at(x, 0)[1]);
    EXPECT_EQ(image.at(x, 0)[0], image.at(x, 0)[2]);
  }
  EXPECT_NEAR(image.at(0, 0)[0], 64 / 255.0, 1e-6);  // 0.25 is stored as 64
}

TEST(LoadRgbImage, AlphaIsCompositedOverThePaperInEncodedValues) {
  TempDir dir;
  // Opaque blue, transparent blue, half transparent black.
  write_test_image(dir / "a.png", 3, 1, 4, {0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 0, 0.5f});
  const RgbImage image = load_rgb_image(dir / "a.png", {1.0, 0.5, 0.0});
  const float expected[9] = {0, 0, 1, 1, 0.5f, 0, 0.5f, 0.25f, 0};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(image.values[i], expected[i], 0.005) << i;
  EXPECT_THROW(load_rgb_image(dir / "a.png", {1.5, 1, 1}), stipple::InvalidArgument);
}

TEST(LoadRgbImage, LinearFilesAreEncoded) {
  TempDir dir;
  write_test_image(dir / "l.exr", 2, 1, 3, {0.2158f, 0.5f, 1.0f, 0, 0, 2.0f},
                   OIIO::TypeDesc::FLOAT);
  const RgbImage image = load_rgb_image(dir / "l.exr");
  EXPECT_NEAR(image.values[0], linear_to_srgb(0.2158f), 1e-6);
  EXPECT_NEAR(image.values[1], linear_to_srgb(0.5), 1e-6);
  EXPECT_EQ(image.values[5], 1.0f);  // HDR clamps to 1
}

TEST(LoadRgbImage, ExifOrientationMovesWholePixels) {
  TempDir dir;
  // 3 x 2, stored (0, 0) red, the rest gray; orientation 6 turns it 90 degrees clockwise.
  std::vector<float> px(3 * 2 * 3, 0.5f);
  px[0] = 1, px[1] = 0, px[2] = 0;
  write_test_image(dir / "o.tif", 3, 2, 3, px, OIIO::TypeDesc::UINT8, 6);
  const RgbImage image = load_rgb_image(dir / "o.tif");
  ASSERT_EQ(image.width, 2);
  ASSERT_EQ(image.height, 3);
  EXPECT_EQ(image.at(1, 0)[0], 1.0f);
  EXPECT_EQ(image.at(1, 0)[1], 0.0f);
  EXPECT_EQ(image.at(1, 0)[2], 0.0f);
  EXPECT_NEAR(image.at(0, 0)[0], 0.5f, 0.003);
}

// The colour loader and the gray loader read the same pixels: the Rec. 601 luma of the colour
// values is the gray loader's encoded luma.
TEST(LoadRgbImage, AgreesWithTheGrayLoader) {
  const auto path = stipple::test::shared_image("chelsea.png");
  const RgbImage rgb = load_rgb_image(path);
  ToneOptions tone;
  tone.encoded_luma = true;
  const GrayImage gray = load_gray_image(path, tone);
  ASSERT_EQ(rgb.width, gray.width);
  ASSERT_EQ(rgb.height, gray.height);
  double worst = 0;
  for (int y = 0; y < gray.height; y += 7) {
    for (int x = 0; x < gray.width; x += 7) {
      const float* p = rgb.at(x, y);
      const double luma = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
      worst = std::max(worst, std::abs(luma - linear_to_srgb(gray.at(x, y))));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(LoadRgbImage, BadFilesGiveTheGrayLoadersErrors) {
  TempDir dir;
  for (const auto& [file, fragment, limit] :
       std::vector<std::tuple<std::string, std::string, std::uint64_t>>{
           {"missing.png", "no such file", 0},
           {"empty.png", "empty", 0},
           {"big.png", "exceeds the limit", 10}}) {
    if (file == "empty.png") stipple::test::write_file(dir / file, "");
    if (file == "big.png") write_test_image(dir / file, 4, 4, 3, std::vector<float>(48, 0.5f));
    ImageLimits limits;
    if (limit) limits.max_pixels = limit;
    try {
      load_rgb_image(dir / file, kWhite, limits);
      ADD_FAILURE() << "no error for " << file;
    } catch (const ImageError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind((dir / file).string() + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  }
}

// --- separation ----------------------------------------------------------------------------

// Every colour that some coverages reproduce is reproduced: by the exact solve, and by the
// table through separate.
void expect_exact_reconstruction(const std::vector<SeparationInk>& inks, const Color& paper,
                                 const SeparationOptions& options) {
  std::mt19937_64 rng(16);
  std::vector<Color> colors;
  double worst_exact = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Color color = mix_inks(random_coverages(inks.size(), rng), inks, paper);
    colors.push_back(color);
    const auto c = separate_color(color, inks, paper, options);
    worst_exact = std::max(worst_exact, max_channel_error(mix_inks(c, inks, paper), color));
  }
  EXPECT_LT(worst_exact, 1e-4);
  const auto maps = separate(image_of(colors), inks, paper, options);
  double worst_table = 0;
  for (std::size_t i = 0; i < colors.size(); ++i) {
    worst_table =
        std::max(worst_table, max_channel_error(mix_inks(pixel(maps, i), inks, paper), colors[i]));
  }
  EXPECT_LT(worst_table, 1e-3);
}

TEST(Separation, ReconstructsEveryInGamutColour) {
  expect_exact_reconstruction(ideal_cmyk(), kWhite, cmyk(1.0));
  expect_exact_reconstruction(ideal_cmyk(), kWhite, cmyk(0.0));
  expect_exact_reconstruction(ideal_cmyk(), kWhite, cmyk(0.4));
  expect_exact_reconstruction(ideal_cmyk(), kWhite, palette());
  expect_exact_reconstruction(six_pens(), kWhite, palette());
  expect_exact_reconstruction(six_pens(), {0.95, 0.92, 0.85}, palette());
  expect_exact_reconstruction({{"black", {0, 0, 0}}, {"red", {1, 0, 0}}}, kWhite, palette());
}

// Out-of-gamut colours get the nearest reproducible colour: no coverages on a fine grid of
// the simplex come closer (three inks, so the grid covers the whole set of mixtures).
TEST(Separation, GamutClippingIsTheLeastSquaresProjection) {
  const std::vector<SeparationInk> inks = {
      {"red", {0.9, 0.1, 0.1}}, {"green", {0.1, 0.7, 0.2}}, {"blue", {0.15, 0.2, 0.8}}};
  const Color paper = {0.97, 0.95, 0.9};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  constexpr int steps = 120;
  std::vector<Color> colors;
  for (int trial = 0; trial < 40; ++trial) colors.push_back({u(rng), u(rng), u(rng)});
  colors.push_back({0, 0, 0});
  colors.push_back({1, 0, 0});
  const auto maps = separate(image_of(colors), inks, paper, palette());
  int outside = 0;
  for (std::size_t i = 0; i < colors.size(); ++i) {
    const Color& color = colors[i];
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a <= steps; ++a)
      for (int b = 0; a + b <= steps; ++b)
        for (int c = 0; a + b + c <= steps; ++c) {
          const std::vector<double> cov = {double(a) / steps, double(b) / steps, double(c) / steps};
          best = std::min(best, distance(mix_inks(cov, inks, paper), color));
        }
    const auto exact = separate_color(color, inks, paper, palette());
    const double d_exact = distance(mix_inks(exact, inks, paper), color);
    const double d_table = distance(mix_inks(pixel(maps, i), inks, paper), color);
    EXPECT_LE(d_exact, best + 1e-5) << i;
    EXPECT_LE(d_table, best + 1e-4) << i;
    outside += best > 0.05;
  }
  EXPECT_GT(outside, 20);  // the test is about clipping: most colours are out of gamut
}

TEST(Separation, CoveragesNeverSumAboveOne) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  RgbImage image;
  image.width = 300;
  image.height = 200;
  for (int i = 0; i < 300 * 200 * 3; ++i) image.values.push_back(u(rng));
  image.values[0] = std::nanf("");
  image.values[1] = -3.0f;
  image.values[2] = 7.0f;
  for (const auto& [inks, options] :
       std::vector<std::pair<std::vector<SeparationInk>, SeparationOptions>>{
           {ideal_cmyk(), cmyk(1.0)}, {ideal_cmyk(), cmyk(0.0)}, {six_pens(), palette()}}) {
    const auto maps = separate(image, inks, kWhite, options);
    ASSERT_EQ(maps.size(), inks.size());
    double worst = 0;
    for (std::size_t i = 0; i < maps[0].size(); ++i) {
      double sum = 0;
      for (const auto& map : maps) {
        ASSERT_GE(map[i], 0.0f);
        ASSERT_LE(map[i], 1.0f);
        sum += map[i];
      }
      worst = std::max(worst, sum);
    }
    EXPECT_LE(worst, 1.0 + 1e-6);
    EXPECT_GT(worst, 0.99);  // saturated colours use the whole area
  }
}

TEST(Separation, CmykGreyComponentReplacementOnGreys) {
  const auto inks = ideal_cmyk();
  for (double v : {0.0, 0.2, 0.5, 0.6, 2.0 / 3.0, 0.8, 1.0}) {
    const Color grey = {v, v, v};
    const auto full = separate_color(grey, inks, kWhite, cmyk(1.0));
    EXPECT_NEAR(full[3], 1 - v, 1e-9) << v;  // black takes the whole grey
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(full[k], 0, 1e-9) << v;
    // The least black that keeps the sum <= 1: none for light greys, 1 - 3v/2 below 2/3.
    const auto least = separate_color(grey, inks, kWhite, cmyk(0.0));
    const double k_min = std::max(0.0, 1 - 1.5 * v);
    EXPECT_NEAR(least[3], k_min, 1e-9) << v;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(least[k], 1 - v - k_min, 1e-9) << v;
    const auto half = separate_color(grey, inks, kWhite, cmyk(0.5));
    EXPECT_NEAR(half[3], 0.5 * (k_min + 1 - v), 1e-9) << v;
  }
  // The same through the table, on an 8-bit grey ramp.
  std::vector<Color> ramp;
  for (int k = 0; k < 256; ++k) ramp.push_back({k / 255.0, k / 255.0, k / 255.0});
  const auto maps = separate(image_of(ramp), inks, kWhite, cmyk(0.0));
  for (int k = 0; k < 256; ++k) {
    const double v = float(k / 255.0);
    EXPECT_NEAR(maps[3][k], std::max(0.0, 1 - 1.5 * v), 1e-5) << k;
    EXPECT_NEAR(maps[0][k], 1 - v - std::max(0.0, 1 - 1.5 * v), 1e-5) << k;
  }
}

// A user's own CMYK: the exact solutions still reproduce the colour, and gcr moves black.
TEST(Separation, CmykWithNonIdealInks) {
  const std::vector<SeparationInk> inks = {{"cyan", {0.0, 0.62, 0.88}},
                                           {"magenta", {0.9, 0.0, 0.55}},
                                           {"yellow", {1.0, 0.93, 0.0}},
                                           {"black", {0.12, 0.1, 0.1}}};
  const Color paper = {0.98, 0.97, 0.94};
  expect_exact_reconstruction(inks, paper, cmyk(1.0));
  expect_exact_reconstruction(inks, paper, cmyk(0.0));
  const Color grey = {0.5, 0.5, 0.48};
  const auto most = separate_color(grey, inks, paper, cmyk(1.0));
  const auto least = separate_color(grey, inks, paper, cmyk(0.0));
  EXPECT_GT(most[3], least[3] + 0.1);
  EXPECT_LT(most[0] + most[1] + most[2], least[0] + least[1] + least[2]);
}

TEST(Separation, BlackAndRedOnAGradient) {
  const std::vector<SeparationInk> inks = {{"black", {0, 0, 0}}, {"red", {1, 0, 0}}};
  // White -> red -> black, 8-bit steps.
  std::vector<Color> colors;
  for (int k = 0; k <= 255; ++k) colors.push_back({1, 1 - k / 255.0, 1 - k / 255.0});
  for (int k = 1; k <= 255; ++k) colors.push_back({1 - k / 255.0, 0, 0});
  const auto maps = separate(image_of(colors), inks, kWhite, palette());
  for (int k = 0; k <= 255; ++k) {
    const double t = float(k / 255.0);
    EXPECT_NEAR(maps[1][k], t, 1e-4) << k;  // red only, as much as the colour has
    EXPECT_NEAR(maps[0][k], 0, 1e-4) << k;
  }
  for (int k = 1; k <= 255; ++k) {
    const double t = k / 255.0;
    EXPECT_NEAR(maps[0][255 + k], t, 1e-4) << k;  // then black replaces red
    EXPECT_NEAR(maps[1][255 + k], 1 - t, 1e-4) << k;
  }
}

// The table gives what the exact solve gives, on random colours.
TEST(Separation, TableMatchesTheExactSolve) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Color> colors;
  for (int i = 0; i < 20000; ++i) colors.push_back({u(rng), u(rng), u(rng)});
  for (const auto& [inks, options] :
       std::vector<std::pair<std::vector<SeparationInk>, SeparationOptions>>{
           {ideal_cmyk(), cmyk(1.0)}, {ideal_cmyk(), cmyk(0.3)}, {six_pens(), palette()}}) {
    const RgbImage image = image_of(colors);
    const auto maps = separate(image, inks, kWhite, options);
    double worst = 0, total = 0;
    for (std::size_t i = 0; i < colors.size(); ++i) {
      const Color stored = {image.values[i * 3], image.values[i * 3 + 1], image.values[i * 3 + 2]};
      const auto exact = separate_color(stored, inks, kWhite, options);
      for (std::size_t k = 0; k < inks.size(); ++k) {
        const double e = std::abs(exact[k] - maps[k][i]);
        worst = std::max(worst, e);
        total += e;
      }
    }
    std::printf("[ table    ] %zu inks: coverage error max %.2e, mean %.2e\n", inks.size(), worst,
                total / (colors.size() * inks.size()));
    EXPECT_LT(worst, 1e-5);
  }
}

TEST(Separation, SameResultOnAnyNumberOfThreads) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  RgbImage image;
  image.width = 400;
  image.height = 300;
  for (int i = 0; i < 400 * 300 * 3; ++i) image.values.push_back(u(rng));
  std::vector<std::vector<float>> one, many;
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    one = separate(image, six_pens(), kWhite, palette());
  }
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 4);
    many = separate(image, six_pens(), kWhite, palette());
  }
  EXPECT_EQ(one, many);
}

TEST(Separation, InvalidArgumentsAreRefused) {
  const RgbImage image = image_of({{0.5, 0.5, 0.5}});
  auto refuses = [&](std::vector<SeparationInk> inks, Color paper, SeparationOptions options,
                     const std::string& fragment) {
    try {
      separate(image, inks, paper, options);
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const stipple::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  refuses({}, kWhite, palette(), "at least one ink");
  refuses(std::vector<SeparationInk>(17, {"black", {0, 0, 0}}), kWhite, palette(), "at most 16");
  refuses({{"red", {1.2, 0, 0}}}, kWhite, palette(), "ink 'red'");
  refuses({{"red", {std::nan(""), 0, 0}}}, kWhite, palette(), "ink 'red'");
  refuses({{"red", {1, 0, 0}}}, {1, 1, -0.1}, palette(), "paper");
  refuses(ideal_cmyk(), kWhite, cmyk(1.5), "gcr");
  refuses(ideal_cmyk(), kWhite, cmyk(std::nan("")), "gcr");
  refuses(six_pens(), kWhite, cmyk(), "4 inks");
  auto swapped = ideal_cmyk();
  std::swap(swapped[0], swapped[1]);
  refuses(swapped, kWhite, cmyk(), "ink 1 'magenta' is not cyan");
  // Names in any case, or colours near the primaries, are accepted.
  std::vector<SeparationInk> renamed = {
      {"C", {0, 1, 1}}, {"teal", {0.1, 0.8, 0.9}}, {"Yellow", {1, 1, 0}}, {"KEY", {0, 0, 0}}};
  EXPECT_THROW(separate(image, renamed, kWhite, cmyk()), stipple::InvalidArgument);
  renamed[1] = {"rose", {0.9, 0.1, 0.8}};
  EXPECT_NO_THROW(separate(image, renamed, kWhite, cmyk()));
  RgbImage short_image = image;
  short_image.values.pop_back();
  EXPECT_THROW(separate(short_image, ideal_cmyk(), kWhite, cmyk()), stipple::InvalidArgument);
  EXPECT_THROW(separate_color({0, 0, 0}, {}, kWhite, palette()), stipple::InvalidArgument);
}

SeparationOptions overprint(double gcr) {
  SeparationOptions o = cmyk(gcr);
  o.mixing = Mixing::overprint;
  return o;
}

// Overprinted transparent inks: every colour that some coverages of cyan, magenta and yellow
// print (with or without black) comes back exactly, whatever gcr moves to black; magenta over
// yellow is red.
TEST(Separation, OverprintReconstructsItsGamut) {
  const std::vector<SeparationInk> own = {{"cyan", {0.0, 0.62, 0.88}},
                                          {"magenta", {0.9, 0.0, 0.55}},
                                          {"yellow", {1.0, 0.93, 0.0}},
                                          {"black", {0.12, 0.1, 0.1}}};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (const auto& [inks, paper] : {std::pair{ideal_cmyk(), kWhite},
                                    std::pair{own, Color{0.98, 0.97, 0.94}}}) {
    for (int n = 0; n < 300; ++n) {
      const std::vector<double> made = {0.99 * u(rng), 0.99 * u(rng), 0.99 * u(rng),
                                        n % 2 ? 0.6 * u(rng) : 0.0};
      const Color color = mix_inks(made, inks, paper, Mixing::overprint);
      for (const double gcr : {0.0, 0.5, 1.0}) {
        const auto c = separate_color(color, inks, paper, overprint(gcr));
        ASSERT_EQ(c.size(), 4u);
        for (const double v : c) EXPECT_TRUE(v >= 0 && v <= 1) << v;
        const Color back = mix_inks(c, inks, paper, Mixing::overprint);
        EXPECT_LT(max_channel_error(back, color), 1e-9) << n << " gcr " << gcr;
      }
    }
  }
  const auto red = separate_color({1, 0, 0}, ideal_cmyk(), kWhite, overprint(1.0));
  EXPECT_NEAR(red[0], 0, 1e-5);
  EXPECT_NEAR(red[1], 1, 1e-5);
  EXPECT_NEAR(red[2], 1, 1e-5);
  EXPECT_NEAR(red[3], 0, 1e-5);
  // Greys: black alone at gcr 1, cyan, magenta and yellow alone at gcr 0.
  for (const double v : {0.0, 0.3, 0.7, 1.0}) {
    const auto full = separate_color({v, v, v}, ideal_cmyk(), kWhite, overprint(1.0));
    EXPECT_NEAR(full[3], 1 - v, 1e-5);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(full[k], 0, 1e-5);
    const auto none = separate_color({v, v, v}, ideal_cmyk(), kWhite, overprint(0.0));
    EXPECT_NEAR(none[3], 0, 1e-5);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(none[k], 1 - v, 1e-5);
  }
  // An image gives each pixel its colour's solution.
  const std::vector<Color> colors = {{0.2, 0.5, 0.9}, {0.8, 0.3, 0.1}, {0.5, 0.5, 0.5}};
  const auto maps = separate(image_of(colors), ideal_cmyk(), kWhite, overprint(1.0));
  for (std::size_t i = 0; i < colors.size(); ++i) {
    const auto c = separate_color(colors[i], ideal_cmyk(), kWhite, overprint(1.0));
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(maps[k][i], c[k], 1e-6);
  }
  // Overprinting is for process inks only.
  EXPECT_THROW(separate(image_of(colors), six_pens(), kWhite,
                        [] {
                          SeparationOptions o = palette();
                          o.mixing = Mixing::overprint;
                          return o;
                        }()),
               stipple::InvalidArgument);
}

// A photo at 2362 x 2362 (20 cm at 300 dpi), upscaled from chelsea.png: the time is printed,
// not asserted (the machine is shared).
TEST(Separation, BenchmarkA2362SquarePhoto) {
  const RgbImage photo = load_rgb_image(stipple::test::shared_image("chelsea.png"));
  constexpr int side = 2362;
  RgbImage big;
  big.width = big.height = side;
  big.values.resize(std::size_t(side) * side * 3);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const float* p = photo.at(x * photo.width / side, y * photo.height / side);
      std::copy(p, p + 3, big.values.data() + (std::size_t(y) * side + x) * 3);
    }
  for (const auto& [name, inks, options] :
       std::vector<std::tuple<std::string, std::vector<SeparationInk>, SeparationOptions>>{
           {"cmyk", ideal_cmyk(), cmyk(1.0)}, {"6 pens", six_pens(), palette()}}) {
    const std::clock_t cpu_start = std::clock();
    const auto start = std::chrono::steady_clock::now();
    const auto maps = separate(big, inks, kWhite, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    std::printf("[ bench    ] separate %s, %d x %d: %.3f s wall, %.3f s cpu\n", name.c_str(), side,
                side, seconds, cpu);
    ASSERT_EQ(maps.size(), inks.size());
    double ink = 0;
    for (const auto& map : maps)
      for (float v : map) ink += v;
    EXPECT_GT(ink, 0);
  }
}

}  // namespace
}  // namespace stipple::sizing
