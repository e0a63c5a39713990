#pragma once
// The pipeline's own errors: settings out of range and renders above their dot budget. Both
// are caller mistakes (stipple::InvalidArgument); they carry what they are about as data, so
// that a caller can name its own flags or keys for them.

#include <string>

#include "stipple/sampling/types.hpp"

namespace stipple::pipeline {

/// The value a SettingsError is about: a RenderSettings field (rmin, resolution), a style key
/// (spacing = density.spacing, size_by_tone = dots.size_by_tone, contrast = tone.contrast, dpi =
/// page.dpi, page_size = page.width / height or the page they give, page_margin = page.margin)
/// or a quantity derived from keys (derived.hpp: pen_scale, dot_scale, stroke_scale).
enum class Setting {
  rmin,
  spacing,
  size_by_tone,
  pen_scale,
  contrast,
  resolution,
  dot_scale,
  stroke_scale,
  dpi,
  page_size,
  page_margin,
};

/// The setting's name, e.g. "dot_scale", "page_size.margin".
const char* setting_name(Setting setting);

/// A setting out of range. problem() says what is wrong, without naming the setting (e.g.
/// "must be between 1 and 10000, got 0"); what() is "NAME: problem" with setting_name.
class SettingsError : public InvalidArgument {
 public:
  SettingsError(Setting setting, const std::string& problem)
      : InvalidArgument(std::string(setting_name(setting)) + ": " + problem),
        setting_(setting),
        problem_(problem) {}
  Setting setting() const { return setting_; }
  const std::string& problem() const { return problem_; }

 private:
  Setting setting_;
  std::string problem_;
};

/// The render's dot count, estimated from its sizing field before sampling, is above
/// RenderSettings::max_points.
class TooManyDots : public InvalidArgument {
 public:
  TooManyDots(double estimate, double limit);
  double estimate() const { return estimate_; }
  double limit() const { return limit_; }

 private:
  double estimate_, limit_;
};

}  // namespace stipple::pipeline
