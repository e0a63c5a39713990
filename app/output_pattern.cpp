#include "output_pattern.hpp"

#include "command.hpp"

namespace stipple::app {

namespace fs = std::filesystem;

OutputPattern::OutputPattern(const std::string& option, const std::string& text)
    : option_(option), text_(text) {
  auto fail = [&](const std::string& problem) {
    return CommandError(exit_usage, option + " " + text + ": " + problem +
                                        " (placeholders: {stem}, {name}, {dir}; {{ and }} "
                                        "for a brace)");
  };
  std::string literal;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
      literal += c;
      ++i;
    } else if (c == '}') {
      throw fail("a '}' that closes no placeholder");
    } else if (c == '{') {
      const std::size_t close = text.find('}', i);
      if (close == std::string::npos) throw fail("a '{' that is never closed");
      const std::string key = text.substr(i + 1, close - i - 1);
      Part part;
      if (key == "stem") {
        part = Part::stem;
      } else if (key == "name") {
        part = Part::name;
      } else if (key == "dir") {
        part = Part::dir;
      } else {
        throw fail("unknown placeholder {" + key + "}");
      }
      if (!literal.empty()) pieces_.push_back({Part::literal, std::move(literal)});
      literal.clear();
      pieces_.push_back({part, {}});
      ++placeholders_;
      i = close;
    } else {
      literal += c;
    }
  }
  if (!literal.empty()) pieces_.push_back({Part::literal, std::move(literal)});
}

fs::path OutputPattern::expand(const fs::path& photo) const {
  std::string out;
  for (const Piece& piece : pieces_) {
    switch (piece.part) {
      case Part::literal:
        out += piece.literal;
        break;
      case Part::stem:
        out += photo.stem().string();
        break;
      case Part::name:
        out += photo.filename().string();
        break;
      case Part::dir:
        out += photo.has_parent_path() ? photo.parent_path().string() : std::string(".");
        break;
    }
  }
  return out;
}

}  // namespace stipple::app
