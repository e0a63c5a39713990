#pragma once
// The shared `--sizing IMAGE [--rmin R] [--contrast A]` options of the commands that sample
// or sift over a photo's stippling field, r = rmin (1 + A g^2) (paper section 6.1), with g
// the photo's gray tone-matched as `stipple render` draws it.

#include <CLI/CLI.hpp>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "stipple/sampling/sizing_field.hpp"

namespace stipple::app {

struct SizingArgs {
  std::string image;               // empty: no --sizing given
  std::optional<double> rmin;      // pixels; unset: the default style's spacing
  std::optional<double> contrast;  // A; unset: the default style's tone.contrast
};

void add_sizing_options(CLI::App& command, SizingArgs& args);

/// Loads the image and builds its field as `stipple render IMAGE --rmin R --contrast A` does
/// (pipeline::photo_sizing_field with the default style's settings, tone matching included);
/// the domain is the (oriented) image in pixels.
/// Throws CommandError: exit_usage for bad rmin / contrast, exit_input for a bad image.
std::unique_ptr<SizingField> load_sizing_field(const SizingArgs& args);

/// Throws CommandError(exit_usage) unless v is finite and > 0 (or >= 0 when allow_zero).
void require_positive(const std::string& option, double v, bool allow_zero = false);

}  // namespace stipple::app
