// The only translation unit that sees toml++: preset text -> Style, and Style -> text.
//
// One table of fields (key, kind, range text, setter, getter) drives everything: reading
// files, reading --set, writing TOML and listing keys, so a key cannot be readable but not
// writable, or checked in one path and not the other.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>

#include <toml++/toml.h>

#include "bundled.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::styles {
namespace {

using Kind = StyleError::Kind;

constexpr int max_inheritance_depth = 16;
constexpr std::uintmax_t max_file_size = 1 << 20;  // presets are a few hundred bytes

struct Location {
  std::string file;
  int line = 0;
  int column = 0;
};

[[noreturn]] void fail(Kind kind, const Location& where, std::string message) {
  throw StyleError(kind, where.file, where.line, where.column, std::move(message));
}

// A value as the user wrote it, before it is checked against the key's type.
struct Value {
  enum class Type { boolean, integer, floating, string, other };
  Type type = Type::other;
  bool boolean = false;
  std::int64_t integer = 0;
  double floating = 0;
  std::string string;
  std::string type_name;  // "a string", "an array", ... for messages
  Location where;
};

// What a key accepts, for --set (which must guess how to read bare text) and for messages.
enum class FieldKind { boolean, integer, number, text, number_or_auto };

struct Field {
  std::string_view key;
  FieldKind kind;
  std::string_view doc;  // unit and range, written as a comment by to_toml
  void (*set)(Style&, const Value&, std::string_view key);
  std::string (*get)(const Style&);
};

// --- formatting ---------------------------------------------------------------------------

std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  // TOML needs a '.' or an exponent to read a float back as a float.
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

// A TOML basic string: escapes what TOML forbids raw; other UTF-8 passes through.
std::string quote(std::string_view text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
          out += buffer;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string_view type_wanted(FieldKind kind) {
  switch (kind) {
    case FieldKind::boolean:
      return "true or false";
    case FieldKind::integer:
      return "an integer";
    case FieldKind::number:
      return "a number";
    case FieldKind::text:
      return "a string";
    case FieldKind::number_or_auto:
      return "a number or \"auto\"";
  }
  return "?";
}

[[noreturn]] void wrong_type(const Value& value, std::string_view key, FieldKind kind) {
  fail(
      Kind::wrong_type, value.where,
      std::string(key) + " must be " + std::string(type_wanted(kind)) + ", not " + value.type_name);
}

// --- typed readers, each with the range check of its key ----------------------------------

// Shortest text that reads back to `value`, for messages ("0.5", "10", "1e+06").
std::string plain_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

struct Range {
  double low, high;
  bool low_open, high_open;
  std::string text() const {
    return std::string(low_open ? "(" : "[") + plain_number(low) + ", " + plain_number(high) +
           (high_open ? ")" : "]");
  }
  bool contains(double x) const {
    return std::isfinite(x) && (low_open ? x > low : x >= low) &&
           (high_open ? x < high : x <= high);
  }
};

std::string format_value(const Value& value) {
  if (value.type == Value::Type::integer) return std::to_string(value.integer);
  return plain_number(value.floating);
}

double read_number(const Value& value, std::string_view key, Range range) {
  double x;
  if (value.type == Value::Type::floating) {
    x = value.floating;
  } else if (value.type == Value::Type::integer) {
    x = static_cast<double>(value.integer);
  } else {
    wrong_type(value, key, FieldKind::number);
  }
  if (!range.contains(x)) {
    fail(Kind::out_of_range, value.where,
         std::string(key) + " must be in " + range.text() + ", got " + format_value(value));
  }
  return x;
}

bool read_bool(const Value& value, std::string_view key) {
  if (value.type != Value::Type::boolean) wrong_type(value, key, FieldKind::boolean);
  return value.boolean;
}

std::uint64_t read_seed(const Value& value, std::string_view key) {
  if (value.type != Value::Type::integer) wrong_type(value, key, FieldKind::integer);
  if (value.integer < 0) {
    fail(Kind::out_of_range, value.where,
         std::string(key) + " must be in [0, 9223372036854775807], got " +
             std::to_string(value.integer));
  }
  return static_cast<std::uint64_t>(value.integer);
}

const std::string& read_string(const Value& value, std::string_view key) {
  if (value.type != Value::Type::string) wrong_type(value, key, FieldKind::text);
  return value.string;
}

bool valid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    int extra;
    std::uint32_t code;
    if (c < 0x80) {
      extra = 0, code = c;
    } else if ((c & 0xe0) == 0xc0) {
      extra = 1, code = c & 0x1f;
    } else if ((c & 0xf0) == 0xe0) {
      extra = 2, code = c & 0x0f;
    } else if ((c & 0xf8) == 0xf0) {
      extra = 3, code = c & 0x07;
    } else {
      return false;
    }
    if (i + extra >= text.size()) return false;
    for (int k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d & 0xc0) != 0x80) return false;
      code = (code << 6) | (d & 0x3f);
    }
    static constexpr std::uint32_t min_code[] = {0, 0x80, 0x800, 0x10000};
    if (code < min_code[extra] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) {
      return false;
    }
    i += extra + 1;
  }
  return true;
}

