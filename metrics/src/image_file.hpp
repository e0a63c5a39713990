#pragma once
// Internal to stipple::metrics: reading an image file the way every metric does (checks that
// name the file, strips of rows, EXIF orientation), with the per-pixel conversion left to the
// metric. OpenCV types are fine here: this header is not installed and not included from
// metrics/include.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace stipple::metrics::detail {

/// A value in [0, 1]: NaN is 0, +inf 1, -inf 0.
float clean(float v);

/// How a file stores its pixels, for the converters.
struct StoredPixels {
  int channels = 0;
  int alpha = -1;  // the alpha channel's index, -1 when there is none
  bool straight_alpha = true;
  bool linear = false;  // the file declares linear values (EXR, linear TIFF)
  /// Channels 0, 1, 2 are R, G, B; otherwise channel 0 is gray (R = G = B).
  bool rgb = false;

  /// The sRGB-encoded value of a stored channel value: cleaned, then encoded if linear.
  double encoded(float v) const;
  /// The pixel's alpha in [0, 1]; 1 when there is no alpha channel.
  double alpha_of(const float* pixel) const;
  /// An encoded value c composited over white: c a + (1 - a) for straight alpha,
  /// min(1, c + (1 - a)) for premultiplied.
  double over_white(double c, double a) const;
};

/// Converts `width` stored pixels (`format.channels` floats each) into as many output pixels.
using ConvertRow =
    std::function<void(const StoredPixels& format, const float* stored, int width, float* out)>;

/// The image at `path`, converted pixel by pixel by `convert` into `out_channels` floats, as
/// displayed (the EXIF orientation applied): a CV_32FC(out_channels) matrix. Throws
/// ToneError("PATH", problem) when the file is missing, a folder, empty, not an image,
/// truncated, has no pixels, is a volume or has more than 300 megapixels or 64 channels.
cv::Mat read_image(const std::filesystem::path& path, int out_channels, const ConvertRow& convert);

/// The border every metric's filter sees: mirrored with the edge pixel repeated ("dcba|abcd").
inline constexpr int kBorder = cv::BORDER_REFLECT;

/// The steps the metrics share. at_size: `image` resized to width x height by area averaging
/// (cv::INTER_AREA), or `image` itself when it has that size. blurred: each channel through
/// a Gaussian of sigma 2 pixels, its kernel cut at 4 sigma (17 x 17), border kBorder.
cv::Mat at_size(const cv::Mat& image, int width, int height);
cv::Mat blurred(const cv::Mat& image);

/// The p-th quantile (0 <= p <= 1) of the values, interpolated linearly between the order
/// statistics at floor and ceil of p (n - 1), as numpy.percentile's default. Precondition:
/// values is not empty.
double quantile(std::vector<float> values, double p);

}  // namespace stipple::metrics::detail
