#pragma once
// What gets drawn, independent of the output format: dots and strokes in drawing units (the
// input photo's pixels), and a page that they are fitted onto.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple::renderer {

struct Dot {
  double x = 0, y = 0;  // center, drawing units
  double radius = 0;    // drawing units
};

using Stroke = std::vector<stipple::Point2>;

/// Everything in drawing units, origin top-left. The picture is [0, width] x [0, height].
struct Drawing {
  double width = 0;
  double height = 0;
  std::vector<Dot> dots;
  std::vector<Stroke> strokes;
  double stroke_width = 1;  // drawing units
};

/// sRGB-encoded color, each channel in [0, 1].
struct Color {
  double r = 0, g = 0, b = 0;
  bool operator==(const Color&) const = default;
};

/// The physical page. The picture is scaled uniformly to fit inside it and centered.
struct Page {
  double width_mm = 0;
  double height_mm = 0;
  double dpi = 300;  // resolution of raster outputs (and recorded in them)
  Color ink{0, 0, 0};
  Color paper{1, 1, 1};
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
/// finite and in [1, 10000], and the drawing has positive finite sides.
void validate(const Drawing& drawing, const Page& page);

}  // namespace stipple::renderer
