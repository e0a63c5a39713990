// `stipple render --style/--set` end to end: every bundled preset renders and looks like its
// name, overrides win over the preset and flags over overrides, inheritance changes only the
// keys a child sets, and the effective style is recorded in the outputs.

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <tuple>

#include "image_writer.hpp"
#include "test_support.hpp"

namespace stipple::test {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

struct Rgb {
  double r = 0, g = 0, b = 0;
  double luminance() const { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }
};

// Mean sRGB color of the columns [x0, x1) of a PNG, as fractions of its width.
Rgb mean_color(const fs::path& png, double x0, double x1) {
  OIIO::ImageBuf in(png.string());
  EXPECT_TRUE(in.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << png << in.geterror();
  const auto& spec = in.spec();
  Rgb sum;
  std::size_t n = 0;
  for (int y = 0; y < spec.height; ++y) {
    for (int x = int(x0 * spec.width); x < int(x1 * spec.width); ++x) {
      float px[4] = {0, 0, 0, 1};
      in.getpixel(x, y, px, std::min(4, spec.nchannels));
      if (spec.nchannels < 3) px[1] = px[2] = px[0];
      sum.r += px[0], sum.g += px[1], sum.b += px[2];
      ++n;
    }
  }
  return {sum.r / n, sum.g / n, sum.b / n};
}

std::vector<std::string> bundled_styles() {
  const auto r = run_stipple("styles");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> names;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) names.push_back(line.substr(0, line.find(' ')));
  }
  return names;
}

class RenderStyle : public ::testing::Test {
 protected:
  void SetUp() override {
    // White left half, black right half, and one strong edge between them.
    std::vector<float> px(std::size_t(kWidth) * kHeight);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) px[std::size_t(y) * kWidth + x] = x < kWidth / 2;
    write_test_image(photo(), kWidth, kHeight, 1, px);
  }
  fs::path photo() const { return dir / "halves.png"; }

  // Renders with `options`, writing <name>.png, .svg and .csv; returns the output.
  std::string render(const std::string& name, const std::string& options) {
    const auto r = run_stipple("render " + q(photo()) + " -o " + q(dir / (name + ".png")) + " -o " +
                               q(dir / (name + ".svg")) + " --points " + q(dir / (name + ".csv")) +
                               " --dpi 60 " + options);
    EXPECT_EQ(r.exit_code, 0) << options << "\n" << r.output;
    return r.output;
  }
  std::string points(const std::string& name) { return read_file(dir / (name + ".csv")); }
  std::size_t dot_count(const std::string& name) {
    const std::string text = points(name);
    return std::size_t(std::count(text.begin(), text.end(), '\n')) - 1;
  }

  // Portrait, about A4 (1 : sqrt 2), so that the presets with a fixed A4 page (plotter) fill
  // their page and the halves measured below are picture, not bare margin.
  static constexpr int kWidth = 120, kHeight = 170;
  TempDir dir;
};

