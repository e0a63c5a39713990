#pragma once
// The one exception type of the styles library: a user's mistake in a preset or an override.

#include <stdexcept>
#include <string>

namespace stipple::styles {

class StyleError : public std::runtime_error {
 public:
  enum class Kind {
    syntax,        // malformed TOML
    unknown_key,   // a key that no Style field reads
    wrong_type,    // e.g. a string where a number belongs
    out_of_range,  // a value of the right type that no Style accepts (range, enum, color)
    not_found,     // a style name or file that does not exist, or cannot be read
    inheritance,   // an inheritance cycle, or a chain too long
  };

  /// what() is exactly "FILE:LINE:COLUMN: message" (line and column 1-based); "FILE: message"
  /// when line is 0 (a file that cannot be read); just the message when there is no file
  /// either (an unknown style name on the command line).
  StyleError(Kind kind, std::string file, int line, int column, std::string message)
      : std::runtime_error(format(file, line, column, message)),
        kind_(kind),
        file_(std::move(file)),
        line_(line),
        column_(column),
        message_(std::move(message)) {}

  Kind kind() const { return kind_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, int line, int column,
                            const std::string& message) {
    if (file.empty()) return message;
    if (line <= 0) return file + ": " + message;
    return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
  }

  Kind kind_;
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

}  // namespace stipple::styles
