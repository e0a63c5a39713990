#pragma once
// Drawing order for pen plotters: a short pen travel between dots and between strokes.

#include <cstddef>
#include <span>
#include <vector>

#include "stipple/renderer/drawing.hpp"

namespace stipple::renderer {

/// The permutation of `dots` along a Hilbert curve over [0, width] x [0, height] (2^16 cells
/// a side): neighbors on the curve are neighbors on the page, so the travel is within a small
/// factor of a good tour, in O(n log n).
std::vector<std::size_t> hilbert_order(std::span<const Dot> dots, double width, double height);

/// Sum of the distances between consecutive dots in `order` (drawing units).
double travel_length(std::span<const Dot> dots, std::span<const std::size_t> order);

/// Sorts the dots by hilbert_order and the strokes greedily (next stroke: the one whose
/// nearer end is closest to the pen, reversed if needed). Deterministic.
void order_for_plotting(Drawing& drawing);

}  // namespace stipple::renderer
