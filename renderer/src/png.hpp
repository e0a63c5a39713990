#pragma once
// A streaming 8-bit PNG encoder for the raster writer: rows come from a callback, so the page
// is never converted into a second full-size buffer. Internal to stipple::renderer.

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

/// Writes `file`: `row(y, out)` fills out[0 .. width * channels) with row y, called for
/// y = 0, 1, ... in order. Rows are not filtered; gray images are deflated with zlib's
/// run-length strategy, the others at level 1 (flat paper and flat inks, see writers.cpp).
/// The same inputs give the same bytes. Throws RenderError on failure.
void write(const std::filesystem::path& file, const Header& header,
           const std::function<void(int y, unsigned char* out)>& row);

}  // namespace stipple::renderer::png
