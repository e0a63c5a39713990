#pragma once
// Loading presets: TOML text -> validated Style, inheritance, `--set key=value` overrides, and
// the way back (Style -> TOML) for `stipple styles show` and for recording in outputs.
//
// A preset file has optional top-level `name`, `description` and `inherits` strings and the
// tables [tone] [density] [dots] [edges] [paper] [page] [sampling] [svg], whose keys are
// declared in style_keys.def, as are the fields of Style (same names, same units; colors are
// "#rrggbb" strings or names, enums are their names as strings, page.width/height a number or
// "auto"). Keys a file leaves out keep the value of its parent, or of `Style{}` (the paper
// preset) without a parent.
//
// Guarantees:
// - Every mistake throws StyleError with what() == "FILE:LINE:COLUMN: message" pointing at
//   the offending key (unknown key) or value (wrong type, out of range), or at toml++'s error
//   position (malformed TOML). Nothing else escapes except std::bad_alloc.
// - A returned Style passes every check; to_toml of it loads back to an equal Style.
// - No global state: loading is deterministic and thread-safe.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "stipple/styles/error.hpp"
#include "stipple/styles/style.hpp"

namespace stipple::styles {

/// The style used when the user names none.
inline constexpr std::string_view default_style_name = "photo";

/// A preset compiled into the library (from styles/presets/*.toml).
struct BundledPreset {
  std::string_view name;    // the file's stem, e.g. "paper"
  std::string_view file;    // the name errors use, e.g. "styles/presets/paper.toml"
  std::string_view source;  // the TOML text
};

/// Every bundled preset, sorted by name.
const std::vector<BundledPreset>& bundled_presets();

/// True when `reference` names a file rather than a bundled preset: it contains a '/' or ends
/// in ".toml". `--style`, `styles show` and `inherits` all use this rule.
bool is_path_reference(std::string_view reference);

/// Loads a bundled preset by name, or a file by path (see is_path_reference). An unknown name
/// throws StyleError{not_found} listing the bundled names.
Style load_style(std::string_view name_or_path);

/// Loads a preset file. Its `inherits` paths are relative to the file's folder.
Style load_style_file(const std::filesystem::path& path);

/// Loads preset text that errors call `file_name`; `inherits` paths are relative to
/// `base_folder`. The style's name defaults to the stem of `file_name`.
Style load_style_text(std::string_view text, std::string_view file_name,
                      const std::filesystem::path& base_folder = {});

/// Applies `key=value` assignments in order, then checks the result as a whole. Keys are dotted
/// (`dots.color=#ff0000`, `name=mine`); `inherits` cannot be set. The value is read as a TOML
/// value when it is one (`2.5`, `true`, `"text"`), else as bare text (`#ff0000`, `auto`,
/// `square`), then gets the same type and range checks as in a file. Errors name the pseudo
/// file "--set", line = the assignment's 1-based position in `assignments`, column = where its
/// key (unknown key) or value (wrong type, out of range) starts. Strong guarantee: on error
/// `style` is unchanged.
void apply_overrides(Style& style, const std::vector<std::string>& assignments);

struct TomlOptions {
  /// Omit `inherits` (a comment records it instead), so the text depends on no other preset.
  /// What outputs should record: it reproduces the same settings even if the parent changes
  /// or is gone. Loading it back gives the same Style except `inherits` is empty.
  bool standalone = false;
  /// A comment after each key: the values it accepts and its help line (style_keys.def).
  bool comments = false;
};

/// The effective style as a complete preset: every key, in the order of style_keys.def. Loading it
/// back (load_style_text) gives an equal Style.
std::string to_toml(const Style& style, const TomlOptions& options = {});

/// Every key a preset may set, dotted ("tone.gamma"), in the order to_toml writes them.
std::vector<std::string> style_keys();

}  // namespace stipple::styles