bool has_control(std::string_view text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

bool is_one_line(std::string_view text, std::size_t min_size, std::size_t max_size) {
  return valid_utf8(text) && !has_control(text) && text.size() >= min_size &&
         text.size() <= max_size;
}

// name and description: shown on one line by `stipple styles`.
std::string read_line(const Value& value, std::string_view key, std::size_t min_size,
                      std::size_t max_size) {
  const std::string& text = read_string(value, key);
  if (!valid_utf8(text)) {
    fail(Kind::out_of_range, value.where, std::string(key) + " is not valid UTF-8");
  }
  if (has_control(text)) {
    fail(Kind::out_of_range, value.where,
         std::string(key) + " must be one line without control characters");
  }
  if (text.size() < min_size || text.size() > max_size) {
    fail(Kind::out_of_range, value.where,
         std::string(key) + " must have " + std::to_string(min_size) + " to " +
             std::to_string(max_size) + " bytes, got " + std::to_string(text.size()));
  }
  return text;
}

Color read_color(const Value& value, std::string_view key) {
  const std::string& text = read_string(value, key);
  if (auto color = parse_color(text)) return *color;
  fail(Kind::out_of_range, value.where,
       std::string(key) + " must be a color (\"#rgb\", \"#rrggbb\", \"#rrggbbaa\", black, " +
           "white, gray, red, green, blue or transparent), got " + quote(text));
}

template <typename Enum, std::size_t N>
Enum read_choice(const Value& value, std::string_view key, const Enum (&choices)[N]) {
  const std::string& text = read_string(value, key);
  std::string names;
  for (Enum choice : choices) {
    if (text == to_string(choice)) return choice;
    names += (names.empty() ? "" : ", ") + std::string(to_string(choice));
  }
  fail(Kind::out_of_range, value.where,
       std::string(key) + " must be one of " + names + ", got " + quote(text));
}

std::optional<double> read_length_or_auto(const Value& value, std::string_view key) {
  if (value.type == Value::Type::string) {
    if (value.string == "auto") return std::nullopt;
    fail(Kind::out_of_range, value.where,
         std::string(key) + " must be a number or \"auto\", got " + quote(value.string));
  }
  if (value.type != Value::Type::floating && value.type != Value::Type::integer) {
    wrong_type(value, key, FieldKind::number_or_auto);
  }
  return read_number(value, key, {0, 1e6, true, false});
}

std::string get_length_or_auto(const std::optional<double>& length) {
  return length ? format_number(*length) : std::string("\"auto\"");
}

// --- the fields ---------------------------------------------------------------------------

constexpr Range unit_interval{0, 1, false, false};
constexpr Range positive_length{0, 1000, true, false};

constexpr Unit density_units[] = {Unit::px, Unit::mm};
constexpr Unit page_units[] = {Unit::mm, Unit::in, Unit::px};
constexpr RadiusMode radius_modes[] = {RadiusMode::absolute, RadiusMode::relative};
constexpr DotShape dot_shapes[] = {DotShape::circle, DotShape::square};
constexpr SvgMode svg_modes[] = {SvgMode::circles, SvgMode::strokes};

// Captureless lambdas, so the table is plain data built once. One entry per key, kept compact
// by hand so the whole schema reads as a table.
// clang-format off
#define STIPPLE_SET [](Style& s, const Value& v, std::string_view k)
#define STIPPLE_GET [](const Style& s) -> std::string

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      {"name", FieldKind::text, "one line, 1 to 64 bytes",
       STIPPLE_SET { s.name = read_line(v, k, 1, 64); }, STIPPLE_GET { return quote(s.name); }},
      {"description", FieldKind::text, "one line, at most 200 bytes",
       STIPPLE_SET { s.description = read_line(v, k, 0, 200); },
       STIPPLE_GET { return quote(s.description); }},

      {"tone.black_point", FieldKind::number, "[0, 1), input gray mapped to black",
       STIPPLE_SET { s.tone.black_point = read_number(v, k, {0, 1, false, true}); },
       STIPPLE_GET { return format_number(s.tone.black_point); }},
      {"tone.white_point", FieldKind::number, "(0, 1], input gray mapped to white",
       STIPPLE_SET { s.tone.white_point = read_number(v, k, {0, 1, true, false}); },
       STIPPLE_GET { return format_number(s.tone.white_point); }},
      {"tone.gamma", FieldKind::number, "(0, 10], g^(1/gamma): above 1 lightens midtones",
       STIPPLE_SET { s.tone.gamma = read_number(v, k, {0, 10, true, false}); },
       STIPPLE_GET { return format_number(s.tone.gamma); }},
      {"tone.invert", FieldKind::boolean, "true: dense dots where the image is light",
       STIPPLE_SET { s.tone.invert = read_bool(v, k); },
       STIPPLE_GET { return s.tone.invert ? "true" : "false"; }},
      {"tone.contrast", FieldKind::number, "[0, 1000], the paper's A: r = r_min (1 + A g^2)",
       STIPPLE_SET { s.tone.contrast = read_number(v, k, {0, 1000, false, false}); },
       STIPPLE_GET { return format_number(s.tone.contrast); }},

      {"density.spacing", FieldKind::number, "(0, 10000] in density.unit, r_min",
       STIPPLE_SET { s.density.spacing = read_number(v, k, {0, 10000, true, false}); },
       STIPPLE_GET { return format_number(s.density.spacing); }},
      {"density.unit", FieldKind::text, "px (input image) or mm (page); all style lengths",
       STIPPLE_SET { s.density.unit = read_choice(v, k, density_units); },
       STIPPLE_GET { return quote(to_string(s.density.unit)); }},

      {"dots.radius", FieldKind::number,
       "(0, 1000] in density.unit if absolute, (0, 4] times r(x) if relative",
       STIPPLE_SET { s.dots.radius = read_number(v, k, positive_length); },
       STIPPLE_GET { return format_number(s.dots.radius); }},
      {"dots.radius_mode", FieldKind::text, "absolute or relative (to the local spacing)",
       STIPPLE_SET { s.dots.radius_mode = read_choice(v, k, radius_modes); },
       STIPPLE_GET { return quote(to_string(s.dots.radius_mode)); }},
      {"dots.size_by_tone", FieldKind::number, "[0, 1], radius times (1 - s g)",
       STIPPLE_SET { s.dots.size_by_tone = read_number(v, k, unit_interval); },
       STIPPLE_GET { return format_number(s.dots.size_by_tone); }},
      {"dots.color", FieldKind::text, "\"#rrggbb\", \"#rrggbbaa\" or a name",
       STIPPLE_SET { s.dots.color = read_color(v, k); },
       STIPPLE_GET { return quote(format_color(s.dots.color)); }},
      {"dots.shape", FieldKind::text, "circle or square",
       STIPPLE_SET { s.dots.shape = read_choice(v, k, dot_shapes); },
       STIPPLE_GET { return quote(to_string(s.dots.shape)); }},

      {"edges.enabled", FieldKind::boolean, "draw the detected edges over the dots",
       STIPPLE_SET { s.edges.enabled = read_bool(v, k); },
       STIPPLE_GET { return s.edges.enabled ? "true" : "false"; }},
      {"edges.sensitivity", FieldKind::number, "[0, 1], 1 keeps the faintest edges",
       STIPPLE_SET { s.edges.sensitivity = read_number(v, k, unit_interval); },
       STIPPLE_GET { return format_number(s.edges.sensitivity); }},
      {"edges.width", FieldKind::number, "(0, 1000] in density.unit",
       STIPPLE_SET { s.edges.width = read_number(v, k, positive_length); },
       STIPPLE_GET { return format_number(s.edges.width); }},
      {"edges.color", FieldKind::text, "\"#rrggbb\", \"#rrggbbaa\" or a name",
       STIPPLE_SET { s.edges.color = read_color(v, k); },
       STIPPLE_GET { return quote(format_color(s.edges.color)); }},
      {"edges.min_length", FieldKind::number, "[0, 1000000] in density.unit",
       STIPPLE_SET { s.edges.min_length = read_number(v, k, {0, 1e6, false, false}); },
       STIPPLE_GET { return format_number(s.edges.min_length); }},

      {"paper.color", FieldKind::text, "background; \"transparent\" for none",
       STIPPLE_SET { s.paper.color = read_color(v, k); },
       STIPPLE_GET { return quote(format_color(s.paper.color)); }},

      {"page.width", FieldKind::number_or_auto, "(0, 1000000] in page.unit, or \"auto\"",
       STIPPLE_SET { s.page.width = read_length_or_auto(v, k); },
       STIPPLE_GET { return get_length_or_auto(s.page.width); }},
      {"page.height", FieldKind::number_or_auto, "(0, 1000000] in page.unit, or \"auto\"",
       STIPPLE_SET { s.page.height = read_length_or_auto(v, k); },
       STIPPLE_GET { return get_length_or_auto(s.page.height); }},
      {"page.unit", FieldKind::text, "mm, in or px",
       STIPPLE_SET { s.page.unit = read_choice(v, k, page_units); },
       STIPPLE_GET { return quote(to_string(s.page.unit)); }},
      {"page.margin", FieldKind::number, "[0, 1000000] in page.unit, each side",
       STIPPLE_SET { s.page.margin = read_number(v, k, {0, 1e6, false, false}); },
       STIPPLE_GET { return format_number(s.page.margin); }},
      {"page.dpi", FieldKind::number, "(0, 10000], raster pixels per inch",
       STIPPLE_SET { s.page.dpi = read_number(v, k, {0, 10000, true, false}); },
       STIPPLE_GET { return format_number(s.page.dpi); }},

      {"sampling.sift", FieldKind::boolean, "remove points with Sifted Disks",
       STIPPLE_SET { s.sampling.sift = read_bool(v, k); },
       STIPPLE_GET { return s.sampling.sift ? "true" : "false"; }},
      {"sampling.seed", FieldKind::integer, "[0, 2^63 - 1], the random seed",
       STIPPLE_SET { s.sampling.seed = read_seed(v, k); },
       STIPPLE_GET { return std::to_string(s.sampling.seed); }},

      {"svg.mode", FieldKind::text, "circles (filled) or strokes (one pen stroke per dot)",
       STIPPLE_SET { s.svg.mode = read_choice(v, k, svg_modes); },
       STIPPLE_GET { return quote(to_string(s.svg.mode)); }},
      {"svg.pen_width", FieldKind::number, "(0, 1000] in density.unit, strokes mode",
       STIPPLE_SET { s.svg.pen_width = read_number(v, k, positive_length); },
       STIPPLE_GET { return format_number(s.svg.pen_width); }},
      {"svg.optimize_travel", FieldKind::boolean, "order paths for short pen-up travel",
       STIPPLE_SET { s.svg.optimize_travel = read_bool(v, k); },
       STIPPLE_GET { return s.svg.optimize_travel ? "true" : "false"; }},
      {"svg.layer_per_color", FieldKind::boolean, "one Inkscape layer per color",
       STIPPLE_SET { s.svg.layer_per_color = read_bool(v, k); },
       STIPPLE_GET { return s.svg.layer_per_color ? "true" : "false"; }},
  };
  return table;
}

