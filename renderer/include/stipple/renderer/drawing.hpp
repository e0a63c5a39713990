#pragma once
// What gets drawn, independent of the output format: dots and strokes in drawing units (the
// input photo's pixels), and a page that they are fitted onto.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple::renderer {

struct Dot {
  double x = 0, y = 0;    // center, drawing units
  double radius = 0;      // drawing units
  std::uint16_t ink = 0;  // index into Drawing::inks
};

enum class DotShape { circle, square };

/// How SVG draws a dot: a filled <circle>, or, for pen plotters, one short stroke (no fills):
/// a horizontal segment of length max(0, 2 radius - pen width) with round caps.
enum class SvgDotMode { circles, strokes };

using Stroke = std::vector<stipple::Point2>;

/// sRGB-encoded color, each channel in [0, 1].
struct Color {
  double r = 0, g = 0, b = 0;
  bool operator==(const Color&) const = default;
};

/// An ink: a color and the name of its SVG layer.
struct Ink {
  std::string name = "dots";
  Color color{0, 0, 0};
};

/// Everything in drawing units, origin top-left. The picture is [0, width] x [0, height].
struct Drawing {
  double width = 0;
  double height = 0;
  std::vector<Dot> dots;
  std::vector<Stroke> strokes;
  double stroke_width = 1;  // drawing units
  DotShape shape = DotShape::circle;
  /// Dot inks (Dot::ink indexes them); empty means one ink of Page::ink. Edge strokes are
  /// drawn in Page::ink.
  std::vector<Ink> inks;
  /// Transparent inks (process colour): each ink's dots, as one layer (their overlaps counted
  /// once), multiply what lies under them, channel by channel in encoded values (the
  /// multiply blend of PDF and SVG); otherwise each ink covers what is under it.
  bool overprint = false;
  /// Key/value pairs recorded in every output (SVG <metadata>, PDF metadata, PNG/TIFF text),
  /// e.g. the effective style and seed, so a render can be reproduced exactly.
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// The physical page. The picture is scaled uniformly to fit inside the page less its margin
/// and centered.
struct Page {
  double width_mm = 0;
  double height_mm = 0;
  double margin_mm = 0;
  double dpi = 300;  // resolution of raster outputs (and recorded in them)
  Color ink{0, 0, 0};    // edge strokes' color, and dots' when Drawing::inks is empty
  Color paper{1, 1, 1};
  bool transparent_paper = false;  // no background at all (PNG alpha, no SVG/PDF background)
};

/// SVG options for plotters.
struct SvgOptions {
  SvgDotMode mode = SvgDotMode::circles;
  double pen_width_mm = 0.5;    // strokes mode
  bool layer_per_ink = false;   // one Inkscape layer per ink (else one "dots" layer)
};

/// Page placement: page_mm = offset_mm + scale_mm * drawing units.
struct Placement {
  double scale_mm = 1;
  double offset_x_mm = 0;
  double offset_y_mm = 0;
};
Placement place(const Drawing& drawing, const Page& page);

/// A drawing or page that cannot be written (bad sizes, a writer's failure). One line.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws RenderError unless the page sides are finite and > 0 and at most 10 m, dpi is
/// finite and in [1, 10000], the margin is finite, >= 0 and less than half of each side, the
/// drawing has positive finite sides, every Dot::ink indexes Drawing::inks (0 when it is
/// empty), and every metadata key is 1 to 79 printable ASCII characters without spaces (what
/// a PNG text chunk's keyword allows).
void validate(const Drawing& drawing, const Page& page);

}  // namespace stipple::renderer
