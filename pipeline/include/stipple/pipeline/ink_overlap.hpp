#pragma once
// How much the dots of different inks pile onto each other: each ink's sample is maximal on
// its own, so nothing keeps another ink's dots away but the separation's coverages, and a dot
// printed over another ink's shows neither colour as the separation meant (a juxtaposition,
// sizing/separation.hpp). Measured on the drawn dots.

#include <cstddef>
#include <vector>

#include "stipple/renderer/drawing.hpp"

namespace stipple::pipeline {

struct InkOverlap {
  std::vector<std::size_t> dots;         // per ink
  std::vector<std::size_t> overlapping;  // per ink: its dots that overlap another ink's dot
  /// The share of all dots that overlap a dot of another ink; 0 without dots.
  double fraction() const;
  /// The share of ink k's dots that overlap a dot of another ink; 0 when it has none.
  double fraction(std::size_t ink) const;
};

/// Two round dots overlap when their centres are closer than the sum of their radii (squares:
/// their axis-aligned extents intersect with positive area). O(dots) on a grid of the largest
/// dot's diameter; deterministic.
InkOverlap ink_overlap(const renderer::Drawing& drawing);

}  // namespace stipple::pipeline
