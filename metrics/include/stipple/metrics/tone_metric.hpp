#pragma once
// The tone metric of issue 15: how far a render's darkness, seen at the photo's resolution
// through a small blur, is from the photo's. It is defined exactly, so that figures computed
// here, in the issue and in any other tool agree:
//
//  1. Gray is the ITU-R BT.601 luma of the sRGB-encoded values in [0, 1] (8-bit values / 255):
//     g = 0.299 R + 0.587 G + 0.114 B. A single-channel image is its own gray. Alpha is
//     composited over white: g a + (1 - a) for straight alpha, min(1, g + (1 - a)) where the
//     file stores it premultiplied. Files that declare linear values (EXR, linear TIFF) are
//     sRGB-encoded first; the EXIF orientation is applied. Darkness is d = 1 - g.
//  2. The render's darkness is resized to exactly the photo's width x height by area
//     averaging (cv::INTER_AREA): the render's aspect may differ from the photo's by rounding.
//  3. Both darkness maps are blurred by a Gaussian of sigma = 2 photo pixels, its kernel cut at
//     4 sigma (17 x 17, normalized), the border mirrored with the edge pixel repeated
//     (cv::BORDER_REFLECT, "dcba|abcd", which is scipy.ndimage's default "reflect").
//  4. e = blurred render - blurred photo at each pixel. mae = mean |e|; bias = mean e, so a
//     positive bias means the render is too dark.
//  5. Edge seeds are the pixels whose Sobel gradient magnitude (3 x 3, on the unblurred photo
//     gray, BORDER_REFLECT) is >= its 95th percentile over the photo (linear interpolation
//     between order statistics, as numpy.percentile) and > 0 (a flat photo has no edges,
//     rather than edges everywhere). "Near edges" is every pixel within city-block distance 6
//     of a seed (|dx| + |dy| <= 6, an exact cv::distanceTransform DIST_L1); "elsewhere" is the
//     rest. mae_near_edges and mae_elsewhere are mean |e| over each set.

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace stipple::metrics {

/// An input that cannot be measured. what() is one line, "SUBJECT: problem", where SUBJECT is
/// the file's path or, for in-memory maps, "photo" or "render".
class ToneError : public std::runtime_error {
 public:
  ToneError(const std::string& subject, const std::string& problem)
      : std::runtime_error(subject + ": " + problem) {}
};

/// Darkness values d = 1 - gray in [0, 1] (1 = black), row-major, `values[y * width + x]`.
struct DarknessMap {
  int width = 0;
  int height = 0;
  std::vector<float> values;

  float at(int x, int y) const { return values[std::size_t(y) * std::size_t(width) + x]; }
  bool empty() const { return width <= 0 || height <= 0; }
};

/// The figures, all measured on the photo's pixel grid.
struct ToneFigures {
  double mae = 0;   // mean |blurred render - blurred photo| over all pixels
  double bias = 0;  // mean (blurred render - blurred photo): > 0 means the render is too dark
  /// Mean |error| over the pixels near / away from the photo's edges; NaN when the set is
  /// empty (a photo without any gradient has no pixel near an edge).
  double mae_near_edges = std::numeric_limits<double>::quiet_NaN();
  double mae_elsewhere = std::numeric_limits<double>::quiet_NaN();
  std::size_t near_pixels = 0;  // near_pixels + far_pixels = width * height
  std::size_t far_pixels = 0;
  int width = 0, height = 0;  // the photo's
};

/// The darkness of an image file as step 1 above defines it. Throws ToneError("PATH",
/// problem) when the file is missing, a folder, empty, not an image, truncated, has no pixels
/// or more than 300 megapixels.
DarknessMap load_darkness(const std::filesystem::path& path);

/// The metric of two darkness maps. Throws ToneError("photo" or "render", problem) when a map
/// is empty or its values do not number width x height.
ToneFigures tone_metric(const DarknessMap& photo, const DarknessMap& render);

/// The metric of two image files: load_darkness of each, then the maps' metric.
ToneFigures tone_metric(const std::filesystem::path& photo, const std::filesystem::path& render);

}  // namespace stipple::metrics
