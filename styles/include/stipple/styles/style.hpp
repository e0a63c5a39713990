#pragma once
// A Style: every setting a user tunes to pick a look, as plain typed values. A preset file
// (TOML, see load.hpp) becomes a Style once, in styles/; nothing downstream sees TOML.
//
// Every key is declared once, in style_keys.def, which gives the fields below their names,
// types and defaults. The default-constructed Style is the `paper` preset: the settings of
// Figure 1 of Ebeida et al., "Sifted Disks" (2013): r_min = one pixel's diagonal (sqrt 2 px),
// A = 9, sifted, black dots and detected edges on white. Every default is valid, so `Style{}`
// always passes the loader's checks.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stipple::styles {

/// An sRGB color with straight (non-premultiplied) alpha; alpha 255 is opaque.
struct Color {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Color&, const Color&) = default;
};

/// Parses "#rgb", "#rrggbb", "#rrggbbaa" (hex digits in either case) or a name: black, white,
/// gray (grey), red, green, blue, cyan, magenta, yellow, orange, purple, brown, pink, navy (as
/// in CSS), transparent (alpha 0), none (alpha 0). Returns nullopt for anything else.
std::optional<Color> parse_color(std::string_view text);
/// "#rrggbb" (lower case), or "#rrggbbaa" when alpha is not 255. parse_color reads it back.
std::string format_color(const Color& color);

enum class Unit { px, mm, in };
/// How a dot's size is chosen: `radius` from dots.radius (and size_by_tone); `cell` from the
/// photo's ink over the power cell of its sample, at the cell's darkness-weighted centroid.
enum class DotInk { radius, cell };
enum class RadiusMode {
  absolute,  // dots.radius is a length in density.unit
  relative,  // dots.radius is a fraction of the local spacing r(x) of the sizing field
};
enum class DotShape { circle, square };
/// How a colour photo becomes inks (colors.separation): `none` stipples the gray in dots.color,
/// as a black-and-white style does; `cmyk` separates into four inks, cyan, magenta, yellow and
/// black, with grey-component replacement; `palette` into any 1..16 inks by least squares.
enum class Separation { none, cmyk, palette };
/// How inks meet (colors.mixing): `juxtapose`, opaque dots side by side (pens); `overprint`,
/// transparent process inks that multiply where they overlap (cmyk only).
enum class Mixing { juxtapose, overprint };
/// An ink of a colour style: its name (an SVG layer's label, a G-code file's suffix) and colour.
struct Ink {
  std::string name;
  Color color;
  friend bool operator==(const Ink&, const Ink&) = default;
};
/// At most this many inks (one plotter pen or printing plate each).
inline constexpr std::size_t max_inks = 16;

/// Where a G-code file's (0, 0) lies on the page.
enum class GcodeOrigin { lower_left, upper_left };

enum class SvgMode {
  circles,  // one filled <circle> (or square) per dot
  strokes,  // one short stroked segment per dot, no fills: what a pen plotter draws
};

std::string_view to_string(Unit unit);
std::string_view to_string(RadiusMode mode);
std::string_view to_string(DotInk ink);
std::string_view to_string(DotShape shape);
std::string_view to_string(SvgMode mode);
std::string_view to_string(Separation separation);
std::string_view to_string(Mixing mixing);
std::string_view to_string(GcodeOrigin origin);

// The sections [tone] [density] [dots] [edges] [paper] [page] [sampling] [svg] become the
// structs Tone, Density, ... with one field per key, named, typed and defaulted as declared in
// style_keys.def (e.g. style.tone.contrast, a double, 9.0); its comments say what each means.
// clang-format off
#define STIPPLE_STYLE_SECTION(Struct, table) struct Struct {
#define STIPPLE_STYLE_KEY(table, key, type, default_value, values, help) type key = default_value;
#define STIPPLE_STYLE_SECTION_END(Struct) \
  friend bool operator==(const Struct&, const Struct&) = default; };
// clang-format on
#include "stipple/styles/style_keys.def"

struct Style {
#define STIPPLE_STYLE_TOP_KEY(key, type, default_value, values, help) type key = default_value;
#define STIPPLE_STYLE_SECTION(Struct, table) Struct table;
#include "stipple/styles/style_keys.def"

  /// The preset this one was derived from as its file named it ("paper", or a path relative
  /// to that file's folder), or empty. Recorded for provenance; the values are already
  /// resolved into the fields above. Not a key: a file names it, --set cannot.
  std::string inherits;

  friend bool operator==(const Style&, const Style&) = default;
};

}  // namespace stipple::styles
