#include "stipple/pipeline/render_settings.hpp"

#include <cmath>

#include "stipple/pipeline/derived.hpp"
#include "stipple/pipeline/errors.hpp"

namespace stipple::pipeline {

void validate(const RenderSettings& s) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  const styles::Style& style = s.style;
  if (!(std::isfinite(s.rmin) && s.rmin >= 0)) throw SettingsError(Setting::rmin, "must be >= 0");
  if (!positive(style.density.spacing)) throw SettingsError(Setting::spacing, "must be > 0");
  const double size_by_tone = style.dots.size_by_tone;
  if (!(size_by_tone >= 0 && size_by_tone <= 1))
    throw SettingsError(Setting::size_by_tone, "must be in [0, 1]");
  if (!positive(pen_scale(style))) throw SettingsError(Setting::pen_scale, "must be > 0");
  const double contrast = style.tone.contrast;
  if (!(std::isfinite(contrast) && contrast >= 0))
    throw SettingsError(Setting::contrast, "must be >= 0");
  if (s.resolution < 2 || s.resolution > 100'000)
    throw SettingsError(Setting::resolution, "must be between 2 and 100000");
  const double dots = dot_scale(style), strokes = stroke_scale(style);
  if (!positive(dots) || dots > 10) throw SettingsError(Setting::dot_scale, "must be in (0, 10]");
  if (!positive(strokes) || strokes > 10)
    throw SettingsError(Setting::stroke_scale, "must be in (0, 10]");
}

}  // namespace stipple::pipeline
