// The bundled presets: each loads, round-trips through to_toml, and looks like what it says.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "stipple/styles/load.hpp"

namespace stipple::styles {
namespace {

Style reload(const Style& style, const TomlOptions& options = {}) {
  return load_style_text(to_toml(style, options), "reloaded.toml");
}

TEST(Presets, AtLeastSixIncludingTheRequiredLooks) {
  std::set<std::string> names;
  for (const auto& preset : bundled_presets()) names.emplace(preset.name);
  EXPECT_GE(names.size(), 6u);
  for (const char* required : {"paper", "fine", "bold", "plotter", "inverted", "sepia"}) {
    EXPECT_TRUE(names.count(required)) << required;
  }
  EXPECT_TRUE(names.count(std::string(default_style_name)));
}

TEST(Presets, SortedByNameWithTheirSourceFile) {
  const auto& presets = bundled_presets();
  for (std::size_t i = 1; i < presets.size(); ++i) {
    EXPECT_LT(presets[i - 1].name, presets[i].name);
  }
  for (const auto& preset : presets) {
    EXPECT_EQ(preset.file, "styles/presets/" + std::string(preset.name) + ".toml");
    EXPECT_FALSE(preset.source.empty());
  }
}

TEST(Presets, EachLoadsWithItsNameAndADescription) {
  for (const auto& preset : bundled_presets()) {
    SCOPED_TRACE(preset.name);
    const Style style = load_style(preset.name);
    EXPECT_EQ(style.name, preset.name);
    EXPECT_FALSE(style.description.empty());
  }
}

TEST(Presets, EachRoundTripsExactly) {
  for (const auto& preset : bundled_presets()) {
    SCOPED_TRACE(preset.name);
    const Style style = load_style(preset.name);
    EXPECT_EQ(reload(style), style);
    EXPECT_EQ(reload(style, {.standalone = false, .comments = true}), style);
    // Standalone text needs no other preset; only the provenance differs.
    Style standalone = reload(style, {.standalone = true, .comments = false});
    EXPECT_TRUE(standalone.inherits.empty());
    standalone.inherits = style.inherits;
    EXPECT_EQ(standalone, style);
  }
}

TEST(Presets, StandaloneTextDoesNotNameItsParent) {
  const std::string text = to_toml(load_style("fine"), {.standalone = true, .comments = false});
  EXPECT_EQ(text.find("\ninherits"), std::string::npos) << text;
  EXPECT_NE(text.find("# derived from: inherits = \"paper\""), std::string::npos) << text;
}

TEST(Presets, LooksAreDistinct) {
  const auto& presets = bundled_presets();
  for (std::size_t i = 0; i < presets.size(); ++i) {
    for (std::size_t j = i + 1; j < presets.size(); ++j) {
      Style a = load_style(presets[i].name);
      Style b = load_style(presets[j].name);
      a.name = b.name, a.description = b.description, a.inherits = b.inherits;
      EXPECT_NE(a, b) << presets[i].name << " and " << presets[j].name << " look the same";
    }
  }
}

// Each key's value as to_toml writes it, by dotted key.
std::map<std::string, std::string> values_by_key(const Style& style) {
  std::map<std::string, std::string> values;
  std::istringstream lines(to_toml(style, {.standalone = true, .comments = false}));
  std::string section;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.size() - 2) + ".";
      continue;
    }
    const auto equals = line.find(" = ");
    values[section + line.substr(0, equals)] = line.substr(equals + 3);
  }
  return values;
}

// The built-in defaults are the one source of every value: the paper preset only names them.
TEST(Presets, PaperIsTheBuiltInDefaults) {
  const auto paper = values_by_key(load_style("paper"));
  const auto defaults = values_by_key(Style{});
  ASSERT_EQ(paper.size(), style_keys().size());
  for (const std::string& key : style_keys()) {
    ASSERT_TRUE(defaults.count(key) && paper.count(key)) << key;
    EXPECT_EQ(paper.at(key), defaults.at(key)) << key << ": paper.toml differs from Style{}";
  }
  EXPECT_EQ(load_style("paper"), Style{});
}

