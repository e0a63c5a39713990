// Inheritance (bundled and file parents, cycles) and --set overrides.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "stipple/styles/load.hpp"

namespace stipple::styles {
namespace {

const std::filesystem::path data_dir = std::filesystem::path(STIPPLE_STYLES_TEST_DIR) / "data";

StyleError error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const StyleError& error) {
    return error;
  }
  ADD_FAILURE() << "no StyleError";
  return StyleError(StyleError::Kind::syntax, "", 0, 0, "");
}

TEST(Inheritance, ChildChangesTwoKeysAndKeepsTheRest) {
  const Style child = load_style((data_dir / "child.toml").string());
  Style expected = load_style("paper");
  expected.name = "child";  // a file's name defaults to its stem
  expected.description = "paper with a lighter midtone and red dots";
  expected.inherits = "paper";
  expected.tone.gamma = 1.5;
  expected.dots.color = {255, 0, 0, 255};
  EXPECT_EQ(child, expected);
}

TEST(Inheritance, DescriptionIsNotInherited) {
  const Style style = load_style_text("inherits = \"sepia\"\n", "mine.toml");
  EXPECT_EQ(style.name, "mine");
  EXPECT_EQ(style.description, "");
  EXPECT_EQ(style.dots.color, load_style("sepia").dots.color);
}

TEST(Inheritance, ChainsThroughFilesRelativeToTheInheritingFile) {
  const Style grandchild = load_style((data_dir / "grandchild.toml").string());
  Style expected = load_style((data_dir / "child.toml").string());
  expected.name = "grandchild";
  expected.description = "";
  expected.inherits = "child.toml";
  expected.dots.radius = 0.75;
  EXPECT_EQ(grandchild, expected);
}

TEST(Inheritance, BundledPresetsInheritPaper) {
  const Style fine = load_style("fine");
  EXPECT_EQ(fine.inherits, "paper");
  EXPECT_EQ(fine.paper.color, Style{}.paper.color);  // a key fine does not set
}

TEST(Inheritance, CycleIsAnErrorAtTheInheritsValue) {
  const std::string a = (data_dir / "cycle_a.toml").string();
  const std::string b = (data_dir / "cycle_b.toml").string();
  const StyleError error = error_of([&] { load_style(a); });
  EXPECT_EQ(error.kind(), StyleError::Kind::inheritance);
  EXPECT_EQ(std::string(error.what()), b + ":2:12: inheritance cycle: " + a + " -> " + b + " -> " +
                                           data_dir.string() + "/./cycle_a.toml");
}

TEST(Inheritance, SelfInheritanceIsACycle) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stipple-self-test";
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "self.toml") << "inherits = \"self.toml\"\n"; }
  const StyleError error = error_of([&] { load_style_file(dir / "self.toml"); });
  std::filesystem::remove_all(dir);
  EXPECT_EQ(error.kind(), StyleError::Kind::inheritance);
  EXPECT_EQ(error.line(), 1);
  EXPECT_EQ(error.column(), 12);
}

TEST(Inheritance, ErrorInTheParentNamesTheParentFile) {
  const StyleError error = error_of([] { load_style((data_dir / "bad_parent.toml").string()); });
  EXPECT_EQ(std::string(error.what()), (data_dir / "wrong_type.toml").string() +
                                           ":2:10: dots.radius must be a number, not a string");
}

TEST(Inheritance, UnknownParentIsAnErrorAtTheInheritsValue) {
  const StyleError error = error_of([] { load_style_text("\ninherits = \"papr\"\n", "x.toml"); });
  EXPECT_EQ(error.kind(), StyleError::Kind::not_found);
  EXPECT_EQ(std::string(error.what())
                .rfind("x.toml:2:12: unknown style 'papr' (did you mean "
                       "'paper'?); bundled styles: bold, ",
                       0),
            0u)
      << error.what();
}

TEST(Inheritance, MissingParentFileIsAnErrorAtTheInheritsValue) {
  const StyleError error =
      error_of([] { load_style_text("inherits = \"nope.toml\"\n", "x.toml", "/nonexistent"); });
  EXPECT_EQ(std::string(error.what()),
            "x.toml:1:12: cannot read style file /nonexistent/nope.toml: no such file");
}

TEST(Loading, UnknownNameAndMissingFile) {
  EXPECT_EQ(error_of([] { load_style("bolder"); }).kind(), StyleError::Kind::not_found);
  EXPECT_EQ(std::string(error_of([] { load_style("/nonexistent/x.toml"); }).what()),
            "/nonexistent/x.toml: cannot read style file: no such file");
  EXPECT_EQ(std::string(error_of([] { load_style("/tmp"); }).what()),
            "/tmp: cannot read style file: not a regular file");
}

