#include "stipple/renderer/drawing.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace stipple::renderer {

Placement place(const Drawing& drawing, const Page& page) {
  // validate() keeps the margin below half of each side, so the inner box has an area.
  const double inner_w = page.width_mm - 2 * page.margin_mm;
  const double inner_h = page.height_mm - 2 * page.margin_mm;
  Placement p;
  p.scale_mm = std::min(inner_w / drawing.width, inner_h / drawing.height);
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
  if (!std::isfinite(page.margin_mm) || page.margin_mm < 0 ||
      !(2 * page.margin_mm < std::min(page.width_mm, page.height_mm))) {
    throw RenderError("the margin must be >= 0 mm and less than half of each page side");
  }
  const std::size_t inks = std::max<std::size_t>(1, drawing.inks.size());
  for (const Dot& d : drawing.dots) {
    if (d.ink >= inks) {
      throw RenderError("a dot uses ink " + std::to_string(d.ink) + " of " + std::to_string(inks));
    }
  }
  for (const auto& [key, value] : drawing.metadata) {
    const bool printable =
        std::all_of(key.begin(), key.end(), [](unsigned char c) { return c > 32 && c < 127; });
    if (key.empty() || key.size() > 79 || !printable) {
      throw RenderError("metadata key '" + key +
                        "' must be 1 to 79 printable ASCII characters without spaces");
    }
  }
}

}  // namespace stipple::renderer