#undef STIPPLE_SET
#undef STIPPLE_GET
// clang-format on

const Field* find_field(std::string_view key) {
  for (const Field& field : fields()) {
    if (field.key == key) return &field;
  }
  return nullptr;
}

bool is_section(std::string_view name) {
  for (const Field& field : fields()) {
    const auto dot = field.key.find('.');
    if (dot != std::string_view::npos && field.key.substr(0, dot) == name) return true;
  }
  return false;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'tone.gamma'?)" for a near miss or a key put in the wrong table, else "".
std::string suggestion(std::string_view key) {
  if (key.size() > 100) return "";
  const auto last = [](std::string_view k) {
    const auto dot = k.rfind('.');
    return dot == std::string_view::npos ? k : k.substr(dot + 1);
  };
  std::string_view best;
  // Two edits for a long key, one for a short one ("nope" is not a misspelt "name").
  std::size_t best_distance = key.size() >= 6 ? 3 : 2;
  for (const Field& field : fields()) {
    std::size_t distance = edit_distance(key, field.key);
    if (last(field.key) == last(key)) distance = std::min<std::size_t>(distance, 1);
    if (distance < best_distance) best = field.key, best_distance = distance;
  }
  return best.empty() ? "" : " (did you mean '" + std::string(best) + "'?)";
}

