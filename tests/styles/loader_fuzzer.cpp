// libFuzzer entry point: the preset loader on arbitrary bytes, then --set on arbitrary lines.
// The contract is that of fuzz_test.cpp: load (and round-trip) or throw StyleError; anything
// else (a crash, a sanitizer report, another exception, a failed round trip) is a finding.

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "stipple/styles/load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stipple::styles;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Inheritance paths resolve in a folder that does not exist: no file is ever read.
    const Style style = load_style_text(text, "fuzz.toml", "/nonexistent-stipple-fuzz");
    if (!(load_style_text(to_toml(style), "fuzz.toml") == style)) std::abort();
  } catch (const StyleError&) {
  }
  // The same bytes as --set assignments, one per line.
  std::vector<std::string> assignments;
  std::size_t begin = 0;
  while (begin < text.size() && assignments.size() < 8) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    assignments.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  Style style;
  try {
    apply_overrides(style, assignments);
    if (!(load_style_text(to_toml(style), "fuzz.toml") == style)) std::abort();
  } catch (const StyleError&) {
  }
  return 0;
}
