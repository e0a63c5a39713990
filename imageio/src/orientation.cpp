#include "stipple/imageio/orientation.hpp"

#include <algorithm>
#include <cstddef>

namespace stipple::imageio {

void orient_pixels(int orientation, int channels, int width, int height, const float* stored,
                   float* shown) {
  const int w = width, h = height;
  const std::size_t nc = std::size_t(channels);
  if (orientation <= 1 || orientation > 8) {
    std::copy(stored, stored + std::size_t(w) * h * nc, shown);
    return;
  }
  int ow = w, oh = h;
  oriented_size(orientation, ow, oh);
  for (int y = 0; y < oh; ++y) {
    for (int x = 0; x < ow; ++x) {
      // (sx, sy): the stored pixel shown at (x, y).
      int sx = x, sy = y;
      switch (orientation) {
        case 2:  // mirrored left-right
          sx = w - 1 - x;
          break;
        case 3:  // turned half a turn
          sx = w - 1 - x;
          sy = h - 1 - y;
          break;
        case 4:  // mirrored top-bottom
          sy = h - 1 - y;
          break;
        case 5:  // transposed
          sx = y;
          sy = x;
          break;
        case 6:  // to be turned a quarter clockwise
          sx = y;
          sy = h - 1 - x;
          break;
        case 7:  // transposed across the other diagonal
          sx = w - 1 - y;
          sy = h - 1 - x;
          break;
        case 8:  // to be turned a quarter counter-clockwise
          sx = w - 1 - y;
          sy = x;
          break;
      }
      const float* from = stored + (std::size_t(sy) * w + sx) * nc;
      std::copy(from, from + nc, shown + (std::size_t(y) * ow + x) * nc);
    }
  }
}

void apply_exif_orientation(int orientation, int channels, int& width, int& height,
                            std::vector<float>& values) {
  if (orientation <= 1 || orientation > 8) return;
  std::vector<float> shown(values.size());
  orient_pixels(orientation, channels, width, height, values.data(), shown.data());
  values.swap(shown);
  oriented_size(orientation, width, height);
}

}  // namespace stipple::imageio
