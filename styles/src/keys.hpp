#pragma once
// The keys of a preset as data: one Field per declaration of style_keys.def, each reading a
// user's value into a Style with its type and range check and writing it back as TOML. The
// loader (load.cpp, the only file that sees toml++) turns TOML nodes and --set text into
// Values and hands them here, so files and --set share every check.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "stipple/styles/error.hpp"
#include "stipple/styles/style.hpp"

namespace stipple::styles::detail {

using Kind = StyleError::Kind;

struct Location {
  std::string file;
  int line = 0;
  int column = 0;
};

[[noreturn]] void fail(Kind kind, const Location& where, std::string message);

// A value as the user wrote it, before it is checked against the key's type.
struct Value {
  enum class Type { boolean, integer, floating, string, array, other };
  Type type = Type::other;
  bool boolean = false;
  std::int64_t integer = 0;
  double floating = 0;
  std::string string;
  std::string type_name;  // "a string", "an array", ... for messages
  Location where;
  std::vector<Value> items;  // an array's elements, each with its own location
};

// What TOML type a key takes: --set reads bare text by it, and wrong-type messages name it.
enum class FieldKind { boolean, integer, number, text, number_or_auto, text_list };

struct Field {
  std::string_view key;  // dotted: "tone.gamma"
  FieldKind kind;
  std::string doc;  // the values it accepts and its help line: to_toml's comment
  /// Checks `value` (type and range, naming `key` and value.where) and stores it in `style`;
  /// on error `style` is unchanged.
  std::function<void(Style& style, const Value& value)> set;
  std::function<std::string(const Style&)> get;  // the value as TOML text
};

/// Every key, in the order of style_keys.def.
const std::vector<Field>& fields();
const Field* find_field(std::string_view key);  // nullptr for an unknown key
/// True when `name` is a table of keys ("tone"), so a plain value there is a wrong type.
bool is_section(std::string_view name);
[[noreturn]] void unknown_key(const Location& where, std::string_view key);

// One layer of settings (a file, or the whole --set list): remembers where each key was set,
// so that a check spanning keys blames the one set last.
class Layer {
 public:
  explicit Layer(std::string file) : file_(std::move(file)) {}
  void apply(Style& style, const Field& field, const Value& value);
  /// The checks that span keys, on the style after the whole layer.
  void check(const Style& style) const;

 private:
  struct Blame {
    Location where;
    std::string_view key;
  };
  Blame blame(const std::vector<std::string_view>& keys) const;  // keys: not empty

  std::string file_;
  std::map<std::string, std::pair<Location, int>, std::less<>> set_at_;
  int count_ = 0;
};

// Helpers the loader shares.
const std::string& read_string(const Value& value, std::string_view key);
bool valid_utf8(std::string_view text);
std::string quote(std::string_view text);  // a TOML basic string
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace stipple::styles::detail
