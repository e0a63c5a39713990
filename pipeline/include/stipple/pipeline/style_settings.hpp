#pragma once
// A style preset -> RenderSettings: the settings hold the style as it is (the pipeline reads
// its keys where it uses them, through derived.hpp), plus the metadata that records it.

#include "stipple/pipeline/render_settings.hpp"
#include "stipple/styles/style.hpp"

namespace stipple::pipeline {

/// The settings that draw `style`: `base` with its style replaced by `style`. Everything not
/// in a Style (resolution, rmin, max_points, tone matching) keeps `base`'s value. Appends the
/// effective style (standalone TOML, seed included) to the metadata as "stipple:style", plus
/// "stipple:seed" and "stipple:version" (version()).
RenderSettings settings_from_style(const styles::Style& style, RenderSettings base = {});

}  // namespace stipple::pipeline