[[noreturn]] void unknown_key(const Location& where, std::string_view key) {
  fail(Kind::unknown_key, where, "unknown key '" + std::string(key) + "'" + suggestion(key));
}

// --- one layer: a file or the --set list --------------------------------------------------

// Remembers where each key of the current layer was set, for checks that span two keys.
class Layer {
 public:
  explicit Layer(std::string file) : file_(std::move(file)) {}

  void apply(Style& style, const Field& field, const Value& value) {
    field.set(style, value, field.key);
    set_at_[std::string(field.key)] = {value.where, ++count_};
  }

  // Checks that span keys; blames the involved key set last in this layer.
  void check(const Style& style) const {
    if (!(style.tone.black_point < style.tone.white_point)) {
      fail_at({"tone.black_point", "tone.white_point"},
              "tone.black_point (" + plain_number(style.tone.black_point) +
                  ") must be below tone.white_point (" + plain_number(style.tone.white_point) +
                  ")");
    }
    if (style.dots.radius_mode == RadiusMode::relative && style.dots.radius > 4) {
      fail_at({"dots.radius", "dots.radius_mode"},
              "dots.radius must be in (0, 4] when dots.radius_mode is relative, got " +
                  plain_number(style.dots.radius));
    }
    for (const auto& [key, length] :
         {std::pair{"page.width", style.page.width}, std::pair{"page.height", style.page.height}}) {
      if (length && !(2 * style.page.margin < *length)) {
        fail_at({"page.margin", key},
                std::string("page.margin (") + plain_number(style.page.margin) +
                    ") leaves no room on a " + key + " of " + plain_number(*length));
      }
    }
  }

