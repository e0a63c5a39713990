#pragma once
// The quantities the pipeline derives from a style's keys, in one place: the only code that
// knows both the styles library's types and the renderer's and sizing's (STYLE.md: styles
// never sees renderer or sizing types). A key used as it is (e.g. style.sampling.seed) is read
// where it is used; one that needs a conversion gets a function here.
//
// The mapping (also in README "## Styles"):
// - density.spacing is r_min. In px it counts sampling cells, max(1, long side / resolution)
//   input pixels: one input pixel for photos up to RenderSettings::resolution px (the paper's
//   unit), and a fixed share of the picture for larger photos, so a 24 MP photo looks like a
//   1000-px one instead of making 20M dots. In mm it is measured on the printed page. (The
//   loader refuses `in` for the spacing.)
// - Every other length in density.unit (dots.radius, edges.width, edges.min_length,
//   svg.pen_width) is taken as a ratio to density.spacing, so it scales with it exactly.
// - page: both sides auto = the picture's longer side 200 mm plus the margins; one side auto
//   keeps the photo's aspect ratio. The picture is fitted inside the page less its margins.
// - edges.sensitivity s -> Canny's high threshold at the (0.99 - 0.14 s) quantile of the
//   gradient (s = 0.5 gives the detector's default 0.92).
// - Colors' alpha is ignored except paper alpha 0, which leaves the background transparent.

#include <array>
#include <vector>

#include "stipple/renderer/drawing.hpp"
#include "stipple/renderer/gcode.hpp"
#include "stipple/sizing/edges.hpp"
#include "stipple/sizing/gray_image.hpp"
#include "stipple/sizing/separation.hpp"
#include "stipple/styles/style.hpp"

