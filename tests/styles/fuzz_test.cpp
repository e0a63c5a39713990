// A seeded random-mutation fuzzer of the preset loader and of --set: every mutant must either
// load (and then round-trip exactly) or throw StyleError with a sane position; nothing may
// crash or throw anything else. Deterministic: the same seed gives the same mutants, so a
// failure reproduces; the failing input is printed, and belongs in regressions/ once fixed.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "stipple/styles/load.hpp"
#include "test_support.hpp"

namespace stipple::styles {
namespace {

// Tokens that reach deeper than random bytes: TOML syntax, edge values, every enum name.
const std::vector<std::string> tokens = {"[",
                                         "]",
                                         "[[",
                                         "]]",
                                         "=",
                                         "\"",
                                         "'",
                                         "\"\"\"",
                                         "'''",
                                         "#",
                                         ".",
                                         ",",
                                         "{",
                                         "}",
                                         "\n",
                                         "\\",
                                         "\\u0000",
                                         "\\uD800",
                                         "\r\n",
                                         "\t",
                                         " ",
                                         "0",
                                         "-0",
                                         "+1",
                                         "-1",
                                         "1e400",
                                         "-1e400",
                                         "1e-400",
                                         "nan",
                                         "-nan",
                                         "inf",
                                         "-inf",
                                         "0x7f",
                                         "0o7",
                                         "0b1",
                                         "1_0",
                                         "9223372036854775807",
                                         "-9223372036854775808",
                                         "9223372036854775808",
                                         "1979-05-27",
                                         "07:32:00",
                                         "1979-05-27T07:32:00Z",
                                         "true",
                                         "false",
                                         "\"auto\"",
                                         "auto",
                                         "\"#ff0000\"",
                                         "\"#fff\"",
                                         "\"#ff000080\"",
                                         "\"transparent\"",
                                         "\"circle\"",
                                         "\"square\"",
                                         "\"strokes\"",
                                         "\"relative\"",
                                         "\"mm\"",
                                         "\"in\"",
                                         "\"px\"",
                                         "\"paper\"",
                                         "\"fine\"",
                                         "\"fuzz.toml\"",
                                         "\"./fuzz.toml\"",
                                         "inherits",
                                         "name",
                                         "description",
                                         "tone",
                                         "dots",
                                         "edges",
                                         "page",
                                         "svg",
                                         "sampling",
                                         "radius",
                                         "margin",
                                         "width",
                                         "black_point",
                                         "white_point",
                                         "[1, 2]",
                                         "{ a = 1 }",
                                         "\xff",
                                         "\xc3\xa9",
                                         "\xe2\x82",
                                         "\xf0\x9f\x98\x80"};

std::string random_token(std::mt19937_64& rng) {
  return tokens[std::uniform_int_distribution<std::size_t>(0, tokens.size() - 1)(rng)];
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      lines.push_back(text.substr(begin));
      break;
    }
    lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (std::size_t i = 0; i < lines.size(); ++i) text += (i ? "\n" : "") + lines[i];
  return text;
}

std::string mutate(std::string text, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n)(rng); };
  const int mutations = 1 + static_cast<int>(pick(3));
  for (int m = 0; m < mutations; ++m) {
    switch (pick(8)) {
      case 0:  // flip a bit
        if (!text.empty()) text[pick(text.size() - 1)] ^= static_cast<char>(1 << pick(7));
        break;
      case 1:  // insert a token
        text.insert(pick(text.size()), random_token(rng));
        break;
      case 2:  // delete a range
        if (!text.empty()) {
          const std::size_t at = pick(text.size() - 1);
          text.erase(at, pick(std::min<std::size_t>(16, text.size() - at)));
        }
        break;
      case 3: {  // duplicate or drop a line
        auto lines = split_lines(text);
        const std::size_t i = pick(lines.size() - 1);
        if (pick(1)) {
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
        } else {
          lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
        }
        text = join_lines(lines);
        break;
      }
      case 4: {  // swap two lines
        auto lines = split_lines(text);
        std::swap(lines[pick(lines.size() - 1)], lines[pick(lines.size() - 1)]);
        text = join_lines(lines);
        break;
      }
      case 5: {  // replace the value of a key = value line
        auto lines = split_lines(text);
        std::string& line = lines[pick(lines.size() - 1)];
        const auto equals = line.find('=');
        if (equals != std::string::npos)
          line = line.substr(0, equals + 1) + " " + random_token(rng);
        text = join_lines(lines);
        break;
      }
      case 6:  // truncate
        text.resize(pick(text.size()));
        break;
      case 7:  // a random byte anywhere
        text.insert(pick(text.size()), 1, static_cast<char>(pick(255)));
        break;
      default:  // replace a range by a token
        if (!text.empty()) {
          const std::size_t at = pick(text.size() - 1);
          text.replace(at, pick(std::min<std::size_t>(8, text.size() - at)), random_token(rng));
        }
    }
  }
  return text;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c >= 0x7f || c == '"' || c == '\\') {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x", c);
      out += buffer;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
}