 private:
  [[noreturn]] void fail_at(std::initializer_list<std::string_view> keys,
                            std::string message) const {
    Location where{file_, 0, 0};
    int latest = 0;
    for (std::string_view key : keys) {
      auto it = set_at_.find(std::string(key));
      if (it != set_at_.end() && it->second.second > latest) {
        where = it->second.first, latest = it->second.second;
      }
    }
    fail(Kind::out_of_range, where, std::move(message));
  }

  std::string file_;
  std::map<std::string, std::pair<Location, int>> set_at_;
  int count_ = 0;
};

Value value_of(const toml::node& node, const Location& where) {
  Value value;
  value.where = where;
  if (auto* b = node.as_boolean()) {
    value.type = Value::Type::boolean, value.boolean = b->get(), value.type_name = "a boolean";
  } else if (auto* i = node.as_integer()) {
    value.type = Value::Type::integer, value.integer = i->get(), value.type_name = "an integer";
  } else if (auto* f = node.as_floating_point()) {
    value.type = Value::Type::floating, value.floating = f->get(), value.type_name = "a float";
  } else if (auto* s = node.as_string()) {
    value.type = Value::Type::string, value.string = s->get(), value.type_name = "a string";
  } else if (node.is_array()) {
    value.type_name = "an array";
  } else if (node.is_table()) {
    value.type_name = "a table";
  } else if (node.is_date()) {
    value.type_name = "a date";
  } else if (node.is_time()) {
    value.type_name = "a time";
  } else {
    value.type_name = "a date-time";
  }
  return value;
}

// --- guarding toml++ ----------------------------------------------------------------------

// toml++ 3.3 (Debian 12) reaches TOML_UNREACHABLE, i.e. undefined behaviour, when it asks
// whether some non-ASCII characters are whitespace (upstream issues #190 and #295; found here
// by tests/styles/loader_fuzzer.cpp, kept in tests/styles/regressions/). Which characters it
// asks about depends on its error paths, so the only safe input is pure ASCII: this rewrites
// the document so toml++ never sees a non-ASCII byte, and maps toml++'s positions back.
//  - in "basic" strings, a non-ASCII character becomes its \uXXXX escape (same value);
//  - in comments, it becomes '?' (comments carry no value);
//  - anywhere else TOML forbids it, except in 'literal' strings, which have no escapes: both
//    are rejected with their position.
class AsciiDocument {
 public:
  AsciiDocument(std::string_view text, const std::string& file) : file_(file) {
    enum class State { outside, comment, basic, literal, multi_basic, multi_literal };
    State state = State::outside;
    bool escaped = false;  // the previous character was a backslash in a basic string
    int line = 1, column = 0;
    auto reject = [&](const std::string& why) { fail(Kind::syntax, {file, line, column}, why); };
    auto at = [&](std::size_t k, std::string_view s) { return text.substr(k, s.size()) == s; };
    escapes_.emplace_back();
    std::size_t line_start = 0;                                   // in text_
    std::size_t i = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a byte order mark
    for (std::size_t length = 1; i < text.size(); i += length) {
      const auto c = static_cast<unsigned char>(text[i]);
      ++column;
      length = 1;
      if (c >= 0x80) {
        length = (c & 0xe0) == 0xc0 ? 2 : (c & 0xf0) == 0xe0 ? 3 : (c & 0xf8) == 0xf0 ? 4 : 0;
        if (length == 0 || !valid_utf8(text.substr(i, length))) reject("invalid UTF-8 sequence");
        std::uint32_t code = c & (0x7f >> length);
        for (std::size_t k = 1; k < length; ++k) code = (code << 6) | (text[i + k] & 0x3f);
        if (state == State::outside) reject("non-ASCII character outside a string or comment");
        if (state == State::literal || state == State::multi_literal) {
          reject(
              "non-ASCII character in a 'literal' string: use a \"basic\" string (toml++ 3.3 "
              "cannot read it safely)");
        }
        if (state == State::comment) {
          text_ += '?';
          continue;
        }
        if (escaped) reject("a backslash cannot escape a non-ASCII character");
        char escape[12];
        std::snprintf(escape, sizeof escape, code > 0xffff ? "\\U%08x" : "\\u%04x", code);
        const int begin = static_cast<int>(text_.size() - line_start) + 1;
        text_ += escape;
        escapes_.back().push_back({begin, static_cast<int>(text_.size() - line_start) + 1, column});
        continue;
      }
      text_ += static_cast<char>(c);
      if (c == '\n') {
        ++line, column = 0, escaped = false;
        line_start = text_.size();
        escapes_.emplace_back();
        if (state == State::comment || state == State::basic || state == State::literal) {
          state = State::outside;  // a single-line string cannot go on; toml++ reports that
        }
        continue;
      }
      if (escaped) {
        escaped = false;
        continue;
      }
      switch (state) {
        case State::outside:
          if (c == '#') {
            state = State::comment;
          } else if (at(i, "\"\"\"") || at(i, "'''")) {
            state = c == '"' ? State::multi_basic : State::multi_literal;
            text_.append(2, static_cast<char>(c)), length = 3, column += 2;
          } else if (c == '"') {
            state = State::basic;
          } else if (c == '\'') {
            state = State::literal;
          }
          break;
        case State::comment:
          break;
        case State::basic:
        case State::multi_basic:
          if (c == '\\') {
            escaped = true;  // a line-ending backslash escapes the newline: harmless here
          } else if (state == State::basic && c == '"') {
            state = State::outside;
          } else if (state == State::multi_basic && at(i, "\"\"\"")) {
            state = State::outside;  // extra quotes after """ are read as outside: all ASCII
            text_.append(2, '"'), length = 3, column += 2;
          }
          break;
        case State::literal:
          if (c == '\'') state = State::outside;
          break;
        case State::multi_literal:
          if (at(i, "'''")) {
            state = State::outside;
            text_.append(2, '\''), length = 3, column += 2;
          }
          break;
      }
    }
  }