namespace stipple::pipeline {

/// A style color (8-bit sRGB) as the renderer's, each channel in [0, 1]; alpha is dropped.
inline renderer::Color to_color(const styles::Color& c) {
  return {c.r / 255.0, c.g / 255.0, c.b / 255.0};
}

// --- colour

/// A colour style: the photo is separated into colors.inks (sizing/separation.hpp), each ink
/// sampled on its own and inked per cell (whatever dots.ink says).
inline bool colored(const styles::Style& s) {
  return s.colors.separation != styles::Separation::none;
}

/// A style color as sRGB-encoded channels in [0, 1].
inline std::array<double, 3> to_rgb(const styles::Color& c) {
  return {c.r / 255.0, c.g / 255.0, c.b / 255.0};
}

inline std::vector<sizing::SeparationInk> separation_inks(const styles::Style& s) {
  std::vector<sizing::SeparationInk> inks;
  for (const styles::Ink& ink : s.colors.inks) inks.push_back({ink.name, to_rgb(ink.color)});
  return inks;
}

inline sizing::SeparationOptions separation_options(const styles::Style& s) {
  sizing::SeparationOptions o;
  o.model = s.colors.separation == styles::Separation::cmyk ? sizing::SeparationModel::cmyk
                                                            : sizing::SeparationModel::palette;
  o.gcr = s.colors.gcr;
  o.mixing = s.colors.mixing == styles::Mixing::overprint ? sizing::Mixing::overprint
                                                          : sizing::Mixing::juxtapose;
  return o;
}

// --- gray values and sizing field

/// Each dot prints the photo's ink over its sample's power cell (sizing::ink_dots), at the
/// cell's darkness-weighted centroid; dot_scale and size_by_tone are then unused, and the gray
/// is the Rec. 601 luma of the encoded values (what `stipple tone` measures).
inline bool ink_per_cell(const styles::Style& s) {
  return s.dots.ink == styles::DotInk::cell;
}

/// The photo's tone mapping: levels, gamma, invert, the paper under transparent pixels, and
/// with ink_per_cell the encoded luma that `stipple tone` measures.
inline sizing::ToneOptions tone_options(const styles::Style& s) {
  sizing::ToneOptions tone;
  tone.black_point = s.tone.black_point;
  tone.white_point = s.tone.white_point;
  tone.gamma = s.tone.gamma;
  tone.invert = s.tone.invert;
  const renderer::Color paper = to_color(s.paper.color);
  tone.paper = {paper.r, paper.g, paper.b};
  tone.encoded_luma = ink_per_cell(s);
  return tone;
}

/// density.spacing is in millimetres on the page; else in sampling cells.
inline bool spacing_in_mm(const styles::Style& s) {
  return s.density.unit == styles::Unit::mm;
}

// --- dots

/// dots.radius is a fraction of the local disk radius r(x), not a length.
inline bool dot_radius_relative(const styles::Style& s) {
  return s.dots.radius_mode == styles::RadiusMode::relative;
}

/// Dot radius / rmin, or / the local disk radius r(x) when dot_radius_relative.
inline double dot_scale(const styles::Style& s) {
  return dot_radius_relative(s) ? s.dots.radius : s.dots.radius / s.density.spacing;
}

inline renderer::DotShape dot_shape(const styles::Style& s) {
  return s.dots.shape == styles::DotShape::square ? renderer::DotShape::square
                                                  : renderer::DotShape::circle;
}

// --- edges

/// Canny's high-threshold quantile for edges.sensitivity in [0, 1].
inline double edge_quantile_for_sensitivity(double sensitivity) {
  return 0.99 - 0.14 * sensitivity;
}

/// Edge stroke width / rmin.
inline double stroke_scale(const styles::Style& s) {
  return s.edges.width / s.density.spacing;
}

/// Edge polylines shorter than this many rmin are dropped.
inline double edge_min_length_scale(const styles::Style& s) {
  return s.edges.min_length / s.density.spacing;
}

/// The detector's options that the style sets (the sensitivity's quantile and the smoothing);
/// min_length and dark_side_offset depend on rmin, which render_photo sets.
inline sizing::EdgeOptions edge_options(const styles::Style& s) {
  sizing::EdgeOptions options;
  options.high_quantile = edge_quantile_for_sensitivity(s.edges.sensitivity);
  options.smoothing = s.edges.smoothing;
  // Smoothed strokes are sub-pixel: a coarser simplification would bring the corners back.
  if (s.edges.smoothing > 0) options.simplify = 0.2;
  return options;
}

// --- page and SVG

/// No background at all (PNG alpha, nothing in SVG/PDF).
inline bool transparent_paper(const styles::Style& s) {
  return s.paper.color.a == 0;
}

/// SVG pen width / rmin, strokes mode.
inline double pen_scale(const styles::Style& s) {
  return s.svg.pen_width / s.density.spacing;
}

/// The [gcode] keys as the writer's options; the pen is svg.pen_width, in mm.
inline renderer::GcodeOptions gcode_options(const styles::Style& s, double pen_width_mm) {
  renderer::GcodeOptions o;
  o.pen_up = s.gcode.pen_up;
  o.pen_down = s.gcode.pen_down;
  o.travel_feed_mm_min = s.gcode.travel_feed;
  o.draw_feed_mm_min = s.gcode.draw_feed;
  o.pen_down_dwell_s = s.gcode.pen_down_dwell;
  o.pen_up_dwell_s = s.gcode.pen_up_dwell;
  o.origin = s.gcode.origin == styles::GcodeOrigin::lower_left ? renderer::GcodeOrigin::lower_left
                                                               : renderer::GcodeOrigin::upper_left;
  o.pen_width_mm = pen_width_mm;
  o.per_ink_files = s.gcode.per_ink_files;
  return o;
}

inline renderer::SvgDotMode svg_mode(const styles::Style& s) {
  return s.svg.mode == styles::SvgMode::strokes ? renderer::SvgDotMode::strokes
                                                : renderer::SvgDotMode::circles;
}

}  // namespace stipple::pipeline