TEST(Presets, PaperIsFigureOne) {
  const Style paper = load_style("paper");
  EXPECT_DOUBLE_EQ(paper.density.spacing, std::sqrt(2.0));
  EXPECT_EQ(paper.density.unit, Unit::px);
  EXPECT_EQ(paper.tone.contrast, 9.0);
  EXPECT_TRUE(paper.sampling.sift);
  EXPECT_TRUE(paper.edges.enabled);
  EXPECT_TRUE(paper.inherits.empty());
}

TEST(Presets, PlotterIsMillimetresStrokesShortTravelLayers) {
  const Style plotter = load_style("plotter");
  EXPECT_EQ(plotter.density.unit, Unit::mm);
  EXPECT_EQ(plotter.page.unit, Unit::mm);
  EXPECT_EQ(plotter.svg.mode, SvgMode::strokes);
  EXPECT_TRUE(plotter.svg.optimize_travel);
  EXPECT_TRUE(plotter.svg.layer_per_color);
  ASSERT_TRUE(plotter.page.width && plotter.page.height);
  EXPECT_EQ(*plotter.page.width, 210.0);
  EXPECT_EQ(*plotter.page.height, 297.0);
}

TEST(Presets, InvertedIsWhiteOnBlack) {
  const Style inverted = load_style("inverted");
  EXPECT_TRUE(inverted.tone.invert);
  EXPECT_EQ(inverted.paper.color, (Color{0, 0, 0, 255}));
  EXPECT_EQ(inverted.dots.color, (Color{255, 255, 255, 255}));
}

TEST(Presets, FineIsFinerAndBoldIsBolderThanPaper) {
  const Style paper = load_style("paper"), fine = load_style("fine"), bold = load_style("bold");
  EXPECT_LT(fine.density.spacing, paper.density.spacing);
  EXPECT_LT(fine.dots.radius, paper.dots.radius);
  EXPECT_GT(bold.density.spacing, paper.density.spacing);
  EXPECT_GT(bold.dots.radius, paper.dots.radius);
}

TEST(Presets, ColoredInksAreNotGray) {
  for (const char* name : {"sepia", "indigo"}) {
    const Color ink = load_style(name).dots.color;
    EXPECT_FALSE(ink.r == ink.g && ink.g == ink.b) << name;
  }
}

TEST(Presets, TheDefaultStyleIsValidAndRoundTrips) {
  EXPECT_EQ(reload(Style{}), Style{});
}

TEST(Colors, ParseAndFormat) {
  EXPECT_EQ(parse_color("#ff8000"), (Color{255, 128, 0, 255}));
  EXPECT_EQ(parse_color("#FF8000"), (Color{255, 128, 0, 255}));
  EXPECT_EQ(parse_color("#f80"), (Color{255, 136, 0, 255}));
  EXPECT_EQ(parse_color("#ff800080"), (Color{255, 128, 0, 128}));
  EXPECT_EQ(parse_color("transparent"), (Color{0, 0, 0, 0}));
  EXPECT_EQ(parse_color("white"), (Color{255, 255, 255, 255}));
  for (const char* bad :
       {"", "#", "#ff", "#ff80", "#ff800", "#gg0000", "ff0000", "#ff0000ff0", "Black", "#ff 000"}) {
    EXPECT_FALSE(parse_color(bad)) << bad;
  }
  EXPECT_EQ(format_color({255, 128, 0, 255}), "#ff8000");
  EXPECT_EQ(format_color({1, 2, 3, 4}), "#01020304");
  for (int a : {0, 1, 254, 255}) {
    const Color color{12, 200, 7, static_cast<std::uint8_t>(a)};
    EXPECT_EQ(parse_color(format_color(color)), color);
  }
}

}  // namespace
}  // namespace stipple::styles