TEST(Loading, FileWithoutSlashOrTomlEndingIsStillAFile) {
  EXPECT_EQ(load_style_file(data_dir / "child.toml").name, "child");
  EXPECT_TRUE(is_path_reference("a/b"));
  EXPECT_TRUE(is_path_reference("mine.toml"));
  EXPECT_FALSE(is_path_reference("paper"));
}

TEST(Loading, NameDefaultsToTheStemOnlyWhenThatIsAValidName) {
  EXPECT_EQ(load_style_text("", "dir/mine.toml").name, "mine");
  // A stem with a control character would serialize to text that cannot load back.
  const Style style = load_style_text("", "a\nb.toml");
  EXPECT_EQ(style.name, "style");
  EXPECT_EQ(load_style_text(to_toml(style), "x.toml"), style);
  EXPECT_EQ(load_style_text("", std::string(70, 'n') + ".toml").name, "style");
}

TEST(Overrides, WinOverThePreset) {
  Style style = load_style("fine");
  apply_overrides(style, {"dots.color=#ff0000", "tone.gamma=2", "edges.enabled=false",
                          "page.width=auto", "page.height=100", "sampling.seed=42",
                          "dots.shape=square", "name=my fine", "density.unit=mm"});
  EXPECT_EQ(style.dots.color, (Color{255, 0, 0, 255}));
  EXPECT_EQ(style.tone.gamma, 2.0);
  EXPECT_FALSE(style.edges.enabled);
  EXPECT_FALSE(style.page.width);
  EXPECT_EQ(style.page.height, 100.0);
  EXPECT_EQ(style.sampling.seed, 42u);
  EXPECT_EQ(style.dots.shape, DotShape::square);
  EXPECT_EQ(style.name, "my fine");
  EXPECT_EQ(style.density.unit, Unit::mm);
  // Untouched keys keep the preset's values.
  EXPECT_EQ(style.density.spacing, load_style("fine").density.spacing);
}

TEST(Overrides, LaterAssignmentsWin) {
  Style style;
  apply_overrides(style, {"dots.radius=0.7", "dots.radius = 0.9 "});
  EXPECT_EQ(style.dots.radius, 0.9);
}

TEST(Overrides, ValuesMayBeTomlOrBareText) {
  Style style;
  apply_overrides(style, {"dots.color=\"#00ff00\"", "description='quoted'", "name=12",
                          "tone.contrast=1_000", "edges.min_length=1e2"});
  EXPECT_EQ(style.dots.color, (Color{0, 255, 0, 255}));
  EXPECT_EQ(style.description, "quoted");
  EXPECT_EQ(style.name, "12");  // a name is text even when it looks like a number
  EXPECT_EQ(style.tone.contrast, 1000.0);
  EXPECT_EQ(style.edges.min_length, 100.0);
}

TEST(Overrides, ChecksSpanningKeysSeeTheWholeList) {
  // Raising black_point above the old white_point is fine when white_point moves too.
  Style style;
  apply_overrides(style, {"tone.white_point=0.4", "tone.black_point=0.2"});
  EXPECT_EQ(style.tone.black_point, 0.2);
  EXPECT_EQ(style.tone.white_point, 0.4);
}

TEST(Overrides, FailureLeavesTheStyleUnchanged) {
  Style style = load_style("bold");
  const Style before = style;
  EXPECT_THROW(apply_overrides(style, {"dots.radius=0.9", "dots.radius=-1"}), StyleError);
  EXPECT_EQ(style, before);
}

// The value to_toml wrote for a dotted key, found under its [section].
std::string value_in(const std::string& text, const std::string& key) {
  const auto dot = key.find('.');
  const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
  std::size_t from = section.empty() ? 0 : text.find("\n[" + section + "]\n");
  EXPECT_NE(from, std::string::npos) << key;
  const auto at = text.find("\n" + name + " = ", from);
  EXPECT_NE(at, std::string::npos) << key;
  const auto begin = at + name.size() + 4;
  return text.substr(begin, text.find('\n', begin) - begin);
}

TEST(Overrides, EveryKeyAcceptsTheValueToTomlWritesForIt) {
  const Style plotter = load_style("plotter");
  const std::string text = to_toml(plotter);
  std::vector<std::string> all;
  for (const std::string& key : style_keys()) {
    SCOPED_TRACE(key);
    const std::string value = value_in(text, key);
    Style style;
    apply_overrides(style, {key + "=" + value});
    EXPECT_EQ(value_in(to_toml(style), key), value);
    all.push_back(key + "=" + value);
  }
  Style style;
  apply_overrides(style, all);
  style.inherits = plotter.inherits;  // not settable
  EXPECT_EQ(style, plotter);
}

TEST(Overrides, InheritsCannotBeSet) {
  Style style;
  const StyleError error = error_of([&] { apply_overrides(style, {"inherits=bold"}); });
  EXPECT_EQ(std::string(error.what()),
            "--set:1:1: inherits cannot be overridden: choose the style itself with --style");
}

}  // namespace
}  // namespace stipple::styles
