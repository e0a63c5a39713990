#pragma once
// A style preset -> RenderSettings: the one place that knows both the styles library's types
// and the renderer's (STYLE.md: styles never sees renderer or sizing types).
//
// The mapping (also in README "## Styles"):
// - density.spacing is r_min. In px it counts sampling cells, max(1, long side / 1000) input
//   pixels: one input pixel for photos up to 1000 px (the paper's unit), and a fixed share of
//   the picture for larger photos, so a 24 MP photo looks like a 1000-px one instead of
//   making 20M dots. In mm it is measured on the printed page.
// - Every other length in density.unit (dots.radius, edges.width, edges.min_length,
//   svg.pen_width) is taken as a ratio to density.spacing, so it scales with it exactly.
// - page: both sides auto = the picture's longer side 200 mm plus the margins; one side auto
//   keeps the photo's aspect ratio. The picture is fitted inside the page less its margins.
// - edges.sensitivity s -> Canny's high threshold at the (0.99 - 0.14 s) quantile of the
//   gradient (s = 0.5 gives the detector's default 0.92).
// - Colors' alpha is ignored except paper alpha 0, which leaves the background transparent.

#include "stipple/pipeline/render_settings.hpp"
#include "stipple/styles/style.hpp"

namespace stipple::pipeline {

/// The settings that draw `style`. Everything not in a Style (resolution, rmin, max_points,
/// tone matching) keeps `base`'s value. Records the effective style (standalone TOML, seed
/// included) in metadata as "stipple:style", plus "stipple:seed" and "stipple:version"
/// (version()).
RenderSettings settings_from_style(const styles::Style& style, RenderSettings base = {});

/// Canny's high-threshold quantile for edges.sensitivity in [0, 1].
double edge_quantile_for_sensitivity(double sensitivity);

}  // namespace stipple::pipeline