TEST_F(RenderStyle, EveryPresetRendersAndLooksItsPart) {
  const auto names = bundled_styles();
  ASSERT_GE(names.size(), 6u);
  std::map<std::string, Rgb> light, dark;
  for (const auto& name : names) {
    const std::string output = render(name, "--style " + name);
    EXPECT_NE(output.find("style " + name + ","), std::string::npos) << output;
    EXPECT_GT(dot_count(name), 100u) << name;
    light[name] = mean_color(dir / (name + ".png"), 0.05, 0.4);
    dark[name] = mean_color(dir / (name + ".png"), 0.6, 0.95);
  }
  for (const char* required : {"paper", "fine", "bold", "plotter", "inverted"})
    ASSERT_TRUE(light.count(required)) << required;
  for (const auto& name : names) {
    // Every look depicts the photo: the white half light, the black half dark.
    EXPECT_GT(light[name].luminance() - dark[name].luminance(), 0.25) << name;
  }
  // paper: black dots on bare white paper.
  EXPECT_GT(light["paper"].luminance(), 0.97);
  EXPECT_LT(dark["paper"].luminance(), 0.45);
  // inverted: white dots gather in the light half, the dark half is bare black paper.
  EXPECT_LT(dark["inverted"].luminance(), 0.03);
  EXPECT_GT(light["inverted"].luminance(), 0.3);
  // fine has more, smaller dots than paper, bold fewer, larger ones.
  EXPECT_GT(dot_count("fine"), dot_count("paper"));
  EXPECT_LT(dot_count("bold"), dot_count("paper"));
  // A colored ink: some preset's dark half is clearly not gray.
  bool colored = false;
  for (const auto& name : names) {
    const Rgb& c = dark[name];
    colored |= std::max({c.r, c.g, c.b}) - std::min({c.r, c.g, c.b}) > 0.08;
  }
  EXPECT_TRUE(colored);
  // plotter: an A4 portrait page, one short stroke per dot (no filled circles).
  OIIO::ImageBuf png((dir / "plotter.png").string());
  ASSERT_TRUE(png.init_spec(png.name(), 0, 0));
  EXPECT_NEAR(double(png.spec().height) / png.spec().width, 297.0 / 210.0, 0.01);
  const std::string svg = read_file(dir / "plotter.svg");
  EXPECT_NE(svg.find("width=\"210mm\" height=\"297mm\""), std::string::npos);
}

TEST_F(RenderStyle, OverridesWinOverThePresetAndFlagsOverOverrides) {
  render("red", "--style bold --set dots.color=#ff0000 --set edges.enabled=false");
  const Rgb red = mean_color(dir / "red.png", 0.6, 0.95);
  EXPECT_GT(red.r - red.g, 0.2);
  EXPECT_NEAR(red.g, red.b, 0.02);

  render("set5", "--style bold --set sampling.seed=5");
  render("flag5", "--style bold --seed 5");
  render("both", "--style bold --set sampling.seed=6 --seed 5");
  render("seed1", "--style bold");
  EXPECT_EQ(points("set5"), points("flag5"));
  EXPECT_EQ(points("both"), points("flag5"));
  EXPECT_NE(points("seed1"), points("flag5"));

  // --set dots.radius is the same as the --dot-scale flag it maps to.
  render("radius", "--style paper --set dots.radius=0.99 --no-edges");
  render("scale", "--style paper --dot-scale 0.7 --no-edges");
  EXPECT_NEAR(mean_color(dir / "radius.png", 0.6, 0.95).luminance(),
              mean_color(dir / "scale.png", 0.6, 0.95).luminance(), 0.01);
}

TEST_F(RenderStyle, TheDefaultStyleIsPhoto) {
  render("default", "");
  render("photo", "--style photo");
  EXPECT_EQ(points("default"), points("photo"));
  EXPECT_EQ(read_file(dir / "default.png"), read_file(dir / "photo.png"));
  render("paper", "--style paper");
  EXPECT_NE(read_file(dir / "default.png"), read_file(dir / "paper.png"));
}

TEST_F(RenderStyle, InheritanceChangesOnlyTheKeysTheChildSets) {
  write_file(dir / "child.toml",
             "inherits = \"fine\"\ndescription = \"fine in blue\"\n[dots]\ncolor = \"#0000ff\"\n"
             "[edges]\nenabled = false\n");
  render("child", "--style " + q(dir / "child.toml"));
  render("fine", "--style fine --no-edges");
  EXPECT_EQ(points("child"), points("fine"));
  const Rgb blue = mean_color(dir / "child.png", 0.6, 0.95);
  const Rgb black = mean_color(dir / "fine.png", 0.6, 0.95);
  EXPECT_GT(blue.b - blue.r, 0.2);
  EXPECT_NEAR(blue.luminance(), black.luminance(), 0.25);  // the same dots, another ink
  EXPECT_LT(std::max(black.b, black.r) - std::min(black.b, black.r), 0.01);

  // A grandchild of a file: inherits paths are relative to the file's folder.
  fs::create_directory(dir / "more");
  write_file(dir / "more" / "grandchild.toml",
             "inherits = \"../child.toml\"\n[sampling]\nseed = 9\n");
  render("grandchild", "--style " + q(dir / "more" / "grandchild.toml"));
  render("child9", "--style " + q(dir / "child.toml") + " --seed 9");
  EXPECT_EQ(points("grandchild"), points("child9"));
}

