// `stipple render` end to end: outputs agree with each other and with the points file, the
// dots are a valid maximal sample, tone and geometry follow the input, bad input fails
// cleanly.

#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "image_writer.hpp"
#include "stipple/sampling/checks.hpp"
#include "test_support.hpp"

namespace stipple::test {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

std::vector<Sample> read_points(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x,y,r");
  std::vector<Sample> points;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    Sample s;
    char c1, c2;
    std::istringstream ss(line);
    ss >> s.x >> c1 >> s.y >> c2 >> s.r;
    points.push_back(s);
  }
  return points;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

// Gray image, darkness 1 - value in [0, 1], blurred and scaled to w x h for comparisons.
std::vector<float> darkness(const fs::path& path, int w, int h, double blur_pixels) {
  OIIO::ImageBuf in(path.string());
  EXPECT_TRUE(in.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << path << in.geterror();
  OIIO::ImageBuf gray = in;
  if (in.nchannels() >= 3) {
    const float weights[] = {0.2126f, 0.7152f, 0.0722f, 0.0f};
    gray = OIIO::ImageBufAlgo::channel_sum(in, weights);
  }
  OIIO::ImageBuf small =
      OIIO::ImageBufAlgo::resize(gray, "box", 0, OIIO::ROI(0, w, 0, h, 0, 1, 0, 1));
  if (blur_pixels > 0) {
    OIIO::ImageBuf k =
        OIIO::ImageBufAlgo::make_kernel("gaussian", blur_pixels * 4, blur_pixels * 4);
    small = OIIO::ImageBufAlgo::convolve(small, k);
  }
  std::vector<float> v(std::size_t(w) * h);
  small.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 1), OIIO::TypeDesc::FLOAT, v.data());
  for (float& x : v) x = 1.0f - x;
  return v;
}

double mean_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::abs(a[i] - b[i]);
  return s / double(a.size());
}

double mean(const std::vector<float>& a) {
  double s = 0;
  for (float v : a) s += v;
  return s / double(a.size());
}

bool have(const char* program) {
  return ::access(program, X_OK) == 0;
}

class Render : public ::testing::Test {
 protected:
  TempDir dir;
};

TEST_F(Render, SvgPdfAndPngAgreeAndCountTheSameDots) {
  const auto photo = shared_image("camera.png");
  const auto r = run_stipple("render " + q(photo) + " -o " + q(dir / "a.png") + " -o " +
                             q(dir / "a.svg") + " -o " + q(dir / "a.pdf") + " --points " +
                             q(dir / "a.csv") + " --size 100x100mm --dpi 150 --resolution 200");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dots"), std::string::npos) << r.output;
  const auto points = read_points(dir / "a.csv");
  // Dots of several device pixels: at one or two pixels, rasterizers differ in how they
  // spread a dot's coverage (pdftoppm at 150 dpi loses a sixth of the ink of Cairo's).
  ASSERT_GT(points.size(), 1000u);
  const std::string svg = read_file(dir / "a.svg");
  EXPECT_EQ(count(svg, "<circle "), points.size());
  EXPECT_NE(svg.find("width=\"100mm\" height=\"100mm\" viewBox=\"0 0 100 100\""),
            std::string::npos);
  EXPECT_NE(svg.find("inkscape:label=\"dots\""), std::string::npos);
  EXPECT_NE(svg.find("inkscape:label=\"edges\""), std::string::npos);
  const auto pdf_count = run_command(
      "/usr/bin/python3 '" STIPPLE_SOURCE_DIR "/tests/render/pdf_dots.py' " + q(dir / "a.pdf"));
  ASSERT_EQ(pdf_count.exit_code, 0) << pdf_count.output;
  EXPECT_EQ(std::stoul(pdf_count.output), points.size());

  // The PNG is 100 mm at 150 dpi, with the DPI recorded.
  OIIO::ImageBuf png((dir / "a.png").string());
  ASSERT_TRUE(png.init_spec(png.name(), 0, 0));
  EXPECT_EQ(png.spec().width, 591);
  EXPECT_NEAR(png.spec().get_float_attribute("XResolution"), 150, 0.05);  // pHYs: dots per meter
  const auto png_dark = darkness(dir / "a.png", 100, 100, 1.0);
  EXPECT_GT(mean(png_dark), 0.2);

  if (have("/usr/bin/pdftoppm")) {
    // At 600 dpi: at the PNG's 150, pdftoppm's anti-aliasing of dots of one to three pixels
    // prints them 0.028 lighter than their area (the PNG draws them on sub-pixels; at 600 dpi
    // the two agree within 0.002 in mean darkness).
    const auto p = run_command("/usr/bin/pdftoppm -r 600 -png -singlefile " + q(dir / "a.pdf") +
                               " " + q(dir / "pdf"));
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_LT(mean_abs_difference(png_dark, darkness(dir / "pdf.png", 100, 100, 1.0)), 0.02);
  }
  if (have("/usr/bin/chromium")) {
    // 100 mm = 378 CSS px; a page of that size shows the SVG at 1:1.
    const std::string c =
        test::chromium_screenshot(dir / "a.svg", 378, 1, dir / "svg.png", dir.path());
    ASSERT_TRUE(fs::exists(dir / "svg.png")) << c;
    EXPECT_LT(mean_abs_difference(png_dark, darkness(dir / "svg.png", 100, 100, 1.0)), 0.04);
  }
}

