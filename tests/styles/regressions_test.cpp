// Inputs that once crashed or misbehaved (found by fuzz_test.cpp, loader_fuzzer.cpp or by
// hand), kept so they never come back. Each regressions/*.toml starts with comment lines:
//   # regression: <what went wrong>
//   # expect: ok                     (loads, and round-trips exactly)
//   # expect: <kind> LINE:COLUMN     (throws StyleError of that kind at that position)
// Each regressions/*.set holds --set assignments, one a line after the same header (its
// positions count assignments, not file lines, as --set does).

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include "stipple/styles/load.hpp"
#include "test_support.hpp"

namespace stipple::styles {
namespace {

const std::filesystem::path regressions =
    std::filesystem::path(STIPPLE_STYLES_TEST_DIR) / "regressions";

const std::map<std::string, StyleError::Kind> kinds = {
    {"syntax", StyleError::Kind::syntax},         {"unknown_key", StyleError::Kind::unknown_key},
    {"wrong_type", StyleError::Kind::wrong_type}, {"out_of_range", StyleError::Kind::out_of_range},
    {"not_found", StyleError::Kind::not_found},   {"inheritance", StyleError::Kind::inheritance},
};

struct Expectation {
  bool ok = false;
  StyleError::Kind kind{};
  int line = 0, column = 0;
};

Expectation expectation_of(const std::string& text) {
  const auto at = text.find("# expect: ");
  EXPECT_NE(at, std::string::npos) << "no '# expect:' line";
  std::istringstream in(text.substr(at + 10, text.find('\n', at) - at - 10));
  std::string word;
  in >> word;
  Expectation expectation;
  if (word == "ok") {
    expectation.ok = true;
    return expectation;
  }
  EXPECT_TRUE(kinds.count(word)) << word;
  expectation.kind = kinds.count(word) ? kinds.at(word) : StyleError::Kind::syntax;
  char colon;
  in >> expectation.line >> colon >> expectation.column;
  return expectation;
}

void check(const std::filesystem::path& path, const std::function<Style()>& load) {
  const Expectation expected = expectation_of(test::read_file(path));
  try {
    const Style style = load();
    EXPECT_TRUE(expected.ok) << "loaded, but an error was expected";
    EXPECT_EQ(load_style_text(to_toml(style), "again.toml"), style);
  } catch (const StyleError& error) {
    EXPECT_FALSE(expected.ok) << error.what();
    EXPECT_EQ(error.kind(), expected.kind) << error.what();
    EXPECT_EQ(error.line(), expected.line) << error.what();
    EXPECT_EQ(error.column(), expected.column) << error.what();
  }
}

TEST(Regressions, EveryKeptInputBehaves) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(regressions)) {
    const std::filesystem::path path = entry.path();
    SCOPED_TRACE(path.filename().string());
    if (path.extension() == ".toml") {
      ++count;
      check(path, [&] { return load_style_file(path); });
    } else if (path.extension() == ".set") {
      ++count;
      check(path, [&] {
        std::vector<std::string> assignments;
        std::istringstream in(test::read_file(path));
        for (std::string line; std::getline(in, line);) {
          if (line.rfind("# ", 0) != 0) assignments.push_back(line);
        }
        Style style;
        apply_overrides(style, assignments);
        return style;
      });
    }
  }
  EXPECT_GT(count, 0);
}

}  // namespace
}  // namespace stipple::styles
