// The only translation unit that sees toml++: preset text -> Style, and Style -> text.
//
// The table of keys (keys.hpp, generated from style_keys.def) drives everything: reading
// files, reading --set, writing TOML and listing keys, so a key cannot be readable but not
// writable, or checked in one path and not the other.

#include <algorithm>
#include <functional>
#include <fstream>
#include <sstream>
#include <system_error>

#include <toml++/toml.h>

#include "bundled.hpp"
#include "keys.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::styles {
namespace {

using namespace detail;

constexpr int max_inheritance_depth = 16;
constexpr std::uintmax_t max_file_size = 1 << 20;  // presets are a few hundred bytes

// `locate` gives an array element's location; without it, elements share the array's.
Value value_of(const toml::node& node, const Location& where,
               const std::function<Location(const toml::source_region&)>& locate = {}) {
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
  } else if (const auto* array = node.as_array()) {
    value.type = Value::Type::array, value.type_name = "an array";
    for (const toml::node& element : *array) {
      Location at = locate ? locate(element.source()) : where;
      if (at.line == 0) at = where;
      value.items.push_back(value_of(element, at, locate));
    }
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
    Value stem;
    stem.type = Value::Type::string;
    stem.string = std::filesystem::path(file).stem().string();
    try {
      find_field("name")->set(style, stem);
    } catch (const StyleError&) {
      style.name = "style";
    }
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
      layer.apply(style, *field,
                  value_of(*item.node, value_at,
                           [&ascii](const toml::source_region& r) { return ascii.locate(r); }));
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
  // Columns in "v = TEXT" are 4 past those in TEXT, which starts at where.column.
  const auto locate = [&where](const toml::source_region& r) {
    return Location{where.file, where.line, where.column + static_cast<int>(r.begin.column) - 5};
  };
  return value_of(*node, where, locate);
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
    // A list may be written bare too, comma-separated: colors.inks=cyan,magenta,yellow,black.
    if (field->kind == FieldKind::text_list && (!value || value->type != Value::Type::array) &&
        !raw.empty() && raw.front() != '[') {
      Value list;
      list.type = Value::Type::array, list.type_name = "an array", list.where = value_at;
      for (std::size_t begin = 0; begin <= raw.size();) {
        const std::size_t comma = std::min(raw.find(',', begin), raw.size());
        const std::size_t first = skip_space(raw, begin);
        Value item;
        item.type = Value::Type::string, item.type_name = "a string";
        item.string = std::string(trim_end(raw.substr(first, comma - std::min(comma, first))));
        item.where = {"--set", line, value_at.column + static_cast<int>(first)};
        list.items.push_back(std::move(item));
        begin = comma + 1;
      }
      value = std::move(list);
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
