// Colour styles end to end through the real CLI: every ink's sample is conflict-free and maximal
// on its own (the exact check), the colours of flat in-gamut patches come back (stipple tone
// --color), and the outputs carry one layer, one G-code section or file per ink.

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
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

// A colour points file: `x,y,r,ink`, the samples of each ink by its index.
std::map<int, std::vector<Sample>> read_ink_points(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x,y,r,ink");
  std::map<int, std::vector<Sample>> inks;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    Sample s;
    int ink = -1;
    char c1, c2, c3;
    std::istringstream ss(line);
    ss >> s.x >> c1 >> s.y >> c2 >> s.r >> c3 >> ink;
    EXPECT_TRUE(ss && ink >= 0) << line;
    inks[ink].push_back(s);
  }
  return inks;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class Color : public ::testing::Test {
 protected:
  TempDir dir;
};

// Each ink of every colour preset, on a colour photo: its own maximal, conflict-free sample of
// the photo (with its own seed), inside the photo, and as many dots drawn as the layer shows.
TEST_F(Color, EveryInksSampleIsConflictFreeAndMaximal) {
  const fs::path photo = fs::path(STIPPLE_SOURCE_DIR) / "gallery/photos/chelsea.png";
  OIIO::ImageBuf image(photo.string());
  ASSERT_TRUE(image.init_spec(image.name(), 0, 0));
  const double w = image.spec().width, h = image.spec().height;
  const std::vector<std::pair<std::string, std::vector<std::string>>> styles = {
      {"cmyk", {"cyan", "magenta", "yellow", "black"}},
      {"riso", {"pink", "blue", "yellow", "black"}},
      {"pens", {"black", "blue", "red", "yellow"}}};
  for (const auto& [style, names] : styles) {
    const int inks = int(names.size());
    SCOPED_TRACE(style);
    const auto r = run_stipple("render " + q(photo) + " --style " + style + " -o " +
                               q(dir / "c.svg") + " --points " + q(dir / "c.csv"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("of the dots overlap another ink's"), std::string::npos) << r.output;
    const auto points = read_ink_points(dir / "c.csv");
    ASSERT_EQ(int(points.size()), inks);
    for (const auto& [ink, samples] : points) {
      SCOPED_TRACE(ink);
      ASSERT_GT(samples.size(), 10u);
      EXPECT_TRUE(find_conflicts(samples).empty());
      const auto coverage = uncovered_power_vertices(samples, Domain{w, h});
      EXPECT_TRUE(coverage.covered()) << coverage.uncovered << " uncovered vertices";
      for (const auto& p : samples) ASSERT_TRUE(p.x >= 0 && p.x <= w && p.y >= 0 && p.y <= h);
    }
    // stipple check reads the same file and checks each ink on its own.
    const auto check = run_stipple("check " + q(dir / "c.csv") + " --width " +
                                   std::to_string(int(w)) + " --height " + std::to_string(int(h)));
    EXPECT_EQ(check.exit_code, 0) << check.output;
    EXPECT_NE(check.output.find("inks: " + std::to_string(inks) + "\n"), std::string::npos);
    EXPECT_EQ(count(check.output, "_valid: yes\n"), std::size_t(inks)) << check.output;
    // One Inkscape layer per ink, labelled with the ink's name (and one for the edges).
    const std::string svg = read_file(dir / "c.svg");
    EXPECT_EQ(count(svg, "id=\"ink"), std::size_t(inks));
    for (const std::string& name : names) {
      EXPECT_EQ(count(svg, "inkscape:groupmode=\"layer\" inkscape:label=\"" + name + "\""), 1u)
          << name;
    }
  }
}

// Flat patches of colours the CMYK inks can mix print those colours: the mean DE2000 of the
// blurred render against the photo (stipple tone --color) is small, and each patch's lightness
// follows the photo.
TEST_F(Color, FlatInGamutPatchesKeepTheirColour) {
  // Colours in the juxtaposition gamut of white, cyan, magenta, yellow and black.
  const std::array<std::array<float, 3>, 6> colours{{{0.9f, 0.6f, 0.5f},
                                                     {0.5f, 0.7f, 0.8f},
                                                     {0.8f, 0.8f, 0.4f},
                                                     {0.45f, 0.45f, 0.45f},
                                                     {0.7f, 0.5f, 0.8f},
                                                     {0.3f, 0.4f, 0.35f}}};
  const int side = 64, w = side * 3, h = side * 2;
  std::vector<float> px(std::size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        px[(std::size_t(y) * w + x) * 3 + c] = colours[std::size_t((y / side) * 3 + x / side)][c];
  write_test_image(dir / "p.png", w, h, 3, px);
  const auto r = run_stipple("render " + q(dir / "p.png") + " --style cmyk --no-edges -o " +
                             q(dir / "p-out.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto t =
      run_stipple("tone " + q(dir / "p.png") + " " + q(dir / "p-out.png") + " --color --json");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(t.output, m, std::regex("\"mean_delta_e\": ([0-9.eE+-]+)")))
      << t.output;
  EXPECT_LT(std::stod(m[1]), 5.0) << t.output;
  ASSERT_TRUE(std::regex_search(t.output, m, std::regex("\"lightness_bias\": ([0-9.eE+-]+)")))
      << t.output;
  EXPECT_LT(std::abs(std::stod(m[1])), 2.0) << t.output;
}

// The cmyk preset overprints its inks: the PDF (pdftoppm) and the SVG (Chromium) show the
// PNG's colours, mean DE2000 against the PNG (stipple tone --color) small.
TEST_F(Color, OverprintedPdfAndSvgShowThePngsColours) {
  const fs::path photo = fs::path(STIPPLE_SOURCE_DIR) / "gallery/photos/coffee.png";
  const auto r =
      run_stipple("render " + q(photo) + " --style cmyk -q --size 80x80mm --dpi 150 -o " +
                  q(dir / "a.png") + " -o " + q(dir / "a.pdf") + " -o " + q(dir / "a.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(count(read_file(dir / "a.svg"), "mix-blend-mode:multiply"), 4u);
  const auto delta_e = [&](const fs::path& other) {
    const auto t = run_stipple("tone " + q(dir / "a.png") + " " + q(other) + " --color --json");
    EXPECT_EQ(t.exit_code, 0) << t.output;
    std::smatch m;
    EXPECT_TRUE(std::regex_search(t.output, m, std::regex("\"mean_delta_e\": ([0-9.eE+-]+)")))
        << t.output;
    return m.size() > 1 ? std::stod(m[1]) : 1e9;
  };
  if (fs::exists("/usr/bin/pdftoppm")) {
    const auto p = run_command("/usr/bin/pdftoppm -r 600 -png -singlefile " + q(dir / "a.pdf") +
                               " " + q(dir / "pdf"));
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_LT(delta_e(dir / "pdf.png"), 1.5);
  }
  if (fs::exists("/usr/bin/chromium")) {
    // 80 mm = 302 CSS px; a page of that size shows the SVG at 1:1, at two device pixels per
    // CSS pixel (at one, Chromium's anti-aliasing of dots of a pixel or two prints them
    // lighter: DE2000 4.9 there, 1.6 here; without the blend, 15).
    const std::string c =
        test::chromium_screenshot(dir / "a.svg", 302, 2, dir / "svg.png", dir.path());
    ASSERT_TRUE(fs::exists(dir / "svg.png")) << c;
    EXPECT_LT(delta_e(dir / "svg.png"), 3.0);
  }
}

// A pen plotter's G-code: one file with a pause per pen change, or one file per pen.
TEST_F(Color, GcodeHasAPenChangePerInkOrAFilePerInk) {
  const fs::path photo = fs::path(STIPPLE_SOURCE_DIR) / "gallery/photos/coffee.png";
  auto r = run_stipple("render " + q(photo) + " --style pens --no-edges -q -o " +
                       q(dir / "a.gcode") + " -o " + q(dir / "a.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string gcode = read_file(dir / "a.gcode");
  EXPECT_EQ(count(gcode, "\nM0"), 3u) << "four pens, three changes";
  EXPECT_NE(gcode.find("G21"), std::string::npos);
  // As many pen-downs as dots (each dot one), and as many dots as the SVG has.
  const std::string svg = read_file(dir / "a.svg");
  const std::size_t dots = count(svg, "<path ");  // strokes mode: a segment a dot
  EXPECT_EQ(count(gcode, "\nM3 S90"), dots);
  r = run_stipple("render " + q(photo) + " --style pens --no-edges -q -o " + q(dir / "b.gcode") +
                  " --set gcode.per_ink_files=true --set gcode.pen_down=M5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::size_t total = 0;
  for (const char* pen : {"black", "blue", "red", "yellow"}) {
    ASSERT_TRUE(fs::exists(dir / ("b-" + std::string(pen) + ".gcode"))) << pen;
    const std::string file = read_file(dir / ("b-" + std::string(pen) + ".gcode"));
    EXPECT_EQ(count(file, "\nM0"), 0u);
    total += count(file, "\nM5");
  }
  EXPECT_EQ(total, dots);
  EXPECT_FALSE(fs::exists(dir / "b.gcode"));
}

// Bad palettes fail with one line naming the file, line and column, and write nothing.
TEST_F(Color, BadPalettesFailWithTheirPositionAndNoOutput) {
  const fs::path photo = fs::path(STIPPLE_SOURCE_DIR) / "gallery/photos/coffee.png";
  write_file(dir / "bad.toml", "inherits = \"cmyk\"\n[colors]\ninks = [\"cyan\", \"nope\"]\n");
  const auto r = run_stipple("render " + q(photo) + " --style " + q(dir / "bad.toml") + " -o " +
                             q(dir / "out.png"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(count(r.output, "\n"), 1u) << r.output;
  EXPECT_NE(r.output.find("bad.toml:3:17: colors.inks[2]: unknown ink name \"nope\""),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

}  // namespace
}  // namespace stipple::test