  const std::string& text() const { return text_; }

  Location locate(const toml::source_region& region) const {
    const int line = static_cast<int>(region.begin.line);
    int column = static_cast<int>(region.begin.column);
    if (line >= 1 && static_cast<std::size_t>(line) <= escapes_.size()) {
      int removed = 0;
      for (const Escape& e : escapes_[static_cast<std::size_t>(line - 1)]) {
        if (column < e.begin) break;
        if (column < e.end) return {file_, line, e.original};
        removed += e.end - e.begin - 1;
      }
      column -= removed;
    }
    return {file_, line, column};
  }

 private:
  struct Escape {
    int begin, end;  // columns [begin, end) of the escape in text_
    int original;    // the character's column in the user's text
  };
  std::string file_;
  std::string text_;
  std::vector<std::vector<Escape>> escapes_;  // per line
};

// --- files and inheritance ----------------------------------------------------------------

const BundledPreset* find_bundled(std::string_view name) {
  for (const BundledPreset& preset : bundled_presets()) {
    if (preset.name == name) return &preset;
  }
  return nullptr;
}

std::string bundled_names() {
  std::string names;
  for (const BundledPreset& preset : bundled_presets()) {
    names += (names.empty() ? "" : ", ") + std::string(preset.name);
  }
  return names;
}