TEST_F(RenderStyle, EveryOutputRecordsTheEffectiveStyleAndSeed) {
  render("rec", "--style sepia --set sampling.seed=42 --set tone.gamma=1.3 --ink '#112233'");
  // The SVG writer escapes the TOML's quotes as XML requires.
  const std::string svg =
      std::regex_replace(read_file(dir / "rec.svg"), std::regex("&quot;"), "\"");
  for (const char* expected : {"name = \"sepia\"", "seed = 42", "gamma = 1.3",
                               "color = \"#112233\"", "halves.png", STIPPLE_VERSION}) {
    EXPECT_NE(svg.find(expected), std::string::npos) << expected;
  }
  // The recorded style alone repeats the render: write it out of the SVG and render with it.
  const auto begin = svg.find("name = \"sepia\"");
  ASSERT_NE(begin, std::string::npos);
  OIIO::ImageBuf png((dir / "rec.png").string());
  ASSERT_TRUE(png.init_spec(png.name(), 0, 0));
  const std::string text = png.spec().get_string_attribute("stipple:style");
  ASSERT_NE(text.find("seed = 42"), std::string::npos) << "PNG text: " << text;
  write_file(dir / "recorded.toml", text);
  render("again", "--style " + q(dir / "recorded.toml"));
  EXPECT_EQ(points("again"), points("rec"));
}

TEST_F(RenderStyle, StyleMistakesFailWithTheStylesExitCodes) {
  const std::string base = "render " + q(photo()) + " -o " + q(dir / "out.png") + " ";
  auto expect = [&](const std::string& options, int code, const std::string& fragment) {
    const auto r = run_stipple(base + options);
    EXPECT_EQ(r.exit_code, code) << options << "\n" << r.output;
    EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << options;
  };
  expect("--style nosuch", 2, "nosuch");
  expect("--set dots.nosuch=1", 2, "--set:1:");
  expect("--set dots.radius=-1", 2, "--set:1:");
  expect("--style paper --ink notacolor", 2, "--ink");
  expect("--dpi 0", 2, "--dpi");
  // A check on a derived value names the key the user set, not a flag they never gave: the dot
  // radius in spacings (the --dot-scale flag's value), the edge width in spacings
  // (--stroke-scale), the raster resolution (--dpi).
  for (const auto& [set, message, flag] : {
           std::tuple{"density.spacing=0.0001",
                      "stipple: error: --set:1:17: density.spacing = 0.0001 makes dots.radius / "
                      "density.spacing = 9900, which must be in (0, 10]\n",
                      "--dot-scale"},
           std::tuple{"edges.width=18",
                      "stipple: error: --set:1:13: edges.width = 18 makes "
                      "edges.width / density.spacing = 10.285714285714286, "
                      "which must be in (0, 10]\n",
                      "--stroke-scale"},
           std::tuple{"page.dpi=0.5",
                      "stipple: error: --set:1:10: page.dpi must be in [1, 10000], got 0.5\n",
                      "--dpi"},
       }) {
    const auto r = run_stipple(base + "--set " + set);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.output, message);
    EXPECT_EQ(r.output.find(flag), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << set;
  }
  // The flag itself still names the flag, and the key it stands for.
  expect("--dot-scale 20", 2, "--dot-scale: dots.radius = ");
  write_file(dir / "bad.toml", "[dots]\nradius = \"big\"\n");
  expect("--style " + q(dir / "bad.toml"), 3, "bad.toml:2:");
}

}  // namespace
}  // namespace stipple::test
