#pragma once
// Everything the photo -> drawing pipeline can be told, as one plain struct. A style preset
// fills it (style_settings.hpp maps a styles::Style onto it); the defaults equal the `paper`
// preset.
// Units are stated per field; lengths of the drawing are ratios to rmin, so only the
// spacing needs a unit.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "stipple/renderer/drawing.hpp"
#include "stipple/sizing/edges.hpp"
#include "stipple/sizing/gray_image.hpp"

namespace stipple::pipeline {

enum class SizeUnit { mm, in, px };

/// A page size as given (`--size 210x297mm`); px are pixels at the render's dpi.
struct PageSize {
  double width = 0, height = 0;  // 0 = auto (see RenderSettings::page_size)
  SizeUnit unit = SizeUnit::mm;
  double margin = 0;  // on every side, in `unit`; the picture is fitted inside
};

/// The unit of RenderSettings::spacing.
enum class SpacingUnit {
  /// A sampling cell: max(1, long side / resolution) input pixels. For photos up to
  /// `resolution` pixels this is one input pixel (the paper's unit); for larger photos the
  /// picture keeps the look of a `resolution`-pixel photo instead of growing 20M dots.
  cell,
  mm,  // millimetres on the printed page (the picture's scale on the page)
};

struct RenderSettings {
  // --- gray values and sizing field (paper section 6.1)
  sizing::ToneOptions tone;
  double contrast = 9;  // A in r = rmin (1 + A g^2); the paper's value
  /// L >= 0: the field is limited to r(x) <= r(y) + L |x - y| (sizing::limit_slope); 0 = off.
  double max_slope = 0;
  /// Each dot prints the photo's ink over its sample's power cell (sizing::ink_dots), at the
  /// cell's darkness-weighted centroid; dot_scale and size_by_tone are then unused, and the
  /// gray is the Rec. 601 luma of the encoded values (what `stipple tone` measures).
  bool ink_per_cell = false;
  /// Strokes lie half their width to the dark side of the edge (EdgeOptions::dark_side_offset).
  bool edges_dark_side = false;
  /// rmin in input pixels; 0 derives it from `spacing`.
  double rmin = 0;
  /// With rmin == 0: rmin = spacing in spacing_unit. The default is the paper's rmin, one
  /// cell's diagonal.
  double spacing = 1.4142135623730951;
  SpacingUnit spacing_unit = SpacingUnit::cell;
  /// Sampling cells along the photo's longer side (never more than its pixels), the size of
  /// SpacingUnit::cell. Keeps the dot count a property of the picture, not of the camera:
  /// 512 px -> the paper's rmin of one pixel diagonal, 24 MP -> the same look.
  int resolution = 1000;
  /// Correct the gray values so that the dot coverage follows 1 - (sRGB-encoded g) (sizing/
  /// coverage_matched_gray); false draws the paper's plain r = rmin (1 + A g^2) of linear g.
  bool match_tone = true;
  bool sift = true;
  bool edges = true;
  sizing::EdgeOptions edge_options;
  std::uint64_t seed = 1;
  /// Refuse requests estimated above this many points.
  double max_points = 5e6;

  /// Edge polylines shorter than this many rmin are dropped; nullopt keeps
  /// edge_options.min_length (a fraction of the working image's diagonal).
  std::optional<double> edge_min_length_scale;

  // --- drawing
  /// Dot radius / rmin, or / the local disk radius r(x) when dot_radius_relative.
  double dot_scale = 0.7;
  bool dot_radius_relative = false;
  /// In [0, 1]: each dot's radius is multiplied by (1 - size_by_tone g), g the mapped gray
  /// value (after levels, gamma, invert) at the dot: dots shrink in the light.
  double size_by_tone = 0;
  renderer::DotShape shape = renderer::DotShape::circle;
  double stroke_scale = 0.6;  // edge stroke width / rmin
  /// Order dots along a Hilbert curve and strokes greedily, for short pen-up travel.
  bool optimize_travel = true;

  // --- page
  /// Both sides 0 (auto): the photo's aspect ratio with the picture's longer side 200 mm
  /// (fits A4), plus the margins. One side auto: the photo's aspect ratio, the given side
  /// fixed. Both given: the picture is fitted inside the page less its margins, centered.
  PageSize page_size;
  double dpi = 300;                   // raster outputs' resolution, and the unit of --size ...px
  renderer::Color ink{0, 0, 0};       // dots
  renderer::Color edge_ink{0, 0, 0};  // edge strokes
  renderer::Color paper{1, 1, 1};
  bool transparent_paper = false;  // no background at all (PNG alpha, nothing in SVG/PDF)

  // --- SVG
  renderer::SvgDotMode svg_mode = renderer::SvgDotMode::circles;
  double pen_scale = 0.35;  // pen width / rmin, strokes mode
  bool layer_per_ink = false;

  // --- reproducibility
  /// Recorded in every output (SVG <metadata>, PDF metadata, PNG/TIFF text attributes) so a
  /// render can be repeated exactly: e.g. {"stipple:style", "<effective preset as TOML>"},
  /// {"stipple:seed", "1"}, {"stipple:version", <version()>}.
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// Throws SettingsError (errors.hpp) for the first value out of its range: rmin not finite and
/// >= 0, spacing and pen_scale not finite and > 0, size_by_tone outside [0, 1], contrast not
/// finite and >= 0, resolution outside [2, 100000], dot_scale or stroke_scale outside (0, 10].
/// The page is checked by make_page (page.hpp), once the photo's size is known.
void validate(const RenderSettings& settings);

}  // namespace stipple::pipeline
