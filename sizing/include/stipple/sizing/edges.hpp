#pragma once
// Edges of the photo as polylines, for drawing over the dots (paper section 6.1, Figure 1).

#include <vector>

#include "stipple/sampling/types.hpp"
#include "stipple/sizing/gray_image.hpp"

namespace stipple::sizing {

/// A stroke: points in input-pixel coordinates (origin top-left, pixel centers at +0.5).
using Polyline = std::vector<stipple::Point2>;

struct EdgeOptions {
  /// Edges are found on the photo scaled (never enlarged) so that its longer side has at most
  /// this many pixels: strokes follow the picture's shapes, not a 24-megapixel photo's texture.
  int working_size = 1024;
  /// Gaussian blur before Canny, in working pixels.
  double blur_sigma = 1.4;
  /// Automatic Canny thresholds: the high one is this quantile of the gradient magnitude, the
  /// low one `low_ratio` times the high one.
  double high_quantile = 0.92;
  double low_ratio = 0.4;
  /// Strokes shorter than this fraction of the working image's diagonal are dropped.
  double min_length = 0.02;
  /// Douglas-Peucker tolerance, in working pixels.
  double simplify = 0.7;
  /// > 0: strokes follow the edge at sub-pixel precision instead of the pixel staircase: each
  /// traced pixel moves to the peak of the gradient magnitude across the edge (a parabola
  /// through three samples along the gradient), and the chain is smoothed by a Gaussian of
  /// this many traced points along it (before `simplify`).
  double smoothing = 0;
  /// Moves every stroke vertex this far (input pixels) across the edge, to its darker side:
  /// with half the stroke width, the stroke lies on the dark side and adds no ink to the
  /// light one (no dark rim on a light area). 0 leaves strokes on the edge.
  double dark_side_offset = 0;
};

/// Canny edges (automatic thresholds) traced into polylines: every edge pixel belongs to one
/// stroke, traced once (not around both sides as findContours would), strokes meeting at a
/// junction share its pixel, short fragments are dropped and the rest simplified. The result
/// is deterministic and lies in the closed domain [0, width] x [0, height].
/// Throws stipple::InvalidArgument for an empty image or options out of range.
std::vector<Polyline> detect_edges(const GrayImage& image, const EdgeOptions& options = {});

/// The stroke tracer on its own, for tests: `mask` is row-major width x height, non-zero =
/// edge pixel. Returns pixel-center polylines (unsimplified, nothing dropped) in mask pixels.
std::vector<Polyline> trace_edge_pixels(const std::vector<unsigned char>& mask, int width,
                                        int height);

}  // namespace stipple::sizing
