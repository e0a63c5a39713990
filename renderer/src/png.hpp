#pragma once
// A streaming 8-bit PNG encoder for the raster writer: rows come from a callback, so the page
// is never converted into a second full-size buffer, and bands of rows are made and deflated
// side by side. Internal to stipple::renderer.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace stipple::renderer::png {

struct Header {
  int width = 0, height = 0;
  int channels = 1;  // 1 gray, 2 gray + alpha, 3 RGB, 4 RGBA
  double dpi = 300;  // pHYs, in pixels per meter
  /// tEXt chunks in this order (keyword, text), after the sRGB/gAMA/cHRM/pHYs chunks.
  std::vector<std::pair<std::string, std::string>> text;
};

/// The rows of a band (write): the rows are deflated a band at a time, each band on its own.
inline constexpr int band_rows = 256;

/// Rows [first, first + rows) of a band: row first + i goes to out + i * stride, width *
/// channels bytes.
using BandFunction =
    std::function<void(int first, int rows, unsigned char* out, std::size_t stride)>;

/// Writes `file`: `band(first, rows, out, stride)` fills the rows of each band of band_rows
/// rows (the last one: what is left). Bands are asked for side by side on the threads TBB
/// allows, a few at a time, so `band` must be safe to call from several threads for
/// different bands; they are written in order. Each band is deflated on its own (raw deflate
/// ending in a sync flush, the last one finishing the stream) and the zlib stream is their
/// concatenation with the combined Adler-32, so the bytes do not depend on the threads. Rows
/// are not filtered; gray images are deflated with zlib's run-length strategy, the others at
/// level 1 (flat paper and flat inks, see writers.cpp). Throws RenderError on failure (an
/// exception thrown by `band` is passed on).
void write(const std::filesystem::path& file, const Header& header, const BandFunction& band);

}  // namespace stipple::renderer::png
