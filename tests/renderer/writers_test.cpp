// The writers' guarantees (writers.hpp): metadata in every format, squares vs circles,
// plotter strokes, layers per ink, transparent paper, margins, byte-identical files.

#include "stipple/renderer/writers.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

namespace stipple::renderer {
namespace {

namespace fs = std::filesystem;
namespace OIIO = OIIO_NAMESPACE;
using test::read_file;
using test::TempDir;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A 100 x 100 drawing unit picture on a 100 x 100 mm page at 100 dpi (394 px).
struct Fixture {
  Drawing drawing;
  Page page;
  Fixture() {
    drawing.width = drawing.height = 100;
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) drawing.dots.push_back({10.0 + 20 * i, 10.0 + 20 * j, 4.0, 0});
    page.width_mm = page.height_mm = 100;
    page.dpi = 100;
  }
};

struct Raster {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;
  OIIO::ImageSpec spec;
  float at(int x, int y, int c) const {
    return pixels[(std::size_t(y) * width + x) * channels + c];
  }
  // Mean darkness 1 - v of channel 0 over the whole image.
  double darkness() const {
    double sum = 0;
    for (int i = 0; i < width * height; ++i) sum += 1 - pixels[std::size_t(i) * channels];
    return sum / (width * height);
  }
};

// How many times the PDF's content streams set a fill color (` rg`).
int pdf_color_settings(const fs::path& pdf) {
  const auto r = test::run_command(
      "/usr/bin/python3 -c \"import zlib,re,sys;d=open(sys.argv[1],'rb').read();"
      "print(b''.join(zlib.decompress(m) for m in re.findall("
      "rb'stream\\r?\\n(.*?)\\r?\\nendstream',d,re.S)).count(b' rg'))\" '" +
      pdf.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.exit_code == 0 ? std::stoi(r.output) : -1;
}

Raster read_raster(const fs::path& file) {
  auto in = OIIO::ImageInput::open(file.string());
  EXPECT_TRUE(in) << file;
  Raster r;
  if (!in) return r;
  r.spec = in->spec();
  r.width = r.spec.width;
  r.height = r.spec.height;
  r.channels = r.spec.nchannels;
  r.pixels.resize(std::size_t(r.width) * r.height * r.channels);
  EXPECT_TRUE(in->read_image(0, 0, 0, r.channels, OIIO::TypeDesc::FLOAT, r.pixels.data()));
  return r;
}

TEST(Writers, MetadataIsRecordedInEveryFormat) {
  Fixture f;
  const std::string style = "[dots]\nscale = 0.7 # <&\"'>\n";
  f.drawing.metadata = {{"stipple:style", style}, {"stipple:seed", "42"}};
  TempDir dir;
  for (const char* name : {"a.svg", "a.pdf", "a.png", "a.tif"})
    write_drawing(f.drawing, f.page, dir / name, output_format(name));

  const std::string svg = read_file(dir / "a.svg");
  EXPECT_NE(svg.find("<metadata>"), std::string::npos);
  EXPECT_NE(svg.find("key=\"stipple:style\">[dots]\nscale = 0.7 # &lt;&amp;&quot;'&gt;\n<"),
            std::string::npos)
      << svg.substr(0, 800);
  EXPECT_NE(svg.find("key=\"stipple:seed\">42<"), std::string::npos);

  const auto info = test::run_command("pdfinfo '" + (dir / "a.pdf").string() + "'");
  if (info.exit_code == 0) {
    EXPECT_NE(info.output.find("\"stipple:seed\" = \"42\""), std::string::npos) << info.output;
    EXPECT_NE(info.output.find("\"stipple:style\" = '''\n" + style + "'''"), std::string::npos)
        << info.output;
    EXPECT_NE(info.output.find("Creator:         stipple"), std::string::npos) << info.output;
  } else {
    // Without poppler: the Subject is there, as UTF-16 since the value has newlines.
    EXPECT_NE(read_file(dir / "a.pdf").find("/Subject"), std::string::npos);
  }

  const Raster png = read_raster(dir / "a.png");
  EXPECT_EQ(png.spec.get_string_attribute("stipple:style"), style);
  EXPECT_EQ(png.spec.get_string_attribute("stipple:seed"), "42");
  const Raster tif = read_raster(dir / "a.tif");
  EXPECT_NE(tif.spec.get_string_attribute("ImageDescription").find("\"stipple:seed\" = \"42\""),
            std::string::npos);
}

TEST(Writers, MetadataKeysMustFitAPngKeyword) {
  Fixture f;
  f.drawing.metadata = {{"has space", "x"}};
  TempDir dir;
  EXPECT_THROW(write_drawing(f.drawing, f.page, dir / "a.svg", OutputFormat::svg), RenderError);
}

TEST(Writers, SquaresCoverMoreInkThanCircles) {
  Fixture f;
  TempDir dir;
  write_drawing(f.drawing, f.page, dir / "c.png", OutputFormat::raster);
  f.drawing.shape = DotShape::square;
  write_drawing(f.drawing, f.page, dir / "s.png", OutputFormat::raster);
  write_drawing(f.drawing, f.page, dir / "s.svg", OutputFormat::svg);
  write_drawing(f.drawing, f.page, dir / "s.pdf", OutputFormat::pdf);
  const Raster c = read_raster(dir / "c.png"), s = read_raster(dir / "s.png");
  ASSERT_EQ(c.channels, 1);  // black on white: one gray channel
  // 25 dots of radius 4 mm on 100^2 mm: pi 16 * 25 / 1e4 against 64 * 25 / 1e4.
  EXPECT_NEAR(c.darkness(), std::numbers::pi * 16 * 25 / 1e4, 0.003);
  EXPECT_NEAR(s.darkness(), 64.0 * 25 / 1e4, 0.003);
  // A square's corner is ink, a circle's is paper: (10 + 3.5, 10 + 3.5) mm.
  const int corner = int(std::lround(13.5 / 25.4 * 100));
  EXPECT_LT(s.at(corner, corner, 0), 0.05);
  EXPECT_GT(c.at(corner, corner, 0), 0.95);
  const std::string svg = read_file(dir / "s.svg");
  EXPECT_EQ(count(svg, "<rect x="), 25u);
  EXPECT_EQ(count(svg, "<circle"), 0u);
  EXPECT_NE(svg.find("<rect x=\"6\" y=\"6\" width=\"8\" height=\"8\"/>"), std::string::npos);
}

TEST(Writers, StrokesModeDrawsOneSegmentPerDotAndNoFills) {
  Fixture f;
  f.drawing.dots.push_back({50, 50, 0.1, 0});  // 2r < pen: a zero-length segment, a round dot
  f.drawing.strokes.push_back({{0, 0}, {10, 10}});
  f.page.paper = {0.9, 0.9, 0.8};  // would be a filled background in circles mode
  TempDir dir;
  const SvgOptions options{.mode = SvgDotMode::strokes, .pen_width_mm = 0.5};
  write_drawing(f.drawing, f.page, dir / "p.svg", OutputFormat::svg, options);
  const std::string svg = read_file(dir / "p.svg");
  EXPECT_EQ(count(svg, "<path "), f.drawing.dots.size());
  EXPECT_EQ(count(svg, "<circle"), 0u);
  EXPECT_EQ(count(svg, "fill=\""), count(svg, "fill=\"none\"")) << svg.substr(0, 1200);
  EXPECT_NE(svg.find("stroke-linecap=\"round\""), std::string::npos);
  // Radius 4 mm, pen 0.5: from x = 10 - 3.75 to 10 + 3.75 at y = 10.
  EXPECT_NE(svg.find("<path d=\"M6.25 10h7.5\"/>"), std::string::npos);
  EXPECT_NE(svg.find("<path d=\"M50 50h0\"/>"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 1u);

  EXPECT_THROW(write_drawing(f.drawing, f.page, dir / "q.svg", OutputFormat::svg,
                             {.mode = SvgDotMode::strokes, .pen_width_mm = 0}),
               RenderError);
}

TEST(Writers, InksAreGroupedInLayersAndColors) {
  Fixture f;
  f.drawing.inks = {{"1 cyan", {0, 1, 1}}, {"2 magenta & co", {1, 0, 1}}};
  for (std::size_t i = 0; i < f.drawing.dots.size(); ++i) f.drawing.dots[i].ink = i % 2;
  TempDir dir;
  write_drawing(f.drawing, f.page, dir / "l.svg", OutputFormat::svg,
                {.mode = SvgDotMode::circles, .layer_per_ink = true});
  const std::string svg = read_file(dir / "l.svg");
  const auto cyan = svg.find("inkscape:label=\"1 cyan\"");
  const auto magenta = svg.find("inkscape:label=\"2 magenta &amp; co\"");
  ASSERT_NE(cyan, std::string::npos);
  ASSERT_NE(magenta, std::string::npos);
  EXPECT_LT(cyan, magenta);
  EXPECT_EQ(count(svg, "inkscape:groupmode=\"layer\""), 3u);  // two inks and the edges
  // 13 cyan dots (even indices) then 12 magenta ones.
  EXPECT_EQ(count(svg.substr(cyan, magenta - cyan), "<circle"), 13u);
  EXPECT_EQ(count(svg.substr(magenta), "<circle"), 12u);
  EXPECT_NE(svg.find("fill=\"#00ffff\"", cyan), std::string::npos);
  EXPECT_NE(svg.find("fill=\"#ff00ff\"", magenta), std::string::npos);

  // Without layer_per_ink: one "dots" layer holding one group per ink.
  write_drawing(f.drawing, f.page, dir / "g.svg", OutputFormat::svg);
  const std::string grouped = read_file(dir / "g.svg");
  EXPECT_EQ(count(grouped, "inkscape:groupmode=\"layer\""), 2u);
  EXPECT_NE(grouped.find("inkscape:label=\"dots\""), std::string::npos);
  EXPECT_EQ(count(grouped, "<circle"), 25u);

  // The raster is RGB, with the first dot (ink 0, at 10 mm) cyan and the second magenta.
  write_drawing(f.drawing, f.page, dir / "c.png", OutputFormat::raster);
  const Raster png = read_raster(dir / "c.png");
  ASSERT_EQ(png.channels, 3);
  const int p10 = int(std::lround(10 / 25.4 * 100)), p30 = int(std::lround(30 / 25.4 * 100));
  EXPECT_LT(png.at(p10, p10, 0), 0.05);
  EXPECT_GT(png.at(p10, p10, 1), 0.95);
  EXPECT_GT(png.at(p30, p10, 0), 0.95);
  EXPECT_LT(png.at(p30, p10, 1), 0.05);

  // PDF: one fill per ink batch, so each ink's color is set once.
  write_drawing(f.drawing, f.page, dir / "c.pdf", OutputFormat::pdf);
  EXPECT_EQ(pdf_color_settings(dir / "c.pdf"), 3);  // paper, cyan, magenta

  f.drawing.dots[0].ink = 2;
  EXPECT_THROW(write_drawing(f.drawing, f.page, dir / "x.svg", OutputFormat::svg), RenderError);
}

TEST(Writers, TransparentPaperHasAlphaZeroWhereNothingIsDrawn) {
  Fixture f;
  f.page.transparent_paper = true;
  f.page.paper = {0.5, 0.2, 0.1};  // never drawn
  TempDir dir;
  write_drawing(f.drawing, f.page, dir / "t.png", OutputFormat::raster);
  const Raster gray = read_raster(dir / "t.png");
  ASSERT_EQ(gray.channels, 2);  // black ink: gray + alpha
  EXPECT_EQ(gray.spec.alpha_channel, 1);
  EXPECT_EQ(gray.at(0, 0, 1), 0.0f);  // an empty pixel
  const int p10 = int(std::lround(10 / 25.4 * 100));
  EXPECT_EQ(gray.at(p10, p10, 1), 1.0f);  // a dot's center
  EXPECT_EQ(gray.at(p10, p10, 0), 0.0f);

  f.drawing.inks = {{"red", {1, 0, 0}}, {"blue", {0, 0, 1}}};
  f.drawing.dots[1].ink = 1;
  write_drawing(f.drawing, f.page, dir / "c.png", OutputFormat::raster);
  const Raster color = read_raster(dir / "c.png");
  ASSERT_EQ(color.channels, 4);
  EXPECT_EQ(color.at(0, 0, 3), 0.0f);
  EXPECT_EQ(color.at(p10, p10, 0), 1.0f);
  EXPECT_EQ(color.at(p10, p10, 3), 1.0f);

  write_drawing(f.drawing, f.page, dir / "t.pdf", OutputFormat::pdf);
  EXPECT_EQ(pdf_color_settings(dir / "t.pdf"), 2);  // red and blue; no paper
  write_drawing(f.drawing, f.page, dir / "t.svg", OutputFormat::svg);
  EXPECT_EQ(read_file(dir / "t.svg").find("id=\"paper\""), std::string::npos);
  f.page.transparent_paper = false;
  write_drawing(f.drawing, f.page, dir / "o.svg", OutputFormat::svg);
  EXPECT_NE(read_file(dir / "o.svg").find("id=\"paper\""), std::string::npos);
  EXPECT_THROW(
      write_drawing(f.drawing, Page{f.page.width_mm, f.page.height_mm, 0, 100, {}, {}, true},
                    dir / "t.jpg", OutputFormat::raster),
      RenderError);
}

TEST(Writers, MarginsShrinkAndCenterThePicture) {
  Drawing d;
  d.width = 200;
  d.height = 100;
  Page page{.width_mm = 300, .height_mm = 300, .margin_mm = 50};
  const Placement p = place(d, page);
  EXPECT_DOUBLE_EQ(p.scale_mm, 1.0);  // 200 mm wide inside 300 - 2 * 50
  EXPECT_DOUBLE_EQ(p.offset_x_mm, 50);
  EXPECT_DOUBLE_EQ(p.offset_y_mm, 100);

  Fixture f;
  f.page.margin_mm = 25;  // the picture is 50 mm, centered: the dot at 10 goes to 30 mm
  TempDir dir;
  write_drawing(f.drawing, f.page, dir / "m.svg", OutputFormat::svg);
  EXPECT_NE(read_file(dir / "m.svg").find("<circle cx=\"30\" cy=\"30\" r=\"2\"/>"),
            std::string::npos);
  write_drawing(f.drawing, f.page, dir / "m.png", OutputFormat::raster);
  const Raster png = read_raster(dir / "m.png");
  const int p10 = int(std::lround(10 / 25.4 * 100)), p30 = int(std::lround(30 / 25.4 * 100));
  EXPECT_GT(png.at(p10, p10, 0), 0.95);  // in the margin now
  EXPECT_LT(png.at(p30, p30, 0), 0.05);
  EXPECT_NEAR(png.darkness(), std::numbers::pi * 4 * 25 / 1e4, 0.002);

  f.page.margin_mm = 50;
  EXPECT_THROW(write_drawing(f.drawing, f.page, dir / "x.svg", OutputFormat::svg), RenderError);
  f.page.margin_mm = -1;
  EXPECT_THROW(write_drawing(f.drawing, f.page, dir / "x.svg", OutputFormat::svg), RenderError);
}

TEST(Writers, RepeatedWritesAreByteIdentical) {
  Fixture f;
  f.drawing.metadata = {{"stipple:seed", "1"}};
  f.drawing.inks = {{"a", {0.2, 0.2, 0.2}}, {"b", {0.6, 0.1, 0.1}}};
  f.drawing.dots[3].ink = 1;
  f.drawing.strokes.push_back({{1, 1}, {50, 60}, {90, 20}});
  TempDir dir;
  for (const char* ext : {".png", ".svg", ".pdf", ".tif"}) {
    const std::string a = std::string("a") + ext, b = std::string("b") + ext;
    write_drawing(f.drawing, f.page, dir / a, output_format(a));
    write_drawing(f.drawing, f.page, dir / b, output_format(b));
    const std::string bytes = read_file(dir / a);
    EXPECT_GT(bytes.size(), 100u) << ext;
    EXPECT_EQ(bytes, read_file(dir / b)) << ext;
  }
}

// A TIFF writer stamps the time of writing unless told one: two renders a second apart must
// still be the same bytes.
TEST(Writers, TiffWrittenASecondApartIsByteIdentical) {
  Fixture f;
  TempDir dir;
  write_drawing(f.drawing, f.page, dir / "a.tif", OutputFormat::raster);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_drawing(f.drawing, f.page, dir / "b.tif", OutputFormat::raster);
  EXPECT_EQ(read_file(dir / "a.tif"), read_file(dir / "b.tif"));
}

// WebP holds only RGB(A): a gray page goes to it as RGB, with the PNG's pixels.
TEST(Writers, GrayPageToWebpIsRgbWithThePngsPixels) {
  Fixture f;
  TempDir dir;
  write_drawing(f.drawing, f.page, dir / "a.webp", OutputFormat::raster);
  write_drawing(f.drawing, f.page, dir / "a.png", OutputFormat::raster);
  auto in = OIIO::ImageInput::open((dir / "a.webp").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec spec = in->spec();
  EXPECT_EQ(spec.nchannels, 3);
  std::vector<unsigned char> webp(std::size_t(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, webp.data()));
  auto png_in = OIIO::ImageInput::open((dir / "a.png").string());
  ASSERT_TRUE(png_in);
  ASSERT_EQ(png_in->spec().nchannels, 1);
  ASSERT_EQ(png_in->spec().width, spec.width);
  std::vector<unsigned char> png(std::size_t(spec.width) * spec.height);
  ASSERT_TRUE(png_in->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, png.data()));
  // WebP is written lossy by default: compare the mean darkness, and that dots are there.
  double sum_webp = 0, sum_png = 0;
  for (std::size_t i = 0; i < png.size(); ++i) {
    sum_webp += 255 - webp[3 * i + 1];
    sum_png += 255 - png[i];
  }
  EXPECT_GT(sum_png, 0);
  EXPECT_NEAR(sum_webp / sum_png, 1.0, 0.05);
}

// Round dots go to the PDF as zero-length round-capped strokes, those of one radius in one path,
// the others one by one: pdftoppm (what a user prints with) must show the same ink as the PNG,
// every dot counted once, the strokes' discs where the dots are.
TEST(Writers, PdfDotsShowTheSameInkAsThePng) {
  Fixture f;
  f.drawing.dots.clear();
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) f.drawing.dots.push_back({5.0 + 10 * i, 5.0 + 10 * j, 2.0, 0});
  for (int k = 0; k < 5; ++k) f.drawing.dots.push_back({10.0 + 20 * k, 10.0, 1.0 + 0.5 * k, 0});
  TempDir dir;
  write_drawing(f.drawing, f.page, dir / "a.png", OutputFormat::raster);
  write_drawing(f.drawing, f.page, dir / "a.pdf", OutputFormat::pdf);
  const auto dots =
      test::run_command("/usr/bin/python3 '" STIPPLE_SOURCE_DIR "/tests/render/pdf_dots.py' '" +
                        (dir / "a.pdf").string() + "'");
  ASSERT_EQ(dots.exit_code, 0) << dots.output;
  EXPECT_EQ(std::stoul(dots.output), f.drawing.dots.size());
  if (!fs::exists("/usr/bin/pdftoppm")) GTEST_SKIP() << "no pdftoppm";
  const auto r = test::run_command("/usr/bin/pdftoppm -r 100 -gray -png -singlefile '" +
                                   (dir / "a.pdf").string() + "' '" + (dir / "p").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Raster png = read_raster(dir / "a.png"), pdf = read_raster(dir / "p.png");
  ASSERT_EQ(pdf.width, png.width);
  EXPECT_NEAR(pdf.darkness(), png.darkness(), 0.01);
  // A stroked dot's centre is ink, the paper between two dots is not: (5, 5) and (10, 5) mm
  // (10 mm apart on a 100 mm page: the drawing unit is a millimetre here).
  const auto px = [](double mm) { return int(std::lround(mm / 25.4 * 100)); };
  EXPECT_LT(pdf.at(px(5), px(5), 0), 0.1);
  EXPECT_GT(pdf.at(px(10), px(5), 0), 0.9);
}

TEST(Writers, GrayInksGiveOneChannel) {
  Fixture f;
  f.drawing.inks = {{"dark", {0.2, 0.2, 0.2}}, {"light", {0.6, 0.6, 0.6}}};
  f.drawing.dots[1].ink = 1;
  f.page.paper = {0.95, 0.95, 0.95};
  TempDir dir;
  write_drawing(f.drawing, f.page, dir / "g.png", OutputFormat::raster);
  const Raster png = read_raster(dir / "g.png");
  ASSERT_EQ(png.channels, 1);
  const int p10 = int(std::lround(10 / 25.4 * 100)), p30 = int(std::lround(30 / 25.4 * 100));
  EXPECT_NEAR(png.at(p10, p10, 0), 0.2, 0.003);
  EXPECT_NEAR(png.at(p30, p10, 0), 0.6, 0.003);
  EXPECT_NEAR(png.at(0, 0, 0), 0.95, 0.003);
}

}  // namespace
}  // namespace stipple::renderer

namespace stipple::renderer {
namespace {

// The one-color raster path (A8 coverage) against the general one (RGB24), on tiny dots:
// two inks that differ by one level take the general path, and must give the same tone.
TEST(Writers, CoverageRasterAgreesWithTheColorRaster) {
  Drawing d;
  d.width = d.height = 100;
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i)
      d.dots.push_back({0.5 + i + 0.3 * ((i * 7 + j * 3) % 5) / 5, 0.5 + j, 0.25, 0});
  Page page{.width_mm = 100, .height_mm = 100, .dpi = 150};  // dots of radius 0.74 px
  TempDir dir;
  write_drawing(d, page, dir / "a.png", OutputFormat::raster);
  d.inks = {{"black", {0, 0, 0}}, {"almost", {1 / 255.0, 1 / 255.0, 1 / 255.0}}};
  for (std::size_t i = 0; i < d.dots.size(); i += 2) d.dots[i].ink = 1;
  write_drawing(d, page, dir / "b.png", OutputFormat::raster);
  const Raster a = read_raster(dir / "a.png"), b = read_raster(dir / "b.png");
  ASSERT_EQ(a.channels, 1);
  ASSERT_EQ(b.channels, 1);
  EXPECT_NEAR(a.darkness(), std::numbers::pi * 0.25 * 0.25, 0.01);
  EXPECT_NEAR(a.darkness(), b.darkness(), 0.004);
}

}  // namespace
}  // namespace stipple::renderer

