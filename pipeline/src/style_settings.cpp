#include "stipple/pipeline/style_settings.hpp"

#include <string>

#include "stipple/pipeline/version.hpp"
#include "stipple/styles/load.hpp"

namespace stipple::pipeline {
namespace {

renderer::Color to_renderer(const styles::Color& c) {
  return {c.r / 255.0, c.g / 255.0, c.b / 255.0};
}

SizeUnit to_size_unit(styles::Unit unit) {
  switch (unit) {
    case styles::Unit::mm:
      return SizeUnit::mm;
    case styles::Unit::in:
      return SizeUnit::in;
    case styles::Unit::px:
      return SizeUnit::px;
  }
  return SizeUnit::mm;
}

}  // namespace

double edge_quantile_for_sensitivity(double sensitivity) {
  return 0.99 - 0.14 * sensitivity;
}

RenderSettings settings_from_style(const styles::Style& style, RenderSettings s) {
  const double spacing = style.density.spacing;

  s.tone.black_point = style.tone.black_point;
  s.tone.white_point = style.tone.white_point;
  s.tone.gamma = style.tone.gamma;
  s.tone.invert = style.tone.invert;
  const renderer::Color paper = to_renderer(style.paper.color);
  s.tone.paper = {paper.r, paper.g, paper.b};
  s.contrast = style.tone.contrast;
  s.max_slope = style.tone.max_slope;
  s.ink_per_cell = style.dots.ink == styles::DotInk::cell;

  s.spacing = spacing;
  // The loader refuses `in` for the spacing; px counts sampling cells (see the header).
  s.spacing_unit = style.density.unit == styles::Unit::mm ? SpacingUnit::mm : SpacingUnit::cell;

  s.sift = style.sampling.sift;
  s.seed = style.sampling.seed;

  s.dot_radius_relative = style.dots.radius_mode == styles::RadiusMode::relative;
  s.dot_scale = s.dot_radius_relative ? style.dots.radius : style.dots.radius / spacing;
  s.size_by_tone = style.dots.size_by_tone;
  s.ink = to_renderer(style.dots.color);
  s.shape = style.dots.shape == styles::DotShape::square ? renderer::DotShape::square
                                                         : renderer::DotShape::circle;

  s.edges = style.edges.enabled;
  s.edge_options.high_quantile = edge_quantile_for_sensitivity(style.edges.sensitivity);
  s.stroke_scale = style.edges.width / spacing;
  s.edge_ink = to_renderer(style.edges.color);
  s.edge_min_length_scale = style.edges.min_length / spacing;
  s.edge_options.smoothing = style.edges.smoothing;
  // Smoothed strokes are sub-pixel: a coarser simplification would bring the corners back.
  if (style.edges.smoothing > 0) s.edge_options.simplify = 0.2;
  s.edges_dark_side = style.edges.dark_side;

  s.paper = paper;
  s.transparent_paper = style.paper.color.a == 0;
  s.page_size.unit = to_size_unit(style.page.unit);
  s.page_size.width = style.page.width.value_or(0);
  s.page_size.height = style.page.height.value_or(0);
  s.page_size.margin = style.page.margin;
  s.dpi = style.page.dpi;

  s.svg_mode = style.svg.mode == styles::SvgMode::strokes ? renderer::SvgDotMode::strokes
                                                          : renderer::SvgDotMode::circles;
  s.pen_scale = style.svg.pen_width / spacing;
  s.optimize_travel = style.svg.optimize_travel;
  s.layer_per_ink = style.svg.layer_per_color;

  s.metadata.emplace_back("stipple:style", styles::to_toml(style, {.standalone = true}));
  s.metadata.emplace_back("stipple:seed", std::to_string(style.sampling.seed));
  s.metadata.emplace_back("stipple:version", std::string(version()));
  return s;
}

}  // namespace stipple::pipeline
