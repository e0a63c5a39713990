#pragma once
// Raster files in and out. Reading: PNG, JPEG, TIFF and WebP in-process with libpng,
// libjpeg-turbo, libtiff and libwebp, with OpenImageIO's values; every other format (and the
// rare variants of those four that the in-process readers leave alone, such as animated WebP
// or palette TIFF) through OpenImageIO, which is loaded on first use (see
// imageio/CMakeLists.txt for why). Writing formats other than PNG and SVG/PDF (TIFF, JPEG,
// EXR, ...) goes through OpenImageIO too.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace stipple::imageio {

/// What a reader knows before reading pixels.
struct ImageHeader {
  int width = 0, height = 0, depth = 1, channels = 0;
  int alpha = -1;               // the alpha channel's index, or -1
  bool straight_alpha = false;  // alpha not premultiplied into the color channels
  bool linear = false;          // the file declares linear color values (else sRGB-encoded)
  bool tiled = false;           // rows cannot be read in order cheaply: read it whole
  int orientation = 1;          // EXIF orientation, 1..8
  std::string format;           // "png", "jpeg", "tiff", ...
};

/// An open image file. Pixel values are floats in the file's own scale (0..1 for integers),
/// `channels` per pixel, row-major.
class ImageReader {
 public:
  virtual ~ImageReader() = default;
  virtual const ImageHeader& header() const = 0;
  /// Rows y0 <= y < y1 into out (width * (y1 - y0) * channels floats); rows are asked for
  /// in order. False on a read error (see error()).
  virtual bool read_rows(int y0, int y1, float* out) = 0;
  /// The whole image; for tiled files.
  virtual bool read_all(float* out) = 0;
  /// The last error, one line or empty.
  virtual std::string error() = 0;
};

/// Opens `path` for reading. On failure returns null and sets `error` to a one-line reason
/// (without the path). Opening, reading and closing print nothing: the decoders inside
/// OpenImageIO (libpng, libtiff, ...) write their own messages to stderr, so the process's
/// stderr goes to /dev/null while they run (output of other threads meanwhile is lost too);
/// `error` and error() carry the reason instead.
std::unique_ptr<ImageReader> open_image(const std::filesystem::path& path, std::string& error);

/// How large an image a loader accepts: a 100 MP photo passes.
struct ImageLimits {
  std::uint64_t max_pixels = 300'000'000;  // 300 megapixels
  int max_side = 100'000;
};

/// open_image after the checks every loader makes, in this order: the file exists, is not a
/// folder, is not empty, opens, has pixels, is not a volume, is within `limits`, has at most 64
/// channels. On failure returns null and sets `problem` to the one-line reason (without the
/// path), e.g. "empty file" or "image of W x H pixels exceeds the limit of N megapixels".
std::unique_ptr<ImageReader> open_checked_image(const std::filesystem::path& path,
                                                const ImageLimits& limits, std::string& problem);

/// The same through OpenImageIO whatever the format (for tests that compare the two).
std::unique_ptr<ImageReader> open_image_with_openimageio(const std::filesystem::path& path,
                                                         std::string& error);

/// 8-bit pixels to write in the format of the file's extension.
struct RasterFile {
  int width = 0, height = 0, channels = 0;
  bool alpha_last = false;  // the last channel is (straight) alpha
  const std::uint8_t* pixels = nullptr;
  double dpi = 0;
  /// Text attributes, in order; later ones win.
  std::vector<std::pair<std::string, std::string>> attributes;
};

/// Writes `raster` to `path` through OpenImageIO; on failure returns false and sets `error`.
bool write_image(const std::filesystem::path& path, const RasterFile& raster, std::string& error);

/// Whether OpenImageIO has been loaded in this process (for tests of the lazy loading).
bool openimageio_loaded();

}  // namespace stipple::imageio