namespace stipple::renderer {
namespace {

// The raster draws ink 0's dots, then ink 1's, then the edges on top, as SVG and PDF do; a
// dot half off the page keeps its on-page half; the PNG records the DPI.
TEST(Writers, RasterDrawsInksInOrderThenEdges) {
  Drawing d;
  d.width = d.height = 100;
  d.inks = {{"red", {1, 0, 0}}, {"blue", {0, 0, 1}}};
  d.dots = {{30, 30, 10, 1},
            {30, 30, 10, 0},           // same place: blue (ink 1) must be on top
            {0, 70, 10, 0}};           // half off the left edge
  d.strokes = {{{22, 30}, {38, 30}}};  // the edge, inside the blue dot
  d.stroke_width = 2;
  Page page{.width_mm = 100, .height_mm = 100, .dpi = 100, .ink = {0, 1, 0}};
  TempDir dir;
  write_drawing(d, page, dir / "o.png", OutputFormat::raster);
  const Raster png = read_raster(dir / "o.png");
  ASSERT_EQ(png.channels, 3);
  EXPECT_NEAR(png.spec.get_float_attribute("XResolution"), 100, 0.05);
  const auto px = [](double mm) { return int(mm / 25.4 * 100); };
  // Inside the dots, off the edge: blue.
  EXPECT_EQ(png.at(px(30), px(36), 0), 0.0f);
  EXPECT_EQ(png.at(px(30), px(36), 2), 1.0f);
  // On the edge: its green.
  EXPECT_EQ(png.at(px(30), px(30), 1), 1.0f);
  EXPECT_EQ(png.at(px(30), px(30), 2), 0.0f);
  // The half dot at the left edge: red, half of its area.
  EXPECT_EQ(png.at(0, px(70), 0), 1.0f);
  EXPECT_EQ(png.at(0, px(70), 1), 0.0f);
  double red = 0;  // left of 15 mm, only the half dot
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < px(15); ++x) red += 1 - png.at(x, y, 1);
  const double mm_per_px = 100.0 / png.width;  // (the raster size is rounded)
  EXPECT_NEAR(red * mm_per_px * mm_per_px / (std::numbers::pi * 100 / 2), 1.0, 1e-3);
}

// Overprinted inks multiply: cyan over magenta is blue, and a dot over a dot of its own ink
// prints that ink once (the ink's dots are one layer). The PDF (pdftoppm) and the SVG agree.
TEST(Writers, OverprintedInksMultiplyWhereTheyOverlap) {
  Drawing d;
  d.width = d.height = 100;
  d.overprint = true;
  d.inks = {{"cyan", {0, 1, 1}}, {"magenta", {1, 0, 1}}, {"yellow", {1, 1, 0}}};
  d.dots = {{30, 30, 12, 0},
            {40, 30, 12, 1},  // cyan and magenta, overlapping
            {70, 70, 12, 2},
            {76, 70, 12, 2}};  // two yellow dots, overlapping
  Page page{.width_mm = 100, .height_mm = 100, .dpi = 100};
  TempDir dir;
  write_drawing(d, page, dir / "o.png", OutputFormat::raster);
  write_drawing(d, page, dir / "o.pdf", OutputFormat::pdf);
  write_drawing(d, page, dir / "o.svg", OutputFormat::svg);
  EXPECT_NE(read_file(dir / "o.svg").find("mix-blend-mode:multiply"), std::string::npos);
  const auto px = [](double mm) { return int(mm / 25.4 * 100); };
  const auto expect_rgb = [&](const Raster& r, double x, double y, std::array<float, 3> rgb,
                              const char* what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.at(px(x), px(y), c), rgb[c], 0.02) << what << c;
  };
  for (const bool pdf : {false, true}) {
    if (pdf) {
      if (!fs::exists("/usr/bin/pdftoppm")) GTEST_SKIP() << "no pdftoppm";
      const auto r =
          test::run_command("/usr/bin/pdftoppm -r 100 -png -singlefile '" +
                            (dir / "o.pdf").string() + "' '" + (dir / "p").string() + "'");
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    const Raster r = read_raster(dir / (pdf ? "p.png" : "o.png"));
    const char* what = pdf ? "pdf channel " : "png channel ";
    expect_rgb(r, 22, 30, {0, 1, 1}, what);  // cyan alone
    expect_rgb(r, 48, 30, {1, 0, 1}, what);  // magenta alone
    expect_rgb(r, 35, 30, {0, 0, 1}, what);  // both: blue
    expect_rgb(r, 73, 70, {1, 1, 0}, what);  // yellow over yellow: yellow
    expect_rgb(r, 50, 90, {1, 1, 1}, what);  // paper
  }
}

// Exact-area dots: the one-color page's ink is the dots' area within 1/1000 (Cairo's
// flattened circles were off by up to 8% for small dots).
TEST(Writers, RasterInkIsTheDotsArea) {
  Drawing d;
  d.width = d.height = 100;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) d.dots.push_back({2.5 + 5 * i + 0.37 * (j % 3), 2.5 + 5 * j, 0.9});
  Page page{.width_mm = 100, .height_mm = 100, .dpi = 200};  // radius 7 px
  TempDir dir;
  write_drawing(d, page, dir / "a.png", OutputFormat::raster);
  const Raster png = read_raster(dir / "a.png");
  ASSERT_EQ(png.channels, 1);
  EXPECT_NEAR(png.darkness() / (400 * std::numbers::pi * 0.81 / 1e4), 1.0, 1e-3);
}

}  // namespace
}  // namespace stipple::renderer