enum class Outcome { loaded, rejected, broken };

// The loader's contract on one input; reports and returns `broken` when it does not hold.
Outcome check_input(const std::string& text, const std::filesystem::path& folder) {
  try {
    const Style style = load_style_text(text, "fuzz.toml", folder);
    const Style again = load_style_text(to_toml(style), "fuzz.toml", folder);
    if (!(again == style)) {
      ADD_FAILURE() << "loaded but does not round-trip: \"" << escaped(text) << "\"";
      return Outcome::broken;
    }
    return Outcome::loaded;
  } catch (const StyleError& error) {
    const bool positioned = error.kind() != StyleError::Kind::not_found || error.line() > 0;
    if (error.file() == "fuzz.toml" && positioned &&
        (error.line() < 1 || error.column() < 1 ||
         static_cast<std::size_t>(error.line()) > line_count(text))) {
      ADD_FAILURE() << "bad position in \"" << error.what() << "\" for \"" << escaped(text) << "\"";
      return Outcome::broken;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw " << e.what() << " (not a StyleError) for \"" << escaped(text) << "\"";
    return Outcome::broken;
  }
  return Outcome::rejected;
}

TEST(Fuzz, MutatedPresetsLoadOrFailCleanly) {
  test::TempDir folder;  // `inherits` paths resolve here: an empty folder
  std::mt19937_64 rng(20240601);
  std::vector<std::string> seeds;
  for (const auto& preset : bundled_presets()) seeds.emplace_back(preset.source);
  // Every key once: the paper preset leaves them to the built-in defaults.
  seeds.push_back(to_toml(Style{}));
  seeds.push_back(to_toml(load_style("plotter"), {.standalone = false, .comments = true}));
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(STIPPLE_STYLES_TEST_DIR) + "/regressions")) {
    seeds.push_back(test::read_file(entry.path()));
  }
  int loaded = 0, failures = 0;
  constexpr int per_seed = 4000;
  for (const std::string& seed : seeds) {
    for (int i = 0; i < per_seed && failures < 10; ++i) {
      const std::string text = mutate(seed, rng);
      const Outcome outcome = check_input(text, folder.path());
      loaded += outcome == Outcome::loaded;
      failures += outcome == Outcome::broken;
    }
  }
  // Mutants that still load exercise the round trip; the mutator must not break everything.
  EXPECT_GT(loaded, static_cast<int>(seeds.size()) * per_seed / 20);
}

TEST(Fuzz, RandomOverridesApplyOrFailCleanly) {
  std::mt19937_64 rng(7);
  const std::vector<std::string> keys = style_keys();
  int applied = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::string> assignments;
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < n; ++k) {
      std::string key = keys[rng() % keys.size()];
      if (rng() % 8 == 0) key = mutate(key, rng);
      std::string value = random_token(rng);
      if (rng() % 4 == 0) value = mutate(value, rng);
      assignments.push_back(key + (rng() % 16 ? "=" : "") + value);
    }
    Style style = load_style("paper");
    const Style before = style;
    try {
      apply_overrides(style, assignments);
      ++applied;
      EXPECT_EQ(load_style_text(to_toml(style), "x.toml"), style) << assignments.front();
    } catch (const StyleError& error) {
      EXPECT_EQ(error.file(), "--set");
      EXPECT_GE(error.line(), 1);
      EXPECT_LE(error.line(), n);
      EXPECT_GE(error.column(), 1);
      EXPECT_EQ(style, before);  // strong guarantee
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw " << e.what() << " for " << escaped(assignments.front());
    }
  }
  EXPECT_GT(applied, 100);
}

}  // namespace
}  // namespace stipple::styles
