#pragma once
// Everything the photo -> drawing pipeline can be told: a style preset (styles::Style, read
// by the pipeline as it is; derived.hpp turns its keys into the quantities the stages use),
// plus the few values no style key covers. The defaults draw the `paper` preset.

#include <string>
#include <utility>
#include <vector>

#include "stipple/styles/style.hpp"

namespace stipple::pipeline {

struct RenderSettings {
  /// The look: every style key, used where the pipeline needs it (see derived.hpp for the
  /// quantities it derives, e.g. dot_scale = dots.radius / density.spacing).
  styles::Style style;

  // --- what no style key covers
  /// rmin in input pixels; 0 derives it from density.spacing.
  double rmin = 0;
  /// Sampling cells along the photo's longer side (never more than its pixels): the unit of a
  /// px density.spacing, max(1, long side / resolution) input pixels. For photos up to
  /// `resolution` pixels this is one input pixel (the paper's unit); for larger photos the
  /// picture keeps the look of a `resolution`-pixel photo instead of growing 20M dots.
  int resolution = 1000;
  /// Correct the gray values so that the dot coverage follows 1 - (sRGB-encoded g) (sizing/
  /// coverage_matched_gray); false draws the paper's plain r = rmin (1 + A g^2) of linear g.
  bool match_tone = true;
  /// Refuse requests estimated above this many points.
  double max_points = 5e6;

  // --- reproducibility
  /// Recorded in every output (SVG <metadata>, PDF metadata, PNG/TIFF text attributes) so a
  /// render can be repeated exactly: e.g. {"stipple:style", "<effective preset as TOML>"},
  /// {"stipple:seed", "1"}, {"stipple:version", <version()>}.
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// Throws SettingsError (errors.hpp) for the first value out of its range: rmin not finite and
/// >= 0, density.spacing and pen_scale not finite and > 0, dots.size_by_tone outside [0, 1],
/// tone.contrast not finite and >= 0, resolution outside [2, 100000], dot_scale or
/// stroke_scale outside (0, 10] (the derived quantities of derived.hpp). The page is checked
/// by make_page (page.hpp), once the photo's size is known.
void validate(const RenderSettings& settings);

}  // namespace stipple::pipeline
