// `stipple styles` and `stipple styles show` through the real binary.

#include <gtest/gtest.h>

#include <sstream>

#include "stipple/styles/load.hpp"
#include "test_support.hpp"

namespace stipple::styles {
namespace {

using test::run_stipple;

const std::string data_dir = std::string(STIPPLE_STYLES_TEST_DIR) + "/data";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(StylesCommand, ListsEveryPresetOnOneLineWithItsDescription) {
  const auto result = run_stipple("styles");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto lines = lines_of(result.output);
  ASSERT_EQ(lines.size(), bundled_presets().size()) << result.output;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& preset = bundled_presets()[i];
    const Style style = load_style(preset.name);
    EXPECT_EQ(lines[i].rfind(std::string(preset.name) + " ", 0), 0u) << lines[i];
    EXPECT_NE(lines[i].find(style.description), std::string::npos) << lines[i];
    EXPECT_EQ(lines[i].find("(default)") != std::string::npos, preset.name == default_style_name);
  }
}

TEST(StylesCommand, ShowPrintsTheEffectivePresetThatLoadsBack) {
  test::TempDir dir;
  for (const auto& preset : bundled_presets()) {
    SCOPED_TRACE(preset.name);
    const auto result = run_stipple("styles show " + std::string(preset.name));
    ASSERT_EQ(result.exit_code, 0) << result.output;
    EXPECT_EQ(result.output, to_toml(load_style(preset.name)));
    test::write_file(dir / "shown.toml", result.output);
    Style shown = load_style((dir / "shown.toml").string());
    EXPECT_EQ(shown, load_style(preset.name));
  }
}

TEST(StylesCommand, ShowAppliesOverridesAndReadsFilesFromAnyFolder) {
  const auto result = run_stipple("styles show '" + data_dir +
                                  "/child.toml' --set 'dots.color=#0000ff' --set tone.gamma=2");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  Style expected = load_style(data_dir + "/child.toml");
  apply_overrides(expected, {"dots.color=#0000ff", "tone.gamma=2"});
  EXPECT_EQ(result.output, to_toml(expected));
}

TEST(StylesCommand, BundledPresetsDoNotDependOnTheWorkingFolder) {
  const auto result =
      test::run_command("cd / && '" + std::string(STIPPLE_BINARY) + "' styles show plotter");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(result.output, to_toml(load_style("plotter")));
}

TEST(StylesCommand, CommentsStillLoadBack) {
  test::TempDir dir;
  const auto result = run_stipple("styles show bold --comments");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("# (0, 10], "), std::string::npos) << result.output;
  test::write_file(dir / "bold.toml", result.output);
  EXPECT_EQ(load_style((dir / "bold.toml").string()), load_style("bold"));
}

TEST(StylesCommand, ErrorsAreOneLineWithTheirExitCode) {
  struct Case {
    std::string arguments;
    int exit_code;
    std::string output;
  };
  for (const Case& c : {
           Case{"styles show papr", 2,
                "stipple: error: unknown style 'papr' (did you mean 'paper'?); bundled styles: "},
           Case{"styles show paper --set dots.radius=-1", 2,
                "stipple: error: --set:1:13: dots.radius must be in (0, 1000], got -1\n"},
           Case{"styles show paper --set density.spacing=0.0001", 2,
                "stipple: error: --set:1:17: density.spacing = 0.0001 makes dots.radius / "
                "density.spacing = 9900, which must be in (0, 10]\n"},
           Case{"styles show paper --set dots.radius=1 --set nope=1", 2,
                "stipple: error: --set:2:1: unknown key 'nope'\n"},
           Case{"styles show '" + data_dir + "/wrong_type.toml'", 3,
                "stipple: error: " + data_dir +
                    "/wrong_type.toml:2:10: dots.radius must be a number, not a string\n"},
           Case{"styles show '" + data_dir + "/cycle_a.toml'", 3,
                "stipple: error: " + data_dir + "/cycle_b.toml:2:12: inheritance cycle: "},
           Case{"styles show /nonexistent/x.toml", 2,
                "stipple: error: /nonexistent/x.toml: cannot read style file: no such file\n"},
       }) {
    SCOPED_TRACE(c.arguments);
    const auto result = run_stipple(c.arguments);
    EXPECT_EQ(result.exit_code, c.exit_code) << result.output;
    EXPECT_EQ(result.output.rfind(c.output, 0), 0u) << result.output;
    EXPECT_EQ(lines_of(result.output).size(), 1u) << result.output;
  }
}

TEST(StylesCommand, ShowNeedsAStyle) {
  const auto result = run_stipple("styles show");
  EXPECT_EQ(result.exit_code, 2) << result.output;
}

}  // namespace
}  // namespace stipple::styles