// Every bundled photo, default style (slope-limited field, ink per cell): the samples the
// points file keeps are conflict-free and maximal by the exact check, inside the photo.
TEST_F(Render, DotsAreConflictFreeAndCoverEveryBundledPhoto) {
  for (const auto& entry :
       fs::directory_iterator(fs::path(STIPPLE_SOURCE_DIR) / "gallery/photos")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".png" && ext != ".jpg") continue;
    const auto r = run_stipple("render " + q(entry.path()) + " -q -o " + q(dir / "c.svg") +
                               " --points " + q(dir / "c.csv"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    OIIO::ImageBuf photo(entry.path().string());
    ASSERT_TRUE(photo.init_spec(photo.name(), 0, 0));
    const double w = photo.spec().width, h = photo.spec().height;
    const auto points = read_points(dir / "c.csv");
    ASSERT_GT(points.size(), 1000u) << entry.path();
    EXPECT_TRUE(find_conflicts(points).empty()) << entry.path();
    const auto coverage = uncovered_power_vertices(points, Domain{w, h});
    EXPECT_TRUE(coverage.covered())
        << entry.path() << ": " << coverage.uncovered << " uncovered vertices";
    for (const auto& p : points) {
      ASSERT_TRUE(p.x >= 0 && p.x <= w && p.y >= 0 && p.y <= h) << entry.path();
    }
  }
}

TEST_F(Render, AGrayRampDarkensMonotonicallyFromWhiteToBlack) {
  const int w = 512, h = 128;
  std::vector<float> px(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px[std::size_t(y) * w + x] = 1.0f - float(x) / (w - 1);
  write_test_image(dir / "ramp.png", w, h, 1, px, OIIO::TypeDesc::UINT16);
  const auto r = run_stipple("render " + q(dir / "ramp.png") + " -o " + q(dir / "ramp.png.png") +
                             " --no-edges --size 512x128px --dpi 300");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const int bands = 8;
  const auto d = darkness(dir / "ramp.png.png", bands, 1, 0);
  for (int i = 1; i < bands; ++i) EXPECT_GT(d[i], d[i - 1]) << "band " << i;
  EXPECT_LT(d[0], 0.15);
  EXPECT_GT(d[bands - 1], 0.6);
}

TEST_F(Render, OrientationGivesThePortraitGeometry) {
  std::vector<float> px(96 * 48, 1.0f);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 24; ++x) px[y * 96 + x] = 0.0f;  // dark left quarter, as stored
  write_test_image(dir / "o.jpg", 96, 48, 1, px, OIIO::TypeDesc::UINT8, 6);
  const auto r = run_stipple("render " + q(dir / "o.jpg") + " -o " + q(dir / "o.png") +
                             " --points " + q(dir / "o.csv") + " --no-edges --dpi 50");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto points = read_points(dir / "o.csv");
  double max_x = 0, max_y = 0;
  std::size_t top = 0;
  for (const auto& p : points) {
    max_x = std::max(max_x, p.x), max_y = std::max(max_y, p.y);
    top += p.y < 24;
  }
  EXPECT_LE(max_x, 48);
  EXPECT_LE(max_y, 96);
  EXPECT_GT(max_y, 80);
  // Rotated clockwise for display, the dark quarter is on top: most dots are there.
  EXPECT_GT(double(top) / points.size(), 0.4);
  OIIO::ImageBuf png((dir / "o.png").string());
  ASSERT_TRUE(png.init_spec(png.name(), 0, 0));
  EXPECT_EQ(png.spec().width * 2, png.spec().height);
}

TEST_F(Render, TransparentPixelsShowThePaper) {
  // Black everywhere, transparent on the right half: only the left half gets dark.
  std::vector<float> px(64 * 64 * 4, 0.0f);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 32; ++x) px[(y * 64 + x) * 4 + 3] = 1.0f;
  write_test_image(dir / "a.png", 64, 64, 4, px);
  const auto r = run_stipple("render " + q(dir / "a.png") + " -o " + q(dir / "out.png") +
                             " --no-edges --dpi 100");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto d = darkness(dir / "out.png", 2, 1, 0);
  // Black under sifted dots of 0.7 rmin reaches about 0.5 (less near the borders of the
  // half); transparent pixels treated as black would darken the right half just as much.
  EXPECT_GT(d[0], 0.4);
  EXPECT_LT(d[1], 0.05);
}

