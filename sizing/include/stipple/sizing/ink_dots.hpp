#pragma once
// Tone from each dot's own share of ink: a dot's area is the photo's darkness integrated over
// the power cell of its sample (weights r^2), corrected for the overlap of neighbouring dots,
// and it sits at the cell's darkness-weighted centroid. The cells partition the picture, so
// the ink of every pixel goes to exactly one dot: whatever the field's smoothing and sifting
// do to the local density, the printed tone follows the photo, and a white cell has no dot.

#include <span>
#include <vector>

#include "stipple/sampling/types.hpp"

namespace stipple::sizing {

/// Darkness per photo pixel, row-major, in [0, 1] (1 = full ink). Pixel (x, y) is the square
/// [x, x + 1] x [y, y + 1] of the samples' coordinates.
struct DarknessMap {
  int width = 0;
  int height = 0;
  std::vector<float> values;
  float at(int x, int y) const { return values[std::size_t(y) * std::size_t(width) + x]; }
};

struct InkDot {
  double x = 0, y = 0;     // the cell's darkness-weighted centroid
  double radius = 0;       // > 0
  std::size_t sample = 0;  // the index of the sample whose cell it inks
};

struct InkOptions {
  /// Sub-samples per pixel side when integrating over the cells; 0 picks the fewest that put
  /// about 30 sub-samples in a cell of the smallest disks (1 for disks of 10 px and more).
  int supersample = 0;
  /// Grow dots so that their union, not their sum, covers the cell's darkness (overlapping
  /// neighbours otherwise print lighter than the photo; see overlap_corrected_area).
  bool correct_overlap = true;
};

/// The dots that ink `samples` (a maximal sample of the picture [0, width] x [0, height]:
/// every pixel lies in some disk, hence in the power cell of a sample whose disk holds it).
/// Cells with no darkness get no dot. Deterministic, whatever the thread count. Throws
/// InvalidArgument for an empty map or values outside [0, 1].
std::vector<InkDot> ink_dots(std::span<const Sample> samples, const DarknessMap& darkness,
                             const InkOptions& options = {});

/// The share of its cell a dot must have so that dots of a sifted maximal sample, each of that
/// share of its own cell, cover the fraction `coverage` of the paper (their overlaps counted
/// once). Measured (tests/sizing/ink_dots_test.cpp re-measures it); >= coverage, increasing,
/// identity near 0. For coverage in [0, 1].
double overlap_corrected_area(double coverage);

}  // namespace stipple::sizing

#include "stipple/sizing/edges.hpp"

namespace stipple::sizing {

/// The share of each pixel that strokes of `width` px along `strokes` (round joins and caps)
/// cover, in [0, 1], row-major over the map's pixels (drawn at up to 8 x 8 sub-pixels).
std::vector<float> stroke_coverage(const std::vector<Polyline>& strokes, double width,
                                   int map_width, int map_height);

/// Dots give up the ink that edge strokes already print: where a stroke covers s of a pixel
/// of darkness d, the dots are left d' = max(0, (d - s) / (1 - s)), so that dots and stroke
/// together, 1 - (1 - s)(1 - d'), print d (and no more than the stroke where it is darker).
void give_way_to_strokes(DarknessMap& darkness, const std::vector<Polyline>& strokes, double width);

/// The same with the strokes' coverage already computed (stroke_coverage over the map's
/// pixels), for several maps under the same strokes. Throws InvalidArgument for a coverage of
/// another size than the map.
void give_way_to_strokes(DarknessMap& darkness, std::span<const float> coverage);

}  // namespace stipple::sizing
