#pragma once
// Output file names of a batch: one pattern per -o (or --points), expanded once per photo.

#include <filesystem>
#include <string>
#include <vector>

namespace stipple::app {

/// A file name with placeholders, each replaced by a part of the photo's path as given:
///   {stem}  its file name without the last extension ("camera" for photos/camera.png)
///   {name}  its file name ("camera.png")
///   {dir}   its folder ("photos"; "." for a bare file name)
///   {{ }}   a literal brace
/// Text without a placeholder is a plain file name, the same for every photo.
class OutputPattern {
 public:
  /// Throws CommandError(exit_usage) "OPTION PATTERN: problem" for an unknown placeholder,
  /// an unclosed one or a lone '}'.
  OutputPattern(const std::string& option, const std::string& text);

  bool has_placeholder() const { return placeholders_ > 0; }
  const std::string& text() const { return text_; }
  const std::string& option() const { return option_; }

  /// The file name for `photo`.
  std::filesystem::path expand(const std::filesystem::path& photo) const;

 private:
  enum class Part { literal, stem, name, dir };
  struct Piece {
    Part part;
    std::string literal;  // Part::literal only
  };
  std::string option_, text_;
  std::vector<Piece> pieces_;
  int placeholders_ = 0;
};

}  // namespace stipple::app
