// The table of keys, generated from style_keys.def, and the value types it is written in: each
// reads a user's value with its type and range check, writes it back as TOML, and describes
// what it accepts for to_toml's comments.

#include "keys.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>

namespace stipple::styles::detail {

void fail(Kind kind, const Location& where, std::string message) {
  throw StyleError(kind, where.file, where.line, where.column, std::move(message));
}

namespace {

// --- formatting ---------------------------------------------------------------------------

std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  // TOML needs a '.' or an exponent to read a float back as a float.
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

// Shortest text that reads back to `value`, for messages ("0.5", "10", "1e+06").
std::string plain_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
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
    case FieldKind::text_list:
      return "an array of strings";
  }
  return "?";
}

[[noreturn]] void wrong_type(const Value& value, std::string_view key, FieldKind kind) {
  fail(
      Kind::wrong_type, value.where,
      std::string(key) + " must be " + std::string(type_wanted(kind)) + ", not " + value.type_name);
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

// For values in messages: as plain_number, but 0.0001 rather than 1e-04.
std::string readable_number(double value) {
  const double magnitude = std::fabs(value);
  if (!(magnitude >= 1e-6 && magnitude < 1e15)) return plain_number(value);
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed);
  return std::string(buffer, result.ptr);
}

std::string format_value(const Value& value) {
  if (value.type == Value::Type::integer) return std::to_string(value.integer);
  return plain_number(value.floating);
}

