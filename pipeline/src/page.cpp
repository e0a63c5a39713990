#include "stipple/pipeline/page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stipple/pipeline/derived.hpp"
#include "stipple/pipeline/errors.hpp"

namespace stipple::pipeline {

renderer::Page make_page(const RenderSettings& settings, int image_width, int image_height) {
  const styles::Page& s = settings.style.page;
  if (!std::isfinite(s.dpi) || s.dpi < 1 || s.dpi > 10'000) {
    char problem[80];
    std::snprintf(problem, sizeof problem, "must be between 1 and 10000, got %g", s.dpi);
    throw SettingsError(Setting::dpi, problem);
  }
  renderer::Page page;
  page.dpi = s.dpi;
  page.ink = to_color(settings.style.edges.color);
  page.paper = to_color(settings.style.paper.color);
  page.transparent_paper = transparent_paper(settings.style);
  const double per_unit = s.unit == styles::Unit::mm   ? 1.0
                          : s.unit == styles::Unit::in ? 25.4
                                                       : 25.4 / s.dpi;
  const double margin = s.margin * per_unit;
  if (!(std::isfinite(margin) && margin >= 0))
    throw SettingsError(Setting::page_margin, "must be >= 0");
  page.margin_mm = margin;
  // An auto side is 0.
  const double w = s.width.value_or(0) * per_unit, h = s.height.value_or(0) * per_unit;
  const double aspect = double(image_height) / image_width;
  if (w == 0 && h == 0) {
    // The picture's longer side is 200 mm: it fits A4 and a plotter's usual bed.
    const double long_side = 200.0;
    const double m = std::max(image_width, image_height);
    page.width_mm = long_side * image_width / m + 2 * margin;
    page.height_mm = long_side * image_height / m + 2 * margin;
  } else if (h == 0) {
    page.width_mm = w;
    page.height_mm = (w - 2 * margin) * aspect + 2 * margin;
  } else if (w == 0) {
    page.height_mm = h;
    page.width_mm = (h - 2 * margin) / aspect + 2 * margin;
  } else {
    page.width_mm = w;
    page.height_mm = h;
  }
  if (!(page.width_mm <= 10'000 && page.height_mm <= 10'000 && page.width_mm >= 1 &&
        page.height_mm >= 1)) {
    throw SettingsError(Setting::page_size, "each side must be between 1 mm and 10 m");
  }
  if (!(2 * margin < page.width_mm && 2 * margin < page.height_mm))
    throw SettingsError(Setting::page_margin, "leaves no room for the picture");
  return page;
}

double mm_per_image_pixel(const renderer::Page& page, int image_width, int image_height) {
  return std::min((page.width_mm - 2 * page.margin_mm) / image_width,
                  (page.height_mm - 2 * page.margin_mm) / image_height);
}

}  // namespace stipple::pipeline
