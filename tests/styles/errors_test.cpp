// Every kind of mistake gives its message at the right FILE:LINE:COLUMN. Positions are
// 1-based and were counted by hand from the inputs below.

#include <gtest/gtest.h>

#include "stipple/styles/load.hpp"

namespace stipple::styles {
namespace {

using Kind = StyleError::Kind;

struct Case {
  const char* text;
  Kind kind;
  const char* what;
};

void expect_error(const Case& c) {
  SCOPED_TRACE(c.text);
  try {
    load_style_text(c.text, "t.toml");
    ADD_FAILURE() << "loaded without an error";
  } catch (const StyleError& error) {
    EXPECT_EQ(std::string(error.what()), c.what);
    EXPECT_EQ(error.kind(), c.kind);
    EXPECT_EQ(error.file(), "t.toml");
  }
}

void expect_set_error(const std::vector<std::string>& assignments, Kind kind,
                      const std::string& what) {
  SCOPED_TRACE(assignments.back());
  Style style;
  try {
    apply_overrides(style, assignments);
    ADD_FAILURE() << "applied without an error";
  } catch (const StyleError& error) {
    EXPECT_EQ(std::string(error.what()), what);
    EXPECT_EQ(error.kind(), kind);
    EXPECT_EQ(error.file(), "--set");
  }
}

TEST(Errors, MalformedToml) {
  for (const Case& c : {
           Case{"[dots]\nradius = \n", Kind::syntax,
                "t.toml:2:10: Error while parsing key-value pair: expected value, saw '\\n'"},
           Case{"[dots\nradius = 1\n", Kind::syntax,
                "t.toml:1:6: Error while parsing table header: expected ']', saw '\\n'"},
           Case{"[tone]\ngamma = 1.0\ngamma = 2.0\n", Kind::syntax,
                "t.toml:3:9: Error while parsing key-value pair: cannot redefine existing "
                "floating-point 'gamma'"},
           Case{"[tone]\ngamma = 1..0\n", Kind::syntax,
                "t.toml:2:11: Error while parsing floating-point: expected decimal digit or "
                "exponent, saw '.'"},
           // An unquoted color starts a comment: the value is missing.
           Case{"[dots]\ncolor = #ff0000\n", Kind::syntax,
                "t.toml:2:9: Error while parsing key-value pair: expected value, saw '#'"},
           Case{"\xff\xfe = 1\n", Kind::syntax, "t.toml:1:1: invalid UTF-8 sequence"},
           Case{"# caf\xc3\xa9\n\x80 = 1\n", Kind::syntax, "t.toml:2:1: invalid UTF-8 sequence"},
           // toml++ 3.3 has undefined behaviour on non-ASCII text outside basic strings and
           // comments; the loader rejects it first.
           Case{"[dots]\nradius = 1 \xc3\xa9\n", Kind::syntax,
                "t.toml:2:12: non-ASCII character outside a string or comment"},
           Case{"name = 'caf\xc3\xa9'\n", Kind::syntax,
                "t.toml:1:12: non-ASCII character in a 'literal' string: use a \"basic\" string "
                "(toml++ 3.3 cannot read it safely)"},
           Case{"name = \"\\\xc3\xa9\"\n", Kind::syntax,
                "t.toml:1:10: a backslash cannot escape a non-ASCII character"},
           // Columns after non-ASCII text count characters, as the user sees them.
           Case{"name = \"\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\" x\n", Kind::syntax,
                "t.toml:1:14: Error while parsing key-value pair: expected a comment or "
                "whitespace, saw 'x'"},
       }) {
    expect_error(c);
  }
}

TEST(Errors, UnknownKeysAtTheKey) {
  for (const Case& c : {
           Case{"[dots]\n  colour = \"#fff\"\n", Kind::unknown_key,
                "t.toml:2:3: unknown key 'dots.colour' (did you mean 'dots.color'?)"},
           Case{"[dot]\nradius = 1\n", Kind::unknown_key, "t.toml:1:2: unknown key 'dot'"},
           Case{"gamma = 2\n", Kind::unknown_key,
                "t.toml:1:1: unknown key 'gamma' (did you mean 'tone.gamma'?)"},
           Case{"[tone.extra]\nx = 1\n", Kind::unknown_key, "t.toml:1:7: unknown key 'tone.extra'"},
           // The first mistake in file order, though toml++ keeps keys sorted.
           Case{"[tone]\nzzz = 1\naaa = 2\n", Kind::unknown_key,
                "t.toml:2:1: unknown key 'tone.zzz'"},
       }) {
    expect_error(c);
  }
}

TEST(Errors, WrongTypesAtTheValue) {
  for (const Case& c : {
           Case{"[tone]\n  gamma = \"2\"\n", Kind::wrong_type,
                "t.toml:2:11: tone.gamma must be a number, not a string"},
           Case{"[tone]\ngamma = [1, 2]\n", Kind::wrong_type,
                "t.toml:2:9: tone.gamma must be a number, not an array"},
           Case{"[tone]\ngamma.x = 1\n", Kind::wrong_type,
                "t.toml:2:1: tone.gamma must be a number, not a table"},
           Case{"dots = 3\n", Kind::wrong_type, "t.toml:1:8: dots must be a table, not an integer"},
           Case{"[sampling]\nseed = 1.5\n", Kind::wrong_type,
                "t.toml:2:8: sampling.seed must be an integer, not a float"},
           Case{"[edges]\nenabled = \"yes\"\n", Kind::wrong_type,
                "t.toml:2:11: edges.enabled must be true or false, not a string"},
           Case{"[page]\nwidth = true\n", Kind::wrong_type,
                "t.toml:2:9: page.width must be a number or \"auto\", not a boolean"},
           Case{"[svg]\nmode = 1979-05-27\n", Kind::wrong_type,
                "t.toml:2:8: svg.mode must be a string, not a date"},
           Case{"inherits = 3\n", Kind::wrong_type,
                "t.toml:1:12: inherits must be a string, not an integer"},
       }) {
    expect_error(c);
  }
}

TEST(Errors, OutOfRangeAtTheValue) {
  for (const Case& c : {
           Case{"[sampling]\nseed = -3\n", Kind::out_of_range,
                "t.toml:2:8: sampling.seed must be in [0, 9223372036854775807], got -3"},
           Case{"[tone]\ngamma = 0\n", Kind::out_of_range,
                "t.toml:2:9: tone.gamma must be in (0, 10], got 0"},
           Case{"[tone]\ngamma = nan\n", Kind::out_of_range,
                "t.toml:2:9: tone.gamma must be in (0, 10], got nan"},
           Case{"[tone]\ngamma = inf\n", Kind::out_of_range,
                "t.toml:2:9: tone.gamma must be in (0, 10], got inf"},
           Case{"[dots]\nshape = \"hexagon\"\n", Kind::out_of_range,
                "t.toml:2:9: dots.shape must be one of circle, square, got \"hexagon\""},
           Case{"[dots]\ncolor = \"#ff\"\n", Kind::out_of_range,
                "t.toml:2:9: dots.color must be a color (\"#rgb\", \"#rrggbb\", \"#rrggbbaa\", "
                "black, white, gray, red, green, blue or transparent), got \"#ff\""},
           Case{"[page]\nwidth = \"big\"\n", Kind::out_of_range,
                "t.toml:2:9: page.width must be a number or \"auto\", got \"big\""},
           Case{"name = \"\"\n", Kind::out_of_range,
                "t.toml:1:8: name must have 1 to 64 bytes, got 0"},
           Case{"description = \"two\\nlines\"\n", Kind::out_of_range,
                "t.toml:1:15: description must be one line without control characters"},
           Case{"[density]\nunit = \"in\"\n", Kind::out_of_range,
                "t.toml:2:8: density.unit must be one of px, mm, got \"in\""},
       }) {
    expect_error(c);
  }
}

TEST(Errors, ChecksAcrossKeysBlameTheKeySetLast) {
  for (const Case& c : {
           Case{"[tone]\nwhite_point = 0.3\nblack_point = 0.5\n", Kind::out_of_range,
                "t.toml:3:15: tone.black_point (0.5) must be below tone.white_point (0.3)"},
           Case{"[page]\nwidth = 100\nmargin = 50\n", Kind::out_of_range,
                "t.toml:3:10: page.margin (50) leaves no room on a page.width of 100"},
           Case{"[dots]\nradius_mode = \"relative\"\nradius = 5\n", Kind::out_of_range,
                "t.toml:3:10: dots.radius must be in (0, 4] when dots.radius_mode is relative, "
                "got 5"},
           // Here the mode comes last, so it is the one blamed.
           Case{"[dots]\nradius = 5\nradius_mode = \"relative\"\n", Kind::out_of_range,
                "t.toml:3:15: dots.radius must be in (0, 4] when dots.radius_mode is relative, "
                "got 5"},
           // Lengths the renderer takes in spacings: the message names the key set last and
           // the ratio it broke, not the render flag (--dot-scale) the ratio stands for.
           Case{"[dots]\nradius = 2\n[density]\nspacing = 0.1\n", Kind::out_of_range,
                "t.toml:4:11: density.spacing = 0.1 makes dots.radius / density.spacing = 20, "
                "which must be in (0, 10]"},
           Case{"[density]\nspacing = 0.1\n[dots]\nradius = 2\n", Kind::out_of_range,
                "t.toml:4:10: dots.radius = 2 makes dots.radius / density.spacing = 20, which "
                "must be in (0, 10]"},
           Case{"[edges]\nwidth = 30\n", Kind::out_of_range,
                "t.toml:2:9: edges.width = 30 makes edges.width / density.spacing = "
                "21.213203435596423, which must be in (0, 10]"},
           Case{"[svg]\npen_width = 1e-320\n[density]\nspacing = 1e4\n", Kind::out_of_range,
                "t.toml:4:11: density.spacing = 10000 makes svg.pen_width / density.spacing = 0, "
                "which must be in (0, inf)"},
       }) {
    expect_error(c);
  }
}

TEST(Errors, ChecksAcrossKeysSeeTheInheritedValues) {
  // The parent's margin (15 mm on plotter) no longer fits the child's page.
  expect_error({"inherits = \"plotter\"\n[page]\nwidth = 30\n", Kind::out_of_range,
                "t.toml:3:9: page.margin (15) leaves no room on a page.width of 30"});
}

TEST(Errors, SetUsesItsPseudoFileTheAssignmentAndTheValueColumn) {
  expect_set_error({"foo"}, Kind::syntax, "--set:1:1: expected key=value, got \"foo\"");
  expect_set_error({"=1"}, Kind::syntax, "--set:1:1: expected key=value, got \"=1\"");
  expect_set_error({"dots.colr=red"}, Kind::unknown_key,
                   "--set:1:1: unknown key 'dots.colr' (did you mean 'dots.color'?)");
  expect_set_error({"tone.gamma=1", "tone.gamma=abc"}, Kind::wrong_type,
                   "--set:2:12: tone.gamma must be a number, not a string");
  expect_set_error({"  dots.radius =  -2"}, Kind::out_of_range,
                   "--set:1:18: dots.radius must be in (0, 1000], got -2");
  expect_set_error({"dots.color=\"#ff"}, Kind::syntax,
                   "--set:1:12: unterminated or malformed quoted string \"\\\"#ff\"");
  expect_set_error({"sampling.seed=1.5"}, Kind::wrong_type,
                   "--set:1:15: sampling.seed must be an integer, not a float");
  expect_set_error({"dots.shape=hex"}, Kind::out_of_range,
                   "--set:1:12: dots.shape must be one of circle, square, got \"hex\"");
  expect_set_error({"page.width=0"}, Kind::out_of_range,
                   "--set:1:12: page.width must be in (0, 1e+06], got 0");
  expect_set_error({"dots.color=#12345"}, Kind::out_of_range,
                   "--set:1:12: dots.color must be a color (\"#rgb\", \"#rrggbb\", "
                   "\"#rrggbbaa\", black, white, gray, red, green, blue or transparent), got "
                   "\"#12345\"");
  // A check across keys blames the assignment that broke it.
  expect_set_error({"tone.white_point=0.5", "dots.radius=1", "tone.black_point=0.6"},
                   Kind::out_of_range,
                   "--set:3:18: tone.black_point (0.6) must be below tone.white_point (0.5)");
  expect_set_error({"density.spacing=0.0001"}, Kind::out_of_range,
                   "--set:1:17: density.spacing = 0.0001 makes dots.radius / density.spacing = "
                   "9900, which must be in (0, 10]");
  // Relative radii are not in spacings; switching back to absolute makes them so.
  expect_set_error({"dots.radius_mode=relative", "dots.radius=3", "density.spacing=0.1",
                    "dots.radius_mode=absolute"},
                   Kind::out_of_range,
                   "--set:4:18: dots.radius_mode = absolute makes dots.radius / density.spacing = "
                   "30, which must be in (0, 10]");
  expect_set_error({"name=\xff"}, Kind::out_of_range, "--set:1:6: name is not valid UTF-8");
}

// A colour style's palette: each mistake at the element that makes it, or for a check across
// keys at the key set last.
TEST(Errors, InkPalettesAtTheInk) {
  expect_error({"[colors]\ninks = [\"cyan\", \"blurple\"]\n", Kind::out_of_range,
                "t.toml:2:17: colors.inks[2]: unknown ink name \"blurple\" (a color name such as "
                "cyan, magenta, yellow, black, red or blue, or name=#rrggbb)"});
  expect_error({"[colors]\ninks = [\n  \"teal=#0a9396\",\n  \"rust=#12x\",\n]\n",
                Kind::out_of_range,
                "t.toml:4:3: colors.inks[2]: \"#12x\" is not a color (\"#rgb\", \"#rrggbb\" or a "
                "name)"});
  expect_error({"[colors]\nseparation = \"palette\"\ninks = []\n", Kind::out_of_range,
                "t.toml:3:8: colors.inks is an empty palette: colors.separation = \"palette\" "
                "needs 1 to 16 inks"});
  expect_error({"[colors]\nseparation = \"cmyk\"\n", Kind::out_of_range,
                "t.toml:2:14: colors.inks is an empty palette: colors.separation = \"cmyk\" "
                "needs 1 to 16 inks"});
  expect_error({"[colors]\nseparation = \"cmyk\"\ninks = [\"cyan\", \"black\"]\n",
                Kind::out_of_range,
                "t.toml:3:8: colors.separation = \"cmyk\" needs 4 inks (cyan, magenta, yellow, "
                "black), got 2"});
  expect_error({"[colors]\nseparation = \"palette\"\nmixing = \"overprint\"\ninks = [\"red\"]\n",
                Kind::out_of_range,
                "t.toml:3:10: colors.mixing = \"overprint\" needs colors.separation = \"cmyk\", "
                "not \"palette\""});
  std::string many = "[colors]\ninks = [";
  for (int i = 0; i < 17; ++i) many += "\"i" + std::to_string(i) + "=#000\", ";
  many += "]\n";
  // The 17th element starts after 16 elements of 11 or 12 characters: column 9 + 10 * 11 + 6 * 12.
  expect_error({many.c_str(), Kind::out_of_range,
                "t.toml:2:191: colors.inks has more than 16 inks"});
  expect_error({"[colors]\ninks = [\"red\", \"red=#f00\"]\n", Kind::out_of_range,
                "t.toml:2:16: colors.inks[2]: two inks named \"red\""});
  expect_error({"[colors]\ninks = [\"half=#ff000080\"]\n", Kind::out_of_range,
                "t.toml:2:9: colors.inks[1]: an ink is opaque, got \"half=#ff000080\""});
  expect_error({"[colors]\ninks = \"cyan\"\n", Kind::wrong_type,
                "t.toml:2:8: colors.inks must be an array of strings, not a string"});
  expect_error({"[colors]\ninks = [1]\n", Kind::wrong_type,
                "t.toml:2:9: colors.inks[1] must be a string, not an integer"});
  // --set: a TOML array or bare comma-separated text, each element at its own column.
  expect_set_error({"colors.inks=cyan, nope"}, Kind::out_of_range,
                   "--set:1:19: colors.inks[2]: unknown ink name \"nope\" (a color name such as "
                   "cyan, magenta, yellow, black, red or blue, or name=#rrggbb)");
  expect_set_error({"colors.inks=[\"cyan\", \"x=#zz\"]"}, Kind::out_of_range,
                   "--set:1:22: colors.inks[2]: \"#zz\" is not a color (\"#rgb\", \"#rrggbb\" or a "
                   "name)");
  Style style;
  apply_overrides(style, {"colors.separation=palette", "colors.inks=black,teal=#0A9396"});
  ASSERT_EQ(style.colors.inks.size(), 2u);
  EXPECT_EQ(style.colors.inks[1].name, "teal");
  EXPECT_EQ(style.colors.inks[1].color, (Color{10, 147, 150, 255}));
}

TEST(Errors, NonAsciiInStringsAndCommentsIsFine) {
  // Including right after a line-ending backslash, which toml++ 3.3 alone cannot read (#190).
  const Style style = load_style_text(
      "# caf\xc3\xa9\nname = \"caf\xc3\xa9 \xf0\x9f\x98\x80\"\ndescription = \"\"\"\\\n  "
      "\xc2\xa7 x\"\"\"\n",
      "t.toml");
  EXPECT_EQ(style.name, "caf\xc3\xa9 \xf0\x9f\x98\x80");
  EXPECT_EQ(style.description, "\xc2\xa7 x");
  EXPECT_EQ(load_style_text(to_toml(style), "t.toml"), style);
  EXPECT_EQ(load_style_text("\xef\xbb\xbfname = \"bom\"\n", "t.toml").name, "bom");
}

TEST(Errors, WhatIsFileLineColumnMessage) {
  const StyleError error(Kind::syntax, "a.toml", 3, 7, "oops");
  EXPECT_STREQ(error.what(), "a.toml:3:7: oops");
  EXPECT_EQ(error.message(), "oops");
  EXPECT_STREQ(StyleError(Kind::not_found, "a.toml", 0, 0, "gone").what(), "a.toml: gone");
  EXPECT_STREQ(StyleError(Kind::not_found, "", 0, 0, "gone").what(), "gone");
}

}  // namespace
}  // namespace stipple::styles