double read_number(const Value& value, std::string_view key, const Range& range) {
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

bool has_control(std::string_view text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

// --- the value types of style_keys.def ----------------------------------------------------
//
// Each has `type` (the field's C++ type), `kind` (its TOML type), read (check and convert,
// failing at value.where with a message naming the key), write (TOML text that read accepts
// back) and text (what it accepts, for comments).

namespace value_types {

struct Number {
  using type = double;
  static constexpr FieldKind kind = FieldKind::number;
  Range range;
  std::string text() const { return range.text(); }
  double read(const Value& value, std::string_view key) const {
    return read_number(value, key, range);
  }
  static std::string write(double x) { return format_number(x); }
};

// Fails to compile (a throw is no constant expression) for brackets other than [ ( ] ).
consteval Range interval(char open, double low, double high, char close) {
  if ((open != '[' && open != '(') || (close != ']' && close != ')') || !(low < high)) {
    throw "an interval is '[' or '(', low < high, ']' or ')'";
  }
  return {low, high, open == '(', close == ')'};
}

consteval Number number(char open, double low, double high, char close) {
  return {interval(open, low, high, close)};
}

// A length, or "auto" (nullopt) for one that follows from the image.
struct NumberOrAuto {
  using type = std::optional<double>;
  static constexpr FieldKind kind = FieldKind::number_or_auto;
  Range range;
  std::string text() const { return range.text() + " or \"auto\""; }
  type read(const Value& value, std::string_view key) const {
    if (value.type == Value::Type::string) {
      if (value.string == "auto") return std::nullopt;
      fail(Kind::out_of_range, value.where,
           std::string(key) + " must be a number or \"auto\", got " + quote(value.string));
    }
    if (value.type != Value::Type::floating && value.type != Value::Type::integer) {
      wrong_type(value, key, kind);
    }
    return read_number(value, key, range);
  }
  static std::string write(const type& length) {
    return length ? format_number(*length) : std::string("\"auto\"");
  }
};

consteval NumberOrAuto length_or_auto(char open, double low, double high, char close) {
  return {interval(open, low, high, close)};
}

struct Flag {
  using type = bool;
  static constexpr FieldKind kind = FieldKind::boolean;
  static std::string text() { return ""; }  // "true or false" says nothing a help line needs
  static bool read(const Value& value, std::string_view key) {
    if (value.type != Value::Type::boolean) wrong_type(value, key, kind);
    return value.boolean;
  }
  static std::string write(bool x) { return x ? "true" : "false"; }
};

constexpr Flag flag() {
  return {};
}

// A TOML integer is an int64, so the upper end needs no check.
struct Seed {
  using type = std::uint64_t;
  static constexpr FieldKind kind = FieldKind::integer;
  static std::string text() { return "[0, 2^63 - 1]"; }
  static type read(const Value& value, std::string_view key) {
    if (value.type != Value::Type::integer) wrong_type(value, key, kind);
    if (value.integer < 0) {
      fail(Kind::out_of_range, value.where,
           std::string(key) + " must be in [0, 9223372036854775807], got " +
               std::to_string(value.integer));
    }
    return static_cast<type>(value.integer);
  }
  static std::string write(type x) { return std::to_string(x); }
};

constexpr Seed seed() {
  return {};
}

// Text shown on one line (by `stipple styles`): valid UTF-8 without control characters.
struct Line {
  using type = std::string;
  static constexpr FieldKind kind = FieldKind::text;
  std::size_t min_size, max_size;
  std::string text() const {
    return min_size == 0 ? "one line, at most " + std::to_string(max_size) + " bytes"
                         : "one line, " + std::to_string(min_size) + " to " +
                               std::to_string(max_size) + " bytes";
  }
  type read(const Value& value, std::string_view key) const {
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
  static std::string write(const type& x) { return quote(x); }
};

constexpr Line line(std::size_t min_size, std::size_t max_size) {
  return {min_size, max_size};
}

struct ColorText {
  using type = Color;
  static constexpr FieldKind kind = FieldKind::text;
  static std::string text() { return "\"#rrggbb\", \"#rrggbbaa\" or a name"; }
  static type read(const Value& value, std::string_view key) {
    const std::string& text = read_string(value, key);
    if (auto color = parse_color(text)) return *color;
    fail(Kind::out_of_range, value.where,
         std::string(key) + " must be a color (\"#rgb\", \"#rrggbb\", \"#rrggbbaa\", black, " +
             "white, gray, red, green, blue or transparent), got " + quote(text));
  }
  static std::string write(const type& x) { return quote(format_color(x)); }
};

constexpr ColorText color() {
  return {};
}

// The inks of a colour style: an array of up to max_inks strings, each "name=color" (color as
// ColorText reads it) or a color name alone, which names the ink too ("cyan"). Names are
// unique and made of letters, digits, '-' and '_' (an SVG id, a file suffix).
struct InkList {
  using type = std::vector<Ink>;
  static constexpr FieldKind kind = FieldKind::text_list;
  static std::string text() {
    return "up to " + std::to_string(max_inks) +
           " inks, each \"name=#rrggbb\" or a color name (\"cyan\")";
  }
  static type read(const Value& value, std::string_view key) {
    if (value.type != Value::Type::array) wrong_type(value, key, kind);
    // Empty is the default (no colour): Layer::check refuses it for a colour separation.
    type inks;
    for (std::size_t i = 0; i < value.items.size(); ++i) {
      const Value& item = value.items[i];
      const std::string what = std::string(key) + "[" + std::to_string(i + 1) + "]";
      if (i == max_inks) {
        fail(Kind::out_of_range, item.where,
             std::string(key) + " has more than " + std::to_string(max_inks) + " inks");
      }
      const std::string& text = read_string(item, what);
      const auto equals = text.find('=');
      Ink ink;
      if (equals == std::string::npos) {
        const auto named = parse_color(text);
        if (!named || text.empty() || text[0] == '#') {
          fail(Kind::out_of_range, item.where,
               what + ": unknown ink name " + quote(text) +
                   " (a color name such as cyan, magenta, yellow, black, red or blue, or "
                   "name=#rrggbb)");
        }
        ink = {text, *named};
      } else {
        ink.name = text.substr(0, equals);
        const std::string color = text.substr(equals + 1);
        const auto parsed = parse_color(color);
        if (!parsed) {
          fail(Kind::out_of_range, item.where,
               what + ": " + quote(color) + " is not a color (\"#rgb\", \"#rrggbb\" or a name)");
        }
        ink.color = *parsed;
      }
      const bool good_name =
          !ink.name.empty() && ink.name.size() <= 40 &&
          std::all_of(ink.name.begin(), ink.name.end(), [](char c) {
            return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                   c == '-' || c == '_';
          });
      if (!good_name) {
        fail(Kind::out_of_range, item.where,
             what + ": an ink name is 1 to 40 letters, digits, '-' or '_', got " +
                 quote(ink.name));
      }
      if (ink.color.a != 255) {
        fail(Kind::out_of_range, item.where, what + ": an ink is opaque, got " + quote(text));
      }
      for (const Ink& other : inks) {
        if (other.name == ink.name) {
          fail(Kind::out_of_range, item.where, what + ": two inks named " + quote(ink.name));
        }
      }
      inks.push_back(std::move(ink));
    }
    return inks;
  }
  static std::string write(const type& inks) {
    std::string out = "[";
    for (std::size_t i = 0; i < inks.size(); ++i) {
      out += (i ? ", " : "") + quote(inks[i].name + "=" + format_color(inks[i].color));
    }
    return out + "]";
  }
};

constexpr InkList ink_list() {
  return {};
}

// One of a few enum values, by their to_string names (a key may allow fewer than the enum has:
// density.unit is never `in`).
template <typename Enum, std::size_t N>
struct Choice {
  using type = Enum;
  static constexpr FieldKind kind = FieldKind::text;
  std::array<Enum, N> choices;
  std::string text() const {  // "a, b or c"
    std::string names;
    for (std::size_t i = 0; i < N; ++i) {
      names += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(to_string(choices[i]));
    }
    return names;
  }
  type read(const Value& value, std::string_view key) const {
    const std::string& text = read_string(value, key);
    std::string names;
    for (Enum choice : choices) {
      if (text == to_string(choice)) return choice;
      names += (names.empty() ? "" : ", ") + std::string(to_string(choice));
    }
    fail(Kind::out_of_range, value.where,
         std::string(key) + " must be one of " + names + ", got " + quote(text));
  }
  static std::string write(type x) { return quote(to_string(x)); }
};

template <typename Enum, typename... More>
constexpr Choice<Enum, 1 + sizeof...(More)> choice(Enum first, More... more) {
  static_assert((std::is_same_v<Enum, More> && ...), "the choices of one key share one enum");
  return {{first, more...}};
}

}  // namespace value_types

// `access` returns the field of a Style (const or not); `Type` is the type column of the
// declaration, which must be the type its values read.
template <typename Type, typename Values, typename Access>
Field make_field(std::string_view key, const Values& values, std::string_view help, Access access) {
  static_assert(std::is_same_v<Type, typename Values::type>,
                "style_keys.def: a key's type differs from the type its values read");
  static_assert(std::is_same_v<decltype(access(std::declval<Style&>())), Type&>);
  std::string doc = values.text();
  if (!help.empty()) doc += (doc.empty() ? "" : ", ") + std::string(help);
  return {key, Values::kind, std::move(doc),
          [key, values, access](Style& style, const Value& value) {
            access(style) = values.read(value, key);
          },
          [access](const Style& style) { return Values::write(access(style)); }};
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

}  // namespace

// The table holds std::function, so it is built once, at first use.
const std::vector<Field>& fields() {
  using namespace value_types;
  static const std::vector<Field> all = {
// clang-format off
#define STIPPLE_STYLE_TOP_KEY(key, type, default_value, values, help) \
  make_field<type>(#key, values, help, [](auto& s) -> auto& { return s.key; }),
#define STIPPLE_STYLE_KEY(table, key, type, default_value, values, help) \
  make_field<type>(#table "." #key, values, help, [](auto& s) -> auto& { return s.table.key; }),
// clang-format on
#include "stipple/styles/style_keys.def"
  };
  return all;
}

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

void unknown_key(const Location& where, std::string_view key) {
  fail(Kind::unknown_key, where, "unknown key '" + std::string(key) + "'" + suggestion(key));
}

// --- checks that span keys ----------------------------------------------------------------

void Layer::apply(Style& style, const Field& field, const Value& value) {
  field.set(style, value);
  set_at_[std::string(field.key)] = {value.where, ++count_};
}

// The involved key set last in this layer; none set here (only possible for a Style built in
// code, as every parent passed its own checks) blames the layer's file.
Layer::Blame Layer::blame(const std::vector<std::string_view>& keys) const {
  Blame blame{{file_, 0, 0}, keys.front()};
  int latest = 0;
  for (std::string_view key : keys) {
    auto it = set_at_.find(key);
    if (it != set_at_.end() && it->second.second > latest) {
      blame = {it->second.first, key}, latest = it->second.second;
    }
  }
  return blame;
}

void Layer::check(const Style& style) const {
  auto fail_at = [&](std::initializer_list<std::string_view> keys, std::string message) {
    fail(Kind::out_of_range, blame(keys).where, std::move(message));
  };
  if (!(style.tone.black_point < style.tone.white_point)) {
    fail_at({"tone.black_point", "tone.white_point"},
            "tone.black_point (" + plain_number(style.tone.black_point) +
                ") must be below tone.white_point (" + plain_number(style.tone.white_point) + ")");
  }
  if (style.dots.radius_mode == RadiusMode::relative && style.dots.radius > 4) {
    fail_at({"dots.radius", "dots.radius_mode"},
            "dots.radius must be in (0, 4] when dots.radius_mode is relative, got " +
                plain_number(style.dots.radius));
  }
  for (const auto& [key, length] :
       {std::pair{"page.width", style.page.width}, std::pair{"page.height", style.page.height}}) {
    if (length && !(2 * style.page.margin < *length)) {
      fail_at({"page.margin", key}, std::string("page.margin (") + plain_number(style.page.margin) +
                                        ") leaves no room on a " + key + " of " +
                                        plain_number(*length));
    }
  }

  // The renderer takes these lengths as multiples of the spacing (app/render_style.cpp) and
  // refuses a dot radius or an edge width beyond 10 spacings, or a ratio that overflows or
  // underflows. Checked here, the error names the key the user set (the one set last), not a
  // render flag such as --dot-scale that the ratio stands for.
  constexpr Range up_to_ten{0, 10, true, false};
  constexpr Range positive{0, std::numeric_limits<double>::infinity(), true, true};
  struct Involved {
    std::string_view key;
    std::string value;  // as the message shows it
  };
  auto check_ratio = [&](std::string_view length_key, double length, const Range& range,
                         const std::vector<Involved>& involved) {
    const double ratio = length / style.density.spacing;
    if (range.contains(ratio)) return;
    std::vector<std::string_view> keys;
    for (const Involved& i : involved) keys.push_back(i.key);
    const Blame b = blame(keys);
    const auto blamed = std::find_if(involved.begin(), involved.end(),
                                     [&](const Involved& i) { return i.key == b.key; });
    fail(Kind::out_of_range, b.where,
         std::string(blamed->key) + " = " + blamed->value + " makes " + std::string(length_key) +
             " / density.spacing = " + readable_number(ratio) + ", which must be in " +
             range.text());
  };
  const Involved spacing{"density.spacing", readable_number(style.density.spacing)};
  if (style.dots.radius_mode == RadiusMode::absolute) {
    check_ratio("dots.radius", style.dots.radius, up_to_ten,
                {{"dots.radius", readable_number(style.dots.radius)},
                 spacing,
                 {"dots.radius_mode", "absolute"}});
  }
  if (style.colors.separation != Separation::none && style.colors.inks.empty()) {
    fail_at({"colors.separation", "colors.inks"},
            "colors.inks is an empty palette: colors.separation = " +
                quote(to_string(style.colors.separation)) + " needs 1 to " +
                std::to_string(max_inks) + " inks");
  }
  if (style.colors.separation == Separation::cmyk && style.colors.inks.size() != 4) {
    fail_at({"colors.separation", "colors.inks"},
            "colors.separation = \"cmyk\" needs 4 inks (cyan, magenta, yellow, black), got " +
                std::to_string(style.colors.inks.size()));
  }
  if (style.colors.mixing == Mixing::overprint && style.colors.separation != Separation::cmyk) {
    fail_at({"colors.mixing", "colors.separation"},
            "colors.mixing = \"overprint\" needs colors.separation = \"cmyk\", not " +
                quote(to_string(style.colors.separation)));
  }
  check_ratio("edges.width", style.edges.width, up_to_ten,
              {{"edges.width", readable_number(style.edges.width)}, spacing});
  check_ratio("svg.pen_width", style.svg.pen_width, positive,
              {{"svg.pen_width", readable_number(style.svg.pen_width)}, spacing});
}

// --- helpers the loader shares ------------------------------------------------------------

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

}  // namespace stipple::styles::detail
