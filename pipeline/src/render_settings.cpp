#include "stipple/pipeline/render_settings.hpp"

#include <cmath>

#include "stipple/pipeline/errors.hpp"

namespace stipple::pipeline {

void validate(const RenderSettings& s) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!(std::isfinite(s.rmin) && s.rmin >= 0)) throw SettingsError(Setting::rmin, "must be >= 0");
  if (!positive(s.spacing)) throw SettingsError(Setting::spacing, "must be > 0");
  if (!(s.size_by_tone >= 0 && s.size_by_tone <= 1))
    throw SettingsError(Setting::size_by_tone, "must be in [0, 1]");
  if (!positive(s.pen_scale)) throw SettingsError(Setting::pen_scale, "must be > 0");
  if (!(std::isfinite(s.contrast) && s.contrast >= 0))
    throw SettingsError(Setting::contrast, "must be >= 0");
  if (s.resolution < 2 || s.resolution > 100'000)
    throw SettingsError(Setting::resolution, "must be between 2 and 100000");
  if (!positive(s.dot_scale) || s.dot_scale > 10)
    throw SettingsError(Setting::dot_scale, "must be in (0, 10]");
  if (!positive(s.stroke_scale) || s.stroke_scale > 10)
    throw SettingsError(Setting::stroke_scale, "must be in (0, 10]");
}

}  // namespace stipple::pipeline
