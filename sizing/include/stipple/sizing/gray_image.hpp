#pragma once
// Photos in, gray values out: every format OpenImageIO reads (PNG by libpng in-process, with
// the same values), oriented, composited over the paper, decoded to linear luminance and put
// through optional levels, gamma and invert; or colour values out, sRGB-encoded.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "stipple/imageio/image_io.hpp"

namespace stipple::sizing {

/// How pixel values become gray values g in [0, 1] (1 = white, i.e. paper).
/// Applied in this order to the linear luminance Y of each pixel (after alpha compositing):
///   g = clamp((Y - black_point) / (white_point - black_point), 0, 1)
///   g = g^(1 / gamma)          (gamma > 1 lightens the mid-tones, < 1 darkens them)
///   g = 1 - g                  (only if invert)
struct ToneOptions {
  double black_point = 0.0;  // linear luminance that becomes black, in [0, 1)
  double white_point = 1.0;  // linear luminance that becomes white, in (black_point, 1]
  double gamma = 1.0;        // > 0
  bool invert = false;
  /// Color that transparent pixels show: sRGB-encoded, each in [0, 1].
  std::array<double, 3> paper = {1.0, 1.0, 1.0};
  /// How colour becomes luminance Y. false: Rec. 709 weights on linear values (physical
  /// luminance). true: Rec. 601 luma of the sRGB-encoded values (0.299 R' + 0.587 G' +
  /// 0.114 B', composited over the paper in encoded values), decoded to linear: the gray
  /// that `stipple tone` measures, so ink matched to it is judged by the same numbers.
  bool encoded_luma = false;
};

/// Limits that keep a hostile file (a decompression bomb) from exhausting memory: checked
/// against the header before any pixel is read.
using ImageLimits = imageio::ImageLimits;  // 300 megapixels, 100,000 px a side

/// Gray values, row-major, `values[y * width + x]`, g in [0, 1] with 1 = white. The EXIF
/// orientation has been applied, so (0, 0) is the top-left pixel as the photo is meant to be
/// seen and width x height are the displayed sizes.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<float> values;

  float at(int x, int y) const { return values[std::size_t(y) * std::size_t(width) + x]; }
  bool empty() const { return width <= 0 || height <= 0; }
};

/// A file that cannot be read as an image. what() is one line, "PATH: problem".
class ImageError : public std::runtime_error {
 public:
  ImageError(const std::filesystem::path& path, const std::string& problem)
      : std::runtime_error(path.string() + ": " + problem) {}
};

/// Reads the first subimage of `path`. Color values are taken as sRGB-encoded unless the file
/// declares a linear color space (EXR, linear TIFF); luminance uses the Rec. 709 weights.
/// Alpha (straight or premultiplied, as the format stores it) is composited over
/// `tone.paper`; NaN and infinite values count as 0 and 1. Throws ImageError when the file is
/// missing, empty, not an image, truncated or larger than `limits`; throws
/// stipple::InvalidArgument for tone options outside their documented ranges.
GrayImage load_gray_image(const std::filesystem::path& path, const ToneOptions& tone = {},
                          const ImageLimits& limits = {});

/// Colour values, sRGB-encoded, row-major with 3 floats (R, G, B) per pixel:
/// `values[(y * width + x) * 3 + c]`, each in [0, 1]. Oriented as GrayImage.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<float> values;

  const float* at(int x, int y) const {
    return values.data() + (std::size_t(y) * std::size_t(width) + x) * 3;
  }
  bool empty() const { return width <= 0 || height <= 0; }
};

/// Reads the first subimage of `path` as sRGB-encoded RGB, with load_gray_image's EXIF
/// orientation, limits and ImageErrors. Gray files give R = G = B; files that declare linear
/// values are encoded with the sRGB transfer function; alpha is composited over `paper`
/// (sRGB-encoded, each in [0, 1]) in encoded values, as the separation mixes inks; NaN and
/// infinite values count as 0 and 1. Throws stipple::InvalidArgument for a paper colour
/// outside [0, 1].
RgbImage load_rgb_image(const std::filesystem::path& path,
                        const std::array<double, 3>& paper = {1.0, 1.0, 1.0},
                        const ImageLimits& limits = {});

/// Applies an EXIF orientation (1..8, as the TIFF/EXIF tag) to row-major values of a
/// width x height image, in place; width and height are swapped for 5..8. Exposed for tests.
void apply_exif_orientation(int orientation, int& width, int& height, std::vector<float>& values);

/// sRGB transfer functions (IEC 61966-2-1), on [0, 1].
double srgb_to_linear(double encoded);
double linear_to_srgb(double linear);

}  // namespace stipple::sizing