class Loader {
 public:
  // `where` locates the reference in the inheriting file (null for the user's own choice).
  Style load_reference(std::string_view reference, const std::filesystem::path& base_folder,
                       const Location* where) {
    if (!is_path_reference(reference)) {
      const BundledPreset* preset = find_bundled(reference);
      if (!preset) {
        std::string message = "unknown style '" + std::string(reference) + "'";
        std::string_view closest;
        std::size_t closest_distance = 3;
        for (const BundledPreset& p : bundled_presets()) {
          const std::size_t d = edit_distance(reference.substr(0, 100), p.name);
          if (d < closest_distance) closest = p.name, closest_distance = d;
        }
        message += closest.empty() ? "" : " (did you mean '" + std::string(closest) + "'?)";
        message +=
            "; bundled styles: " + bundled_names() + "; a file needs a '/' or a .toml ending";
        fail(Kind::not_found, where ? *where : Location{}, message);
      }
      return load_text(preset->source, std::string(preset->file), {},
                       "bundled:" + std::string(preset->name), where);
    }
    std::filesystem::path path(reference);
    if (path.is_relative() && !base_folder.empty()) path = base_folder / path;
    const std::string file = path.string();
    // From an `inherits`, blame that line; from the command line, the file itself.
    auto cannot_read = [&](const std::string& why) {
      if (where) fail(Kind::not_found, *where, "cannot read style file " + file + ": " + why);
      fail(Kind::not_found, {file, 0, 0}, "cannot read style file: " + why);
    };
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (error || !std::filesystem::exists(status)) cannot_read("no such file");
    if (!std::filesystem::is_regular_file(status)) cannot_read("not a regular file");
    const auto size = std::filesystem::file_size(path, error);
    if (error || size > max_file_size) cannot_read("larger than 1 MiB");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in) cannot_read("read error");
    const auto canonical = std::filesystem::weakly_canonical(path, error);
    return load_text(text.str(), file, path.parent_path(),
                     "file:" + (error ? path.lexically_normal() : canonical).string(), where);
  }

  Style load_text(std::string_view text, const std::string& file,
                  const std::filesystem::path& folder, const std::string& identity,
                  const Location* where) {
    for (std::size_t i = 0; i < chain_.size(); ++i) {
      if (chain_[i].first == identity) {
        std::string cycle;
        for (std::size_t j = i; j < chain_.size(); ++j) cycle += chain_[j].second + " -> ";
        fail(Kind::inheritance, *where, "inheritance cycle: " + cycle + file);
      }
    }
    if (static_cast<int>(chain_.size()) >= max_inheritance_depth) {
      fail(Kind::inheritance, *where,
           "inheritance deeper than " + std::to_string(max_inheritance_depth) + " presets");
    }
    chain_.emplace_back(identity, file);

    const AsciiDocument ascii(text, file);
    toml::table document;
    try {
      document = toml::parse(ascii.text(), std::string_view(file));
    } catch (const toml::parse_error& e) {
      fail(Kind::syntax, ascii.locate(e.source()), std::string(e.description()));
    }

    Style style;
    std::string inherits;
    if (const toml::node* node = document.get("inherits")) {
      const Value value = value_of(*node, ascii.locate(node->source()));
      inherits = read_string(value, "inherits");
      if (inherits.empty() || !valid_utf8(inherits) || inherits.find('\0') != std::string::npos) {
        fail(Kind::out_of_range, value.where, "inherits must name a style or a file");
      }
      style = load_reference(inherits, folder, &value.where);
    }
    // Not inherited: they describe this file.
    // The stem must itself be a valid name, or to_toml would write what cannot load back.
    style.name = std::filesystem::path(file).stem().string();
    if (!is_one_line(style.name, 1, 64)) style.name = "style";
    style.description.clear();
    style.inherits = inherits;

    apply_document(style, document, file, ascii);
    chain_.pop_back();
    return style;
  }

 private:
  struct Item {
    Location key_at;
    std::string key;
    const toml::node* node;
    bool is_section_value;  // a top-level key that should have been a table
  };

  static void apply_document(Style& style, const toml::table& document, const std::string& file,
                             const AsciiDocument& ascii) {
    // toml++ tables iterate by key; apply in file order so the first mistake is reported.
    std::vector<Item> items;
    for (const auto& [key, node] : document) {
      const std::string name(key.str());
      const Location key_at = ascii.locate(key.source());
      if (name == "inherits") continue;
      if (is_section(name)) {
        const toml::table* section = node.as_table();
        if (!section) {
          items.push_back({key_at, name, &node, true});
          continue;
        }
        for (const auto& [sub_key, sub_node] : *section) {
          items.push_back({ascii.locate(sub_key.source()), name + "." + std::string(sub_key.str()),
                           &sub_node, false});
        }
      } else {
        items.push_back({key_at, name, &node, false});
      }
    }
    std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
      return std::tie(a.key_at.line, a.key_at.column) < std::tie(b.key_at.line, b.key_at.column);
    });

    Layer layer(file);
    for (const Item& item : items) {
      Location value_at = ascii.locate(item.node->source());
      if (value_at.line == 0) value_at = item.key_at;
      if (item.is_section_value) {
        fail(Kind::wrong_type, value_at,
             item.key + " must be a table, not " + value_of(*item.node, value_at).type_name);
      }
      const Field* field = find_field(item.key);
      if (!field) unknown_key(item.key_at, item.key);
      layer.apply(style, *field, value_of(*item.node, value_at));
    }
    layer.check(style);
  }

  std::vector<std::pair<std::string, std::string>> chain_;  // identity, file
};

// --- --set --------------------------------------------------------------------------------

