#pragma once
// A Style: every setting a user tunes to pick a look, as plain typed values. A preset file
// (TOML, see load.hpp) becomes a Style once, in styles/; nothing downstream sees TOML.
//
// The default-constructed Style is the `paper` preset: the settings of Figure 1 of Ebeida et
// al., "Sifted Disks" (2013): r_min = one pixel's diagonal (sqrt 2 px), A = 9, sifted, black
// dots and detected edges on white. Every default below is valid, so `Style{}` always passes
// the loader's checks.
//
// Lengths: `density.spacing`, an absolute `dots.radius`, `edges.width`, `edges.min_length`
// and `svg.pen_width` are in `density.unit`; page lengths are in `page.unit`. A length in px
// means pixels of the input image (the sampling space); mm and in mean the printed page,
// converted to image pixels through the page's scale (page size, or `page.dpi` when the page
// size is auto).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace stipple::styles {

/// An sRGB color with straight (non-premultiplied) alpha; alpha 255 is opaque.
struct Color {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Color&, const Color&) = default;
};

/// Parses "#rgb", "#rrggbb", "#rrggbbaa" (hex digits in either case) or a name: black, white,
/// gray (grey), red, green, blue, transparent (alpha 0), none (alpha 0). Returns nullopt for
/// anything else.
std::optional<Color> parse_color(std::string_view text);
/// "#rrggbb" (lower case), or "#rrggbbaa" when alpha is not 255. parse_color reads it back.
std::string format_color(const Color& color);

enum class Unit { px, mm, in };
enum class RadiusMode {
  absolute,  // dots.radius is a length in density.unit
  relative,  // dots.radius is a fraction of the local spacing r(x) of the sizing field
};
enum class DotShape { circle, square };
enum class SvgMode {
  circles,  // one filled <circle> (or square) per dot
  strokes,  // one short stroked segment per dot, no fills: what a pen plotter draws
};

std::string_view to_string(Unit unit);
std::string_view to_string(RadiusMode mode);
std::string_view to_string(DotShape shape);
std::string_view to_string(SvgMode mode);

/// Tone mapping of the input's gray value g in [0, 1] (0 black, 1 white), applied in this
/// order: levels, g = clamp((g - black_point) / (white_point - black_point), 0, 1); gamma,
/// g = g^(1 / gamma) (gamma > 1 lightens the midtones, as in an image editor's Levels);
/// invert, g = 1 - g. The sizing field is then r(x) = r_min (1 + contrast g(x)^2), so dark
/// (small g) areas get dense dots.
struct Tone {
  double black_point = 0.0;  // [0, 1), < white_point
  double white_point = 1.0;  // (0, 1], > black_point
  double gamma = 1.0;        // (0, 10]
  bool invert = false;       // true for light dots on a dark paper
  double contrast = 9.0;     // the paper's A, [0, 1000]: r_max = r_min (1 + A)
  friend bool operator==(const Tone&, const Tone&) = default;
};

/// Dot spacing: r_min, the smallest disk radius of the sizing field (darkest tone).
struct Density {
  double spacing = 1.4142135623730951;  // (0, 10000], in `unit`; paper: one pixel's diagonal
  Unit unit = Unit::px;                 // px or mm (never in)
  friend bool operator==(const Density&, const Density&) = default;
};

struct Dots {
  /// In density.unit when absolute (0, 1000]; a fraction of r(x) when relative (0, 4].
  double radius = 0.99;
  RadiusMode radius_mode = RadiusMode::absolute;
  /// [0, 1]: 0 draws every dot at `radius`; s scales each dot by (1 - s g), g the mapped
  /// tone at the dot, so with 1 dots shrink to nothing in white areas.
  double size_by_tone = 0.0;
  Color color{0, 0, 0, 255};
  DotShape shape = DotShape::circle;
  friend bool operator==(const Dots&, const Dots&) = default;
};

/// Detected edges, drawn as polylines over the dots (the paper overlays them in Figure 1).
struct Edges {
  bool enabled = true;
  double sensitivity = 0.5;  // [0, 1]: 0 keeps only the strongest edges, 1 keeps the faintest
  double width = 1.0;        // (0, 1000], stroke width in density.unit
  Color color{0, 0, 0, 255};
  double min_length = 8.0;  // [0, 1e6], shorter polylines are dropped; density.unit
  friend bool operator==(const Edges&, const Edges&) = default;
};

struct Paper {
  Color color{255, 255, 255, 255};  // the background; alpha 0 leaves it transparent
  friend bool operator==(const Paper&, const Paper&) = default;
};

/// The output page. An auto width or height follows from the image: both auto is the image's
/// own size at `dpi` (plus margins); one auto keeps the image's aspect ratio.
struct Page {
  std::optional<double> width;   // nullopt = auto; else (0, 1e6] in `unit`
  std::optional<double> height;  // nullopt = auto; else (0, 1e6] in `unit`
  Unit unit = Unit::mm;          // mm, in or px
  double margin = 0.0;           // [0, 1e6] in `unit`, on every side; 2 margin < width, height
  double dpi = 300.0;            // (0, 10000]: raster resolution and px <-> length scale
  friend bool operator==(const Page&, const Page&) = default;
};

struct Sampling {
  bool sift = true;        // remove points with the Sifted Disks resampling
  std::uint64_t seed = 1;  // [0, 2^63 - 1] (a TOML integer): the only source of randomness
  friend bool operator==(const Sampling&, const Sampling&) = default;
};

/// Options of the SVG writer only; PNG and PDF ignore them.
struct Svg {
  SvgMode mode = SvgMode::circles;
  /// (0, 1000] in density.unit: the pen's line width in strokes mode; each dot becomes a
  /// segment of length max(0, 2 radius - pen_width) with round caps.
  double pen_width = 0.5;
  bool optimize_travel = false;  // order dots and edges for short pen-up travel
  bool layer_per_color = false;  // one Inkscape layer per distinct color (one pen each)
  friend bool operator==(const Svg&, const Svg&) = default;
};

struct Style {
  std::string name = "paper";  // one line, 1..64 characters; a file's name defaults to its stem
  std::string description =    // one line, at most 200 characters; not inherited
      "The settings of the paper's Figure 1: r_min = one pixel's diagonal, A = 9, sifted, "
      "edges overlaid";
  /// The preset this one was derived from as its file named it ("paper", or a path relative
  /// to that file's folder), or empty. Recorded for provenance; the values are already
  /// resolved into the fields below.
  std::string inherits;

  Tone tone;
  Density density;
  Dots dots;
  Edges edges;
  Paper paper;
  Page page;
  Sampling sampling;
  Svg svg;

  friend bool operator==(const Style&, const Style&) = default;
};

}  // namespace stipple::styles
