#pragma once
// The sizing field of the paper's section 6.1, r(x) = rmin (1 + A g(x)^2), on a grid whose
// cells are as large as rmin allows, so that the sampling does not depend on the photo's (or
// the print's) resolution.

#include "stipple/sampling/sizing_field.hpp"
#include "stipple/sizing/gray_image.hpp"

namespace stipple::sizing {

/// The side, in input pixels, of the sizing field's cells for a given rmin (input pixels):
/// rmin / sqrt(2) (a cell's diagonal is rmin, so a cell holds at most one sample), but never
/// less than one pixel (finer cells would repeat the same gray values).
double sampling_cell_side(double rmin);

/// r = rmin (1 + contrast g^2), g constant per cell. The domain is image.width x
/// image.height (input pixels). Cells are `sampling_cell_side(rmin)` pixels or slightly less
/// (a whole number of cells spans each side); when they are larger than a pixel, g is the
/// area average of the pixels they cover. Throws stipple::InvalidArgument for an empty image,
/// rmin not finite and > 0, or contrast not finite and >= 0.
/// With `max_slope` L > 0 the radii are then limited to their lower Lipschitz envelope,
/// r'(x) = min_y r(y) + L |x - y| (distances between cell centers, 5 x 5 chamfer: within 3% of
/// Euclidean), so that r'(x) <= r'(y) + L |x - y|. A disk of a light area then reaches past a
/// tone edge by at most the dark side's own radius (r - d <= r_dark + (L - 1) d), and the
/// dark side of the edge keeps its dots instead of a white halo. L = 0 leaves r as it is.
/// With `detail_gain` D > 0, r is first divided by 1 + D e(x), e the local_detail of the
/// cells' gray, but not below `detail_floor` x rmin (in (0, 1]): detail (edges, texture) gets
/// finer dots than a flat area of the same tone, so that the art keeps the photo's small
/// shapes, where coarse dots scatter their ink. The floor bounds what that costs: the
/// sampler's work grows with the area over the smallest radius squared.
stipple::GridSizing stippling_sizing_field(const GrayImage& image, double rmin, double contrast,
                                           double max_slope = 0, double detail_gain = 0,
                                           double detail_floor = 1);

/// How much detail each cell of a row-major `columns` x `rows` grid of gray values shows, in
/// [0, 1]: the gray's gradient (its change from one cell to the next, Sobel), blurred by a
/// Gaussian of kDetailBlurCells, over kDetailFullChange, clamped. Exposed for tests.
inline constexpr double kDetailBlurCells = 1.0;
inline constexpr double kDetailFullChange = 0.1;
std::vector<float> local_detail(const std::vector<float>& gray, int columns, int rows);

/// The Lipschitz limit on its own: row-major `columns` x `rows` radii on cells of
/// cell_width x cell_height, in place. Exposed for tests. Throws InvalidArgument unless
/// max_slope is finite and >= 0.
void limit_slope(std::vector<float>& radii, int columns, int rows, double cell_width,
                 double cell_height, double max_slope);

/// A tone curve for the gray values, so that a sifted sample drawn as dots of radius
/// `dot_scale * rmin` has about the ink coverage 1 - g. With r = rmin (1 + A g'^2) and density
/// rho / r^2 (rho = N r^2 / area, about 0.51 for a sifted MPS, 0.70 unsifted), the coverage is
/// c(g') = min(1, K / (1 + A g'^2)^2) with K = rho pi dot_scale^2; this returns the g' with
/// c(g') = 1 - g, clamped to [0, 1] (1 - g outside [K / (1 + A)^2, K] cannot be reached).
/// Monotonic non-decreasing in g. Throws InvalidArgument unless contrast > 0, rho > 0 and
/// dot_scale > 0.
double coverage_matched_gray(double g, double contrast, double rho, double dot_scale);

/// Applies coverage_matched_gray to every value.
GrayImage coverage_matched(const GrayImage& image, double contrast, double rho, double dot_scale);

}  // namespace stipple::sizing