// The value text as TOML when it is exactly one TOML value, else nothing.
std::optional<Value> parse_toml_value(std::string_view text, const Location& where) {
  if (text.empty() || text.find_first_of("\r\n") != std::string_view::npos) return std::nullopt;
  const std::string document = "v = " + std::string(text);
  std::optional<AsciiDocument> ascii;
  try {
    ascii.emplace(document, "--set");
  } catch (const StyleError&) {
    return std::nullopt;  // then it is bare text, which the key's own check judges
  }
  toml::table table;
  try {
    table = toml::parse(std::string_view(ascii->text()), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
  const toml::node* node = table.get("v");
  if (table.size() != 1 || !node) return std::nullopt;
  return value_of(*node, where);
}

std::size_t skip_space(std::string_view text, std::size_t from) {
  while (from < text.size() && (text[from] == ' ' || text[from] == '\t')) ++from;
  return from;
}

std::string_view trim_end(std::string_view text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

}  // namespace

const std::vector<BundledPreset>& bundled_presets() {
  static const std::vector<BundledPreset> presets = [] {
    std::vector<BundledPreset> list;
    for (std::size_t i = 0; i < detail::embedded_preset_count; ++i) {
      const auto& file = detail::embedded_presets[i];
      list.push_back({file.name, file.file, std::string_view(file.data, file.size)});
    }
    std::sort(list.begin(), list.end(),
              [](const BundledPreset& a, const BundledPreset& b) { return a.name < b.name; });
    return list;
  }();
  return presets;
}

bool is_path_reference(std::string_view reference) {
  return reference.find('/') != std::string_view::npos ||
         (reference.size() >= 5 && reference.substr(reference.size() - 5) == ".toml");
}

Style load_style(std::string_view name_or_path) {
  Loader loader;
  return loader.load_reference(name_or_path, {}, nullptr);
}

Style load_style_file(const std::filesystem::path& path) {
  Loader loader;
  // A path without '/' or .toml ending is still a path here.
  const std::string text = path.string();
  return loader.load_reference(is_path_reference(text) ? text : "./" + text, {}, nullptr);
}

Style load_style_text(std::string_view text, std::string_view file_name,
                      const std::filesystem::path& base_folder) {
  Loader loader;
  const std::string file(file_name);
  return loader.load_text(text, file, base_folder, "text:" + file, nullptr);
}

void apply_overrides(Style& style, const std::vector<std::string>& assignments) {
  Style result = style;
  Layer layer("--set");
  for (std::size_t i = 0; i < assignments.size(); ++i) {
    const std::string_view text = assignments[i];
    const int line = static_cast<int>(i + 1);
    const std::size_t key_begin = skip_space(text, 0);
    const std::size_t equals = text.find('=');
    if (equals == std::string_view::npos) {
      fail(Kind::syntax, {"--set", line, 1}, "expected key=value, got " + quote(text));
    }
    const std::string key(trim_end(text.substr(key_begin, equals - std::min(equals, key_begin))));
    const Location key_at{"--set", line, static_cast<int>(key_begin + 1)};
    if (key.empty()) fail(Kind::syntax, key_at, "expected key=value, got " + quote(text));
    if (key == "inherits") {
      fail(Kind::unknown_key, key_at,
           "inherits cannot be overridden: choose the style itself with --style");
    }
    const Field* field = find_field(key);
    if (!field) unknown_key(key_at, key);

    const std::size_t value_begin = skip_space(text, equals + 1);
    const std::string_view raw = trim_end(text.substr(value_begin));
    const Location value_at{"--set", line, static_cast<int>(value_begin + 1)};
    std::optional<Value> value = parse_toml_value(raw, value_at);
    // Strings may be written bare (`#ff0000`, `auto`), so "12" is a name, not a number.
    if (value && field->kind == FieldKind::text && value->type != Value::Type::string) {
      value.reset();
    }
    if (!value) {
      if (!raw.empty() && (raw.front() == '"' || raw.front() == '\'')) {
        fail(Kind::syntax, value_at, "unterminated or malformed quoted string " + quote(raw));
      }
      value = Value{};
      value->type = Value::Type::string;
      value->string = std::string(raw);
      value->type_name = "a string";
      value->where = value_at;
    }
    layer.apply(result, *field, *value);
  }
  layer.check(result);
  style = std::move(result);
}

std::string to_toml(const Style& style, const TomlOptions& options) {
  std::string out = "# stipple style; load it with --style FILE\n";
  std::string section;
  for (const Field& field : fields()) {
    const auto dot = field.key.find('.');
    const std::string field_section(dot == std::string_view::npos ? "" : field.key.substr(0, dot));
    const std::string_view name =
        dot == std::string_view::npos ? field.key : field.key.substr(dot + 1);
    if (field_section != section) {
      section = field_section;
      out += "\n[" + section + "]\n";
    }
    std::string line = std::string(name) + " = " + field.get(style);
    if (options.comments) {
      line.resize(std::max<std::size_t>(line.size() + 2, 32), ' ');
      line += "# " + std::string(field.doc);
    }
    out += line + "\n";
    if (field.key == "description" && !style.inherits.empty()) {
      out += (options.standalone ? "# derived from: inherits = " : "inherits = ") +
             quote(style.inherits) + "\n";
    }
  }
  return out;
}

std::vector<std::string> style_keys() {
  std::vector<std::string> keys;
  for (const Field& field : fields()) keys.emplace_back(field.key);
  return keys;
}

}  // namespace stipple::styles
