#pragma once
// EXIF orientation: how the stored pixels of a file are turned to be shown upright. One
// implementation for every loader (sizing's gray and RGB images, metrics' tone images).

#include <utility>
#include <vector>

namespace stipple::imageio {

/// The shown size of a stored `width` x `height` image: swapped for orientations 5 to 8.
inline void oriented_size(int orientation, int& width, int& height) {
  if (orientation >= 5 && orientation <= 8) std::swap(width, height);
}

/// Writes the shown pixels of `stored` (`width` x `height` pixels of `channels` floats, row
/// by row from the stored top-left) to `shown`, which holds as many floats and does not
/// overlap `stored`; its size is oriented_size's. Orientation 1 and values outside 1..8 (a
/// file without or with a meaningless tag) copy the pixels unchanged.
void orient_pixels(int orientation, int channels, int width, int height, const float* stored,
                   float* shown);

/// orient_pixels in place on `values`, updating `width` and `height` to the shown size.
void apply_exif_orientation(int orientation, int channels, int& width, int& height,
                            std::vector<float>& values);

}  // namespace stipple::imageio
