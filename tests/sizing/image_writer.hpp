#pragma once
// Writes small test images with OpenImageIO (so tests need no committed binaries).

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace stipple::test {

/// Writes `pixels` (row-major, `channels` floats per pixel, [0, 1]) as `format` (UINT8,
/// UINT16, HALF, FLOAT). `orientation` (1..8) becomes the EXIF/TIFF Orientation tag.
inline void write_test_image(const std::filesystem::path& path, int width, int height,
                             int channels, const std::vector<float>& pixels,
                             OIIO::TypeDesc format = OIIO::TypeDesc::UINT8, int orientation = 1) {
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw std::runtime_error("cannot create writer for " + path.string());
  OIIO::ImageSpec spec(width, height, channels, format);
  if (channels == 2 || channels == 4) spec.alpha_channel = channels - 1;
  if (orientation != 1) spec.attribute("Orientation", orientation);
  if (!out->open(path.string(), spec)) throw std::runtime_error(out->geterror());
  if (!out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()))
    throw std::runtime_error(out->geterror());
  out->close();
}

}  // namespace stipple::test
