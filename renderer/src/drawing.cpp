#include "stipple/renderer/drawing.hpp"

#include <algorithm>
#include <cmath>

namespace stipple::renderer {

Placement place(const Drawing& drawing, const Page& page) {
  Placement p;
  p.scale_mm = std::min(page.width_mm / drawing.width, page.height_mm / drawing.height);
  p.offset_x_mm = 0.5 * (page.width_mm - p.scale_mm * drawing.width);
  p.offset_y_mm = 0.5 * (page.height_mm - p.scale_mm * drawing.height);
  return p;
}

void validate(const Drawing& drawing, const Page& page) {
  auto ok = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!(drawing.width > 0) || !(drawing.height > 0) || !std::isfinite(drawing.width) ||
      !std::isfinite(drawing.height)) {
    throw RenderError("the drawing has no area");
  }
  if (!ok(page.width_mm, 1e-3, 10'000) || !ok(page.height_mm, 1e-3, 10'000))
    throw RenderError("page sides must be between 0.001 mm and 10 m");
  if (!ok(page.dpi, 1, 10'000)) throw RenderError("dpi must be between 1 and 10000");
}

}  // namespace stipple::renderer
