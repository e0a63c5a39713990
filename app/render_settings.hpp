#pragma once
// Everything `stipple render` can be told, as one plain struct: the command line fills it,
// and style presets can fill it the same way. Units are stated per field.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "stipple/renderer/drawing.hpp"
#include "stipple/sizing/edges.hpp"
#include "stipple/sizing/gray_image.hpp"

namespace stipple::app {

enum class SizeUnit { mm, in, px };

/// A page size as given (`--size 210x297mm`); px are pixels at the render's dpi.
struct PageSize {
  double width = 0, height = 0;  // 0 x 0: the default (see RenderSettings::page_size)
  SizeUnit unit = SizeUnit::mm;
};

/// Parses "WxH" followed by mm, in or px. Throws CommandError(exit_usage) for anything else,
/// and for sides that are not finite and > 0.
PageSize parse_page_size(const std::string& text);

struct RenderSettings {
  // --- gray values and sizing field (paper section 6.1)
  sizing::ToneOptions tone;
  double contrast = 9;  // A in r = rmin (1 + A g^2); the paper's value
  /// rmin in input pixels; 0 derives it from `resolution`.
  double rmin = 0;
  /// With rmin == 0: sampling cells along the photo's longer side (never more than its
  /// pixels), rmin = cell diagonal. Keeps the dot count a property of the picture, not of the
  /// camera: 512 px -> the paper's rmin of one pixel diagonal, 24 MP -> the same look.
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

  // --- drawing
  double dot_scale = 0.7;     // dot radius / rmin
  double stroke_scale = 0.6;  // edge stroke width / rmin

  // --- page
  /// 0 x 0 = the photo's aspect ratio with its longer side 200 mm (fits A4 with margins).
  PageSize page_size;
  double dpi = 300;  // raster outputs' resolution, and the unit of --size ...px
  renderer::Color ink{0, 0, 0};
  renderer::Color paper{1, 1, 1};

  // --- reproducibility
  /// Recorded in every output (SVG <metadata>, PDF metadata, PNG/TIFF text attributes) so a
  /// render can be repeated exactly: e.g. {"stipple:style", "<effective preset as TOML>"},
  /// {"stipple:seed", "1"}, {"stipple:version", "0.1.0"}.
  std::vector<std::pair<std::string, std::string>> metadata;
};

}  // namespace stipple::app