TEST_F(Render, SixteenBitAndGrayInputsGiveTheSameTone) {
  std::vector<float> gray(64 * 64), rgb(64 * 64 * 3);
  for (int i = 0; i < 64 * 64; ++i) {
    gray[i] = (i % 64) < 32 ? 0.3f : 0.8f;
    rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = gray[i];
  }
  write_test_image(dir / "g8.png", 64, 64, 1, gray);
  write_test_image(dir / "c16.tif", 64, 64, 3, rgb, OIIO::TypeDesc::UINT16);
  // Sifted or not, the tone matching assumes the density of each (0.51 or 0.70 r^-2).
  for (const std::string sift : {"--no-sift", ""}) {
    for (const char* name : {"g8.png", "c16.tif"}) {
      const auto r =
          run_stipple("render " + q(dir / name) + " -o " + q(dir / (std::string(name) + ".png")) +
                      " --no-edges --dpi 100 " + sift);
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    const auto a = darkness(dir / "g8.png.png", 2, 1, 0);
    const auto b = darkness(dir / "c16.tif.png", 2, 1, 0);
    EXPECT_NEAR(a[0], 0.7, 0.1) << sift;
    EXPECT_NEAR(a[1], 0.2, 0.06) << sift;
    EXPECT_NEAR(a[0], b[0], 0.05) << sift;
    EXPECT_NEAR(a[1], b[1], 0.05) << sift;
  }
}

TEST_F(Render, SameInputsGiveByteIdenticalOutputsWhateverTheThreadCount) {
  // Run 1 on one thread, run 2 on all cores, run 4 on three threads (more than this
  // machine's two cores): the sampler's parallel rounds and the writers must agree.
  for (const auto& [run, threads] :
       {std::pair{"1", " --threads 1"}, std::pair{"2", ""}, std::pair{"4", " --threads 3"}}) {
    const std::string s = run;
    const auto r = run_stipple("render " + q(shared_image("coffee.png")) + " -o " +
                               q(dir / (s + ".png")) + " -o " + q(dir / (s + ".svg")) + " -o " +
                               q(dir / (s + ".pdf")) + " --seed 7 --dpi 100 -q" + threads);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  for (const std::string other : {"2", "4"}) {
    for (const char* ext : {".png", ".svg", ".pdf"}) {
      EXPECT_EQ(read_file(dir / ("1" + std::string(ext))), read_file(dir / (other + ext)))
          << other << ext;
    }
  }
  const auto r = run_stipple("render " + q(shared_image("coffee.png")) + " -o " + q(dir / "3.svg") +
                             " --seed 8 --dpi 100 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(read_file(dir / "1.svg"), read_file(dir / "3.svg"));
}

void expect_failure(const std::string& args, int code, const std::string& fragment,
                    const fs::path& folder) {
  const auto r = run_stipple(args);
  EXPECT_EQ(r.exit_code, code) << args << "\n" << r.output;
  EXPECT_EQ(r.output.rfind("stipple: error: ", 0), 0u) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.rfind("out", 0) != 0 && name.find(".tmp") == std::string::npos)
        << "left behind: " << name;
  }
}

TEST_F(Render, BadInputFailsWithOneLineAndLeavesNoFile) {
  const fs::path in = dir / "in";
  fs::create_directory(in);
  write_file(in / "empty.png", "");
  write_file(in / "text.jpg", "hello\n");
  std::vector<float> px(100 * 100, 0.5f);
  write_test_image(in / "ok.png", 100, 100, 1, px);
  const std::string bytes = read_file(in / "ok.png");
  write_file(in / "cut.png", bytes.substr(0, bytes.size() * 2 / 3));
  const std::string out = " -o " + q(dir / "out.png") + " -o " + q(dir / "out.svg");
  const fs::path& d = dir.path();
  expect_failure("render " + q(in / "missing.png") + out, 3, "no such file", d);
  expect_failure("render " + q(in / "empty.png") + out, 3, "empty", d);
  expect_failure("render " + q(in / "text.jpg") + out, 3, "text.jpg", d);
  expect_failure("render " + q(in / "cut.png") + out, 3, "cut.png", d);
  expect_failure("render " + q(in / "ok.png") + " -o " + q(dir / "out.xyz"), 2,
                 "unknown output format", d);
  expect_failure("render " + q(in / "ok.png") + out + " --size 0x10mm", 2, "--size", d);
  expect_failure("render " + q(in / "ok.png") + out + " --size -5x10mm", 2, "--size", d);
  expect_failure("render " + q(in / "ok.png") + out + " --size 10x10furlong", 2, "unit", d);
  expect_failure("render " + q(in / "ok.png") + out + " --size 1e9x1e9mm", 2, "--size", d);
  expect_failure("render " + q(in / "ok.png") + out + " --dpi 0", 2, "--dpi", d);
  expect_failure("render " + q(in / "ok.png") + out + " --dpi -300", 2, "--dpi", d);
  expect_failure("render " + q(in / "ok.png") + out + " --dpi 1e7", 2, "--dpi", d);
  expect_failure(
      "render " + q(in / "ok.png") + " -o " + q(dir / "out.png") + " --size 5000x5000mm --dpi 1000",
      2, "too large", d);
  expect_failure("render " + q(in / "ok.png") + " -o " + q(dir / "nowhere" / "out.png"), 4,
                 "does not exist", d);
  if (::geteuid() != 0) {  // root writes anywhere
    fs::create_directory(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    expect_failure("render " + q(in / "ok.png") + " -o " + q(dir / "ro" / "out.png"), 4,
                   "not writable", d);
    fs::permissions(dir / "ro", fs::perms::owner_all);
  }
}

}  // namespace
}  // namespace stipple::test