namespace stipple::renderer {
namespace {

// Two dots that share a pixel are not independent coverage: small touching or overlapping
// dots, each composited with its own exact area, print lighter or darker than their union.
// The raster draws small dots on sub-pixels, so a fine stipple's ink is its union's area: here
// a square grid of dots of radius 2 px, 1.6 radii apart (each overlaps its four neighbours,
// never three at once), whose union is exact: per grid cell, one disk less two lenses.
TEST(Writers, SmallOverlappingDotsPrintTheAreaOfTheirUnion) {
  const double r = 0.5, s = 1.6 * r;  // drawing units; 100 dpi on 100 mm: 3.94 px a unit
  Drawing d;
  d.width = d.height = 100;
  for (int j = 0; j < 125; ++j)
    for (int i = 0; i < 125; ++i) d.dots.push_back({0.13 + s * i, 0.29 + s * j, r, 0});
  Page page{.width_mm = 100, .height_mm = 100, .dpi = 100};  // dots of radius 1.97 px
  TempDir dir;
  write_drawing(d, page, dir / "a.png", OutputFormat::raster);
  const Raster png = read_raster(dir / "a.png");
  ASSERT_EQ(png.channels, 1);
  const double lens = 2 * r * r * std::acos(s / (2 * r)) - 0.5 * s * std::sqrt(4 * r * r - s * s);
  const double union_share = (std::numbers::pi * r * r - 2 * lens) / (s * s);
  // The grid's inner part (the page edge cuts the outer dots): a margin of 2 units.
  const double px = png.width / 100.0;
  double sum = 0;
  int n = 0;
  for (int y = int(2 * px); y < int(98 * px); ++y)
    for (int x = int(2 * px); x < int(98 * px); ++x, ++n) sum += 1 - png.at(x, y, 0);
  EXPECT_NEAR(sum / n / union_share, 1.0, 0.005) << union_share;
}

}  // namespace
}  // namespace stipple::renderer
